#!/usr/bin/env bash
# Faults scheduled in a scenario, headless (issue 11): the run completes, what the ground
# received shows the faults' effects (no frames in a telemetry gap, nan roll/pitch in a
# dropout), the instructor's record has the faults (summary.json "instructor", the
# journal's faults tables) and the operator's never does (events, `tiltops journal`);
# a `fault` line in an --operator file is refused; two runs are byte-identical.
# usage: faults_test.sh TILTOPS_BINARY SOURCE_DIR
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

base="$(cd "$src" && pwd)/procedures/scenarios/koreasat_i2.lua"
cat >"$work/faulty.lua" <<LUA
return {
  extends = "$base",
  name = "koreasat_drill",
  faults = {
    { at = "1h", kind = "telemetry_gap", duration = "10m" },
    { at = "2h", kind = "earth_sensor_dropout", duration = "5m" },
    { at = 9000, kind = "pivot_stuck" },
  },
}
LUA

for run in a b; do
  if "$bin" run --scenario "$work/faulty.lua" --duration 3h --out "$work/$run" >"$work/$run.out" 2>&1; then
    ok "run $run with three scheduled faults exits 0"
  else
    bad "run $run with three scheduled faults exits 0" "$(tail -3 "$work/$run.out")"
  fi
done
tlm="$work/a/telemetry.csv"
in_gap=$(awk -F, 'NR > 1 && $1 + 0 >= 3600 && $1 + 0 < 4200' "$tlm" | wc -l)
around=$(awk -F, 'NR > 1 && $1 + 0 >= 3000 && $1 + 0 < 4800' "$tlm" | wc -l)
if [ "$in_gap" -eq 0 ] && [ "$around" -eq 600 ]; then
  ok "no frame reached the ground in the 10-min gap (600 around it)"
else
  bad "no frame reached the ground in the gap" "$in_gap rows in the gap, $around around it"
fi
col=$(head -1 "$tlm" | tr ',' '\n' | grep -n '^roll_meas' | cut -d: -f1)
nan=$(awk -F, -v c="$col" 'NR > 1 && $1 + 0 >= 7200 && $1 + 0 < 7500 && $c == "nan"' "$tlm" | wc -l)
if [ -n "$col" ] && [ "$nan" -eq 150 ]; then
  ok "the 5-min dropout leaves 150 frames without roll"
else
  bad "the dropout leaves 150 frames without roll" "column $col, $nan nan rows"
fi
if grep -q '"instructor"' "$work/a/summary.json" && grep -q '"frames_lost": *300' "$work/a/summary.json" ||
   grep -q '"frames_lost":300' "$work/a/summary.json"; then
  ok "summary.json has the instructor section (300 frames lost)"
else
  bad "summary.json has the instructor section" "$(grep instructor "$work/a/summary.json" | head -c 300)"
fi
if [ "$(sqlite3 "$work/a/session.db" 'SELECT count(*) FROM faults')" = 3 ] &&
   [ "$(sqlite3 "$work/a/session.db" "SELECT count(*) FROM fault_events WHERE text LIKE '%pivot_stuck begins%'")" = 1 ]; then
  ok "the journal's faults tables hold the three faults and their onsets"
else
  bad "the journal's faults tables hold the faults" "$(sqlite3 "$work/a/session.db" 'SELECT * FROM fault_events' 2>&1 | head -5)"
fi
if ! grep -qi 'fault' "$work/a/events.csv" && [ "$(sqlite3 "$work/a/session.db" "SELECT count(*) FROM events WHERE text LIKE '%fault%'")" = 0 ] &&
   ! "$bin" journal "$work/a" 2>&1 | grep -qi 'fault'; then
  ok "the operator's log never mentions a fault"
else
  bad "the operator's log never mentions a fault" "$(grep -i fault "$work/a/events.csv" | head -3)"
fi
if cmp -s "$work/a/telemetry.csv" "$work/b/telemetry.csv" && cmp -s "$work/a/commands.csv" "$work/b/commands.csv"; then
  ok "two runs with faults are byte-identical"
else
  bad "two runs with faults are byte-identical"
fi
printf '00:10:00 fault pivot stuck\n' >"$work/ops.txt"
if "$bin" run --scenario "$base" --duration 1h --operator "$work/ops.txt" --out "$work/ops" >"$work/ops.out" 2>&1; then
  bad "a fault line in an --operator file is refused" "exit 0"
elif grep -q 'instructor' "$work/ops.out"; then
  ok "a fault line in an --operator file is refused (instructor command)"
else
  bad "a fault line in an --operator file is refused with a reason" "$(head -3 "$work/ops.out")"
fi
cat >"$work/bad.lua" <<LUA
return { extends = "$base", faults = { { at = "1h", kind = "pivot_stuck", duration = "-2h" } } }
LUA
if "$bin" run --scenario "$work/bad.lua" --duration 1h --out "$work/bad" >"$work/bad.out" 2>&1; then
  bad "a negative fault duration is refused" "exit 0"
elif grep -q 'faults\[1\].duration' "$work/bad.out"; then
  ok "a negative fault duration is refused, naming faults[1].duration"
else
  bad "a negative fault duration is refused naming the field" "$(head -3 "$work/bad.out")"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
