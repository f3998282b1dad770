#!/usr/bin/env bash
# Issue 29, headless end to end: the pivot stuck for an hour under the daily plan; the
# operator file starts the recovery beside the plan (`proc run pivot_anomaly`). While it runs
# it holds the pivot: the plan's pairs are cancelled with the reason, not sent; when it gives
# the pivot back they are sent again. The verdict passes, the recovery is "finished" with every
# step passed, no PASS follows a failed test, and the run's operator.txt replays it to the same
# commands. A procedure that finished with a failed check says so everywhere.
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"
export TILTOPS_PROCEDURES="$(cd "$src" && pwd)/procedures"
cat >"$work/stuck.lua" <<LUA
return { extends = "$TILTOPS_PROCEDURES/scenarios/koreasat_i2.lua",
         faults = { { at = "3h", kind = "pivot_stuck", duration = "1h" } } }
LUA
printf '03:05:00 proc run pivot_anomaly settle_s=3600 retest_s=600\n' >"$work/ops.txt"
run() {  # NAME OPERATOR_FILE
  "$bin" run "$TILTOPS_PROCEDURES/daily_plan.lua" --scenario "$work/stuck.lua" --operator "$2" --duration 6h \
    --out "$work/$1" >"$work/$1.out" 2>&1
}
if run a "$work/ops.txt"; then ok "the run with a live recovery exits 0"; else bad "the run with a live recovery exits 0" "$(tail -3 "$work/a.out")"; fi
ev="$work/a/events.csv"
if grep -q 'pivot_anomaly,0,pivot claimed' "$ev"; then ok "the recovery claims the pivot"; else bad "the recovery claims the pivot"; fi
held=$(grep -c 'daily_plan,[0-9]*,#[0-9]* pivot_pair cancelled: suspended: pivot claimed by procedure pivot_anomaly' "$ev")
if [ "$held" -ge 1 ]; then ok "the plan's pairs are held while it runs ($held)"; else bad "the plan's pairs are held while it runs"; fi
back=$(grep -n 'pivot_anomaly,0,pivot given back' "$ev" | cut -d: -f1)
if [ -n "$back" ] && tail -n +"$back" "$ev" | grep -q 'daily_plan,[0-9]*,#[0-9]* pivot_pair executed'; then
  ok "the plan's pairs resume after the pivot is given back"
else
  bad "the plan's pairs resume after the pivot is given back"
fi
claimed=$(grep -n 'pivot_anomaly,0,pivot claimed' "$ev" | cut -d: -f1)
if [ -n "$claimed" ] && [ -n "$back" ] &&
   ! sed -n "${claimed},${back}p" "$ev" | grep 'daily_plan' | grep -q 'pivot_pair \(armed\|sent\|executed\)'; then
  ok "no plan pair is sent while the recovery holds the pivot"
else
  bad "no plan pair is sent while the recovery holds the pivot"
fi
passes=$(grep -c 'PASS pivot answers again' "$ev")
if [ "$passes" -eq 1 ] && grep -q 'PASS pivot answers again: test [0-9]* verified' "$ev" &&
   [ "$(grep -c 'verification failed' "$ev")" -ge 1 ]; then
  ok "failed tests are followed by no PASS; the one verified test is"
else
  bad "failed tests are followed by no PASS; the one verified test is" "$(grep 'answers again' "$ev")"
fi
if python3 - "$work/a/summary.json" <<'PY'; then ok "summary.json: pass, pivot_anomaly finished with every step passed"; else bad "summary.json: pass, pivot_anomaly finished with every step passed"; fi
import json, sys
s = json.load(open(sys.argv[1]))
p = s["procedures"][0]
assert s["result"] == "pass", s["result"]
assert s["procedure"]["name"] == "daily_plan"
assert p["name"] == "pivot_anomaly" and p["verdict"] == "finished", p["verdict"]
assert p["steps"] and all(st["state"] == "passed" for st in p["steps"]), p["steps"]
PY
# The run's own operator.txt replays it: the same commands.
if grep -q 'proc run pivot_anomaly' "$work/a/operator.txt" && run b "$work/a/operator.txt" &&
   cmp -s "$work/a/commands.csv" "$work/b/commands.csv"; then
  ok "the recorded operator.txt replays to the same commands"
else
  bad "the recorded operator.txt replays to the same commands" "$(diff "$work/a/commands.csv" "$work/b/commands.csv" | head -5)"
fi
# A procedure that finishes with a failed check: ✗ in the summary, the outcome in the output.
printf "step('Test', function() check(false, 'the pivot moves') end)\n" >"$work/fails.lua"
"$bin" run "$work/fails.lua" --duration 10m --out "$work/c" >"$work/c.out" 2>&1
code=$?
if [ "$code" -eq 1 ] && grep -q 'procedure finished, 1 check(s) failed' "$work/c.out"; then
  ok "a failed check: exit 1 and 'finished, 1 check(s) failed' in the output"
else
  bad "a failed check: exit 1 and 'finished, 1 check(s) failed' in the output" "exit $code: $(cat "$work/c.out")"
fi
if python3 - "$work/c/summary.json" <<'PY'; then ok "summary.json: the procedure's verdict and its failed step"; else bad "summary.json: the procedure's verdict and its failed step"; fi
import json, sys
s = json.load(open(sys.argv[1]))
p = s["procedure"]
assert s["result"] == "fail", s["result"]
assert p["verdict"] == "finished, 1 check(s) failed", p["verdict"]
assert p["steps"][0]["state"] == "failed" and p["steps"][0]["message"] == "1 check(s) failed", p["steps"]
PY
# The recovery rehearsed from a branch point: `run RECOVERY --from PARENT --at T` replays the
# parent (the plan alone, the pivot stuck) up to T, then starts the recovery beside the plan
# there, as the operator line `proc run PATH` that the branch's operator.txt keeps.
"$bin" run "$TILTOPS_PROCEDURES/daily_plan.lua" --scenario "$work/stuck.lua" --duration 6h --out "$work/p" >"$work/p.out" 2>&1 || true
[ -f "$work/p/session.db" ] || bad "the parent (the plan alone) has its journal" "$(tail -3 "$work/p.out")"
if "$bin" run "$TILTOPS_PROCEDURES/pivot_anomaly.lua" --from "$work/p" --at 03:05:00 --duration 10h --out "$work/br" \
     >"$work/br.out" 2>&1; then
  ok "run RECOVERY --from PARENT --at 03:05:00 exits 0"
else
  bad "run RECOVERY --from PARENT --at 03:05:00 exits 0" "$(tail -3 "$work/br.out")"
fi
before() { awk -F, -v t="$2" 'NR == 1 || $1 + 0 <= t' "$1"; }
if cmp -s <(before "$work/p/telemetry.csv" 11100) <(before "$work/br/telemetry.csv" 11100); then
  ok "the branch's telemetry up to 03:05:00 is the parent's"
else
  bad "the branch's telemetry up to 03:05:00 is the parent's"
fi
if grep -q "^11100 proc run $TILTOPS_PROCEDURES/pivot_anomaly.lua\$" "$work/br/operator.txt" &&
   grep -q 'pivot_anomaly,0,pivot claimed' "$work/br/events.csv"; then
  ok "the recovery starts at the branch point, beside the plan, and operator.txt keeps it"
else
  bad "the recovery starts at the branch point, beside the plan, and operator.txt keeps it" "$(head -5 "$work/br/operator.txt")"
fi
if python3 - "$work/br/summary.json" <<'PY'; then ok "summary.json: the parent's plan and the recovery beside it"; else bad "summary.json: the parent's plan and the recovery beside it"; fi
import json, sys
s = json.load(open(sys.argv[1]))
assert s["procedure"]["name"] == "daily_plan", s["procedure"]["name"]
assert [p["name"] for p in s["procedures"]] == ["pivot_anomaly"], s["procedures"]
PY
# The branch replayed from its own operator.txt: the same commands.
if "$bin" run "$TILTOPS_PROCEDURES/daily_plan.lua" --scenario "$work/stuck.lua" --operator "$work/br/operator.txt" \
     --duration 10h --out "$work/br2" >"$work/br2.out" 2>&1 && cmp -s "$work/br/commands.csv" "$work/br2/commands.csv"; then
  ok "the branch's operator.txt replays to the same commands"
else
  bad "the branch's operator.txt replays to the same commands" "$(diff "$work/br/commands.csv" "$work/br2/commands.csv" | head -5)"
fi
cp "$TILTOPS_PROCEDURES/pivot_anomaly.lua" "$work/my recovery.lua"
code=0
"$bin" run "$work/my recovery.lua" --from "$work/p" --at 03:05:00 --out "$work/bad" >"$work/bad.out" 2>&1 || code=$?
if [ "$code" -eq 2 ] && grep -q 'cannot hold a blank' "$work/bad.out" && [ ! -e "$work/bad" ]; then
  ok "a recovery whose path has a blank is refused before anything runs (exit 2)"
else
  bad "a recovery whose path has a blank is refused before anything runs (exit 2)" "exit $code: $(cat "$work/bad.out")"
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
