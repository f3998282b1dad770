#!/usr/bin/env bash
# The verdict beside the checks (issue 28): a headless run in which the pivot sticks passes
# its checks, and its verdict line and summary.json say what the satellite did not do (red
# alarms, commands that failed verification, limits violated); --fail-on red,unverified (or
# the scenario's fail_on) makes the same run fail for CI; a bad --fail-on word is refused.
# usage: verdict_e2e.sh TILTOPS_BINARY SOURCE_DIR
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

base="$(cd "$src" && pwd)/procedures/scenarios/koreasat_i2.lua"
cat >"$work/stuck.lua" <<LUA
return { extends = "$base", name = "koreasat_stuck", faults = { { at = "1h", kind = "pivot_stuck" } } }
LUA
cat >"$work/stuck_ci.lua" <<LUA
return { extends = "$base", name = "koreasat_stuck_ci", fail_on = "red,unverified",
         faults = { { at = "1h", kind = "pivot_stuck" } } }
LUA

"$bin" run --scenario "$work/stuck.lua" --duration 6h --out "$work/a" >"$work/a.out" 2>&1
rc=$?
line=$(grep -E '^(PASS|FAIL|ERROR|INTERRUPTED|ABORTED)' "$work/a.out" | head -1)
red=$(sed -n 's/.*"red_alarms": *\([0-9]*\).*/\1/p' "$work/a/summary.json" | head -1)
unv=$(sed -n 's/.*"commands_failed_verification": *\([0-9]*\).*/\1/p' "$work/a/summary.json" | head -1)
if [ "$rc" = 0 ] && [[ $line =~ ^PASS\ with\ ([0-9]+)\ red\ alarms?,\ ([0-9]+)\ commands?\ failed\ verification ]] &&
   [ "${BASH_REMATCH[1]}" = "$red" ] && [ "${BASH_REMATCH[2]}" = "$unv" ] && [ "${red:-0}" -ge 1 ] && [ "${unv:-0}" -ge 2 ]; then
  ok "stuck pivot: exit 0 and the verdict line names $red red alarm(s) and $unv failed verification(s)"
else
  bad "stuck pivot: the verdict line names the red alarms and failed verifications" "exit $rc; $line; summary red=$red unverified=$unv"
fi
if [[ $line == *"limits violated: "*pivot_disagree* ]] && grep -q '"verdict": *"PASS with ' "$work/a/summary.json" &&
   grep -q '"result": *"pass"' "$work/a/summary.json" && grep -q '"fail_on": *"none"' "$work/a/summary.json"; then
  ok "the verdict line names the limits violated; summary.json has the same verdict, result pass, fail_on none"
else
  bad "limits violated and summary.json's verdict" "$line / $(grep -E '"verdict"|"result"|"fail_on"' "$work/a/summary.json")"
fi

"$bin" run --scenario "$work/stuck.lua" --duration 6h --fail-on red,unverified --out "$work/b" >"$work/b.out" 2>&1
rc=$?
line=$(grep -E '^(PASS|FAIL|ERROR)' "$work/b.out" | head -1)
if [ "$rc" = 1 ] && [[ $line == "FAIL with "*"red alarm"*"failed verification"* ]] &&
   grep -q '"result": *"fail"' "$work/b/summary.json" && grep -q '"exit_code": *1' "$work/b/summary.json" &&
   grep -q 'red alarm(s) raised (fail_on red)' "$work/b/summary.json" &&
   grep -q 'failed verification (fail_on unverified)' "$work/b/summary.json"; then
  ok "--fail-on red,unverified: the same run fails (exit 1, summary.json fail with both reasons)"
else
  bad "--fail-on red,unverified fails the run" "exit $rc; $line; $(grep -A3 '"reasons"' "$work/b/summary.json")"
fi

"$bin" run --scenario "$work/stuck_ci.lua" --duration 6h --out "$work/c" >"$work/c.out" 2>&1
rc=$?
if [ "$rc" = 1 ] && grep -q '"fail_on": *"red,unverified"' "$work/c/summary.json"; then
  ok "the scenario's fail_on = \"red,unverified\" fails it as --fail-on does"
else
  bad "the scenario's fail_on fails the run" "exit $rc; $(tail -2 "$work/c.out")"
fi
"$bin" run --scenario "$work/stuck_ci.lua" --duration 6h --fail-on none --out "$work/d" >"$work/d.out" 2>&1
rc=$?
if [ "$rc" = 0 ]; then
  ok "--fail-on none overrides the scenario's fail_on"
else
  bad "--fail-on none overrides the scenario's" "exit $rc; $(tail -2 "$work/d.out")"
fi

"$bin" run --duration 2h --fail-on red,sometimes --out "$work/e" >"$work/e.out" 2>&1
rc=$?
if [ "$rc" = 2 ] && grep -q "fail-on: 'sometimes' is not one of red, unverified, limits, none" "$work/e.out"; then
  ok "--fail-on with an unknown word: exit 2 naming it"
else
  bad "--fail-on with an unknown word is refused" "exit $rc; $(head -2 "$work/e.out")"
fi
cat >"$work/bad.lua" <<LUA
return { extends = "$base", fail_on = "red,often" }
LUA
"$bin" run --scenario "$work/bad.lua" --duration 1h --out "$work/f" >"$work/f.out" 2>&1
rc=$?
if [ "$rc" = 2 ] && grep -q "fail_on" "$work/f.out" && grep -q "often" "$work/f.out"; then
  ok "a scenario's fail_on with an unknown word: exit 2 naming the field and the word"
else
  bad "a scenario's bad fail_on is refused" "exit $rc; $(head -3 "$work/f.out")"
fi

# A clean run says so: PASS alone, nothing in the record.
"$bin" run --duration 2h --seed 5 --out "$work/g" >"$work/g.out" 2>&1
if grep -q '^PASS: ok' "$work/g.out" && grep -q '"red_alarms": *0' "$work/g/summary.json"; then
  ok "a clean 2-h run: 'PASS: ok', no red alarm in summary.json"
else
  bad "a clean run says PASS alone" "$(head -2 "$work/g.out")"
fi

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
