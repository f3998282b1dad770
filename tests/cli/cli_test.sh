#!/usr/bin/env bash
# End-to-end tests of the tiltops command line: what a user types, what comes back.
# usage: cli_test.sh TILTOPS_BINARY SOURCE_DIR
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

# expect NAME EXIT_CODE STDERR_PATTERN -- command...
expect() {
  local name=$1 code=$2 pattern=$3
  shift 4
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -ne "$code" ]; then
    bad "$name" "exit $rc, expected $code: $(echo "$out" | head -3)"
  elif [ -n "$pattern" ] && ! grep -qE -- "$pattern" <<<"$out"; then
    bad "$name" "output lacks /$pattern/: $(echo "$out" | head -3)"
  else
    ok "$name"
  fi
}

data=$src/tests/scripting/data
expect "help lists every subcommand" 0 "run .*reference|reference" -- "$bin" --help
for sub in run reference plot check test; do
  "$bin" --help | grep -q "tiltops $sub" && ok "help mentions $sub" || bad "help mentions $sub"
done
expect "unknown command" 2 "unknown command 'frobnicate'" -- "$bin" frobnicate
expect "unknown option" 2 "unknown option --durashun" -- "$bin" run --durashun 1d
expect "missing scenario file" 2 "no such file" -- "$bin" run --scenario "$work/nope.lua" --duration 1h --out "$work/x"
expect "scenario syntax error names file:line" 2 "syntax_error.lua:[0-9]+:" -- "$bin" run --scenario "$data/syntax_error.lua" --duration 1h --out "$work/x"
expect "scenario missing field" 2 "inertia_kgm2.Ix is missing" -- "$bin" run --scenario "$data/missing_field.lua" --duration 1h --out "$work/x"
expect "scenario wrong type" 2 "must be a number" -- "$bin" run --scenario "$data/wrong_type.lua" --duration 1h --out "$work/x"
expect "scenario negative inertia" 2 "must be > 0, got -" -- "$bin" run --scenario "$data/negative_inertia.lua" --duration 1h --out "$work/x"
expect "scenario hyperbolic orbit" 2 "orbit.e must be in \[0, 1\)" -- "$bin" run --scenario "$data/hyperbolic_orbit.lua" --duration 1h --out "$work/x"
expect "scenario endless loop" 2 "exceeded .* instructions" -- "$bin" run --scenario "$data/endless_loop.lua" --duration 1h --out "$work/x"
expect "bad duration" 2 "duration" -- "$bin" run --duration 3x --out "$work/x"
expect "absurd duration" 2 "longer than 3650 days" -- "$bin" run --duration 1e300d --out "$work/x"
expect "bad seed" 2 "seed must be a whole number" -- "$bin" run --seed abc --out "$work/x"
printf '3600 hold pivot\n5000 pivot step banana\n' >"$work/bad_operator.txt"
expect "bad operator file names file:line" 2 "bad_operator.txt:2: pivot step must be a number" -- "$bin" run --operator "$work/bad_operator.txt" --duration 1h --out "$work/x"
expect "missing procedure" 2 "no such file" -- "$bin" run "$work/nope.lua" --out "$work/x"

# A real headless run: the run folder and its contents.
expect "headless ground-loop run" 0 "PASS: ok" -- "$bin" run --duration 2h --seed 5 --out "$work/run1"
for f in telemetry.csv commands.csv events.csv operator.txt summary.json; do
  [ -s "$work/run1/$f" ] && ok "run folder has $f" || bad "run folder has $f"
done
header=$(head -1 "$work/run1/telemetry.csv")
for col in t_s roll_deg pitch_deg yaw_deg roll_meas_deg pitch_meas_deg roll_est_deg pitch_est_deg yaw_est_deg \
  roll_ref_deg pitch_ref_deg yaw_ref_deg h_Nms pivot_deg torquer yaw_sigma_deg; do
  grep -qE "(^|,)$col(,|$)" <<<"$header" && ok "telemetry column $col" || bad "telemetry column $col" "$header"
done
rows=$(($(wc -l <"$work/run1/telemetry.csv") - 1))
[ "$rows" -eq 3601 ] && ok "one row per 2-s frame (3601 in 2 h)" || bad "one row per 2-s frame" "$rows rows"
if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['tracking']['yaw']['rms_deg'] >= 0; assert d['performance']['speed_factor'] > 0; assert d['ekf_error']['t_1h'] is not None" "$work/run1/summary.json"; then
  ok "summary.json parses with tracking, ekf_error and performance"
else
  bad "summary.json parses"
fi
# Each instant of the loop is in one phase: the phases add up to at most the run's wall time.
if python3 -c "import json,sys; p=json.load(open(sys.argv[1]))['performance']; parts=sum(p[k] for k in ('sim_s','ekf_s','control_s','record_s','procedure_s')); assert min(p[k] for k in ('sim_s','ekf_s','control_s','record_s','procedure_s')) >= 0; assert parts <= p['wall_s'] + 1e-3, (parts, p['wall_s'])" "$work/run1/summary.json"; then
  ok "summary.json's phases add up to at most wall_s"
else
  bad "summary.json's phases add up to at most wall_s" "$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['performance'])" "$work/run1/summary.json")"
fi
grep -q "pivot_pair,ground_loop" "$work/run1/commands.csv" && ok "commands.csv lists ground-loop pivot pairs" || bad "commands.csv lists pivot pairs"

# Determinism and operator replay: same inputs, byte-identical telemetry.
printf '# an operator session\n1800 hold pivot\n2400 pivot step -0.1\n5400 release pivot\n' >"$work/ops.txt"
"$bin" run --duration 2h --seed 5 --operator "$work/ops.txt" --out "$work/runA" --quiet >/dev/null 2>&1
"$bin" run --duration 2h --seed 5 --operator "$work/runA/operator.txt" --out "$work/runB" --quiet >/dev/null 2>&1
cmp -s "$work/runA/telemetry.csv" "$work/runB/telemetry.csv" && ok "replaying operator.txt gives byte-identical telemetry" || bad "replay byte-identical"
grep -q "pivot_step,operator" "$work/runA/commands.csv" && ok "operator command logged with source operator" || bad "operator command source"
grep -q "suspended: pivot held" "$work/runA/commands.csv" && ok "held axis suspends automatic pivot pairs" || bad "held axis suspends pairs"
cmp -s "$work/run1/telemetry.csv" "$work/runA/telemetry.csv" && bad "operator inputs change the run" || ok "operator inputs change the run"

# Ctrl-C in a long headless run: exit 128+2 and the run folder is written.
"$bin" run --duration 300d --out "$work/sigrun" --quiet >/dev/null 2>&1 &
runpid=$!
sleep 1
kill -INT "$runpid"
wait "$runpid"
rc=$?
# 130 alone is also what a shell reports for a process the signal killed outright: the run
# must have handled it, said so in summary.json, and stopped well short of 300 days.
[ "$rc" -eq 130 ] && ok "Ctrl-C ends a run with exit 130" || bad "Ctrl-C ends a run with exit 130" "exit $rc"
[ -s "$work/sigrun/summary.json" ] && [ -s "$work/sigrun/commands.csv" ] && ok "Ctrl-C still writes the run folder" || bad "Ctrl-C still writes the run folder"
summary_is() {  # summary_is FILE PYTHON_EXPR (d is the summary)
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if ($2) else 1)" "$1" 2>/dev/null
}
summary_is "$work/sigrun/summary.json" "d['result'] == 'interrupted' and d['interrupted'] == 'SIGINT' and d['exit_code'] == 130 and d['simulated_duration_s'] < d['requested_duration_s'] == 300 * 86400" &&
  ok "Ctrl-C: summary.json says interrupted by SIGINT, requested vs simulated" || bad "Ctrl-C: summary.json verdict" "$(grep -E 'result|interrupted' "$work/sigrun/summary.json")"
"$bin" run --duration 30d --out "$work/termrun" --quiet >/dev/null 2>&1 &
runpid=$!
sleep 1
kill -TERM "$runpid"
wait "$runpid"
rc=$?
[ "$rc" -eq 143 ] && summary_is "$work/termrun/summary.json" "d['result'] == 'interrupted' and d['interrupted'] == 'SIGTERM'" &&
  ok "SIGTERM: exit 143, summary.json interrupted by SIGTERM" || bad "SIGTERM verdict" "exit $rc"

# The verdict: an aborted daily plan is not a pass.
printf '1800 proc abort\n' >"$work/abort.txt"
"$bin" run "$src/procedures/daily_plan.lua" --duration 2h --operator "$work/abort.txt" --out "$work/abortrun" --quiet >/dev/null 2>&1
rc=$?
[ "$rc" -eq 1 ] && summary_is "$work/abortrun/summary.json" "d['result'] == 'aborted' and d['exit_code'] == 1" &&
  ok "an aborted procedure: exit 1, result aborted" || bad "aborted procedure verdict" "exit $rc"

# Rejected operator lines: printed with file:line, counted, not a pass; --strict-operator: exit 2.
printf '# ops\n600 note fine\n1200 pivot step 9\n' >"$work/reject.txt"
expect "a rejected operator line is printed with file:line" 1 "reject.txt:3: pivot step 9: rejected: pivot step \\+9.000 deg must be non-zero and within ±8.00 deg" -- \
  "$bin" run --duration 1h --operator "$work/reject.txt" --out "$work/rejrun" --quiet
summary_is "$work/rejrun/summary.json" "d['result'] == 'fail' and d['operator']['rejected'] == 1" &&
  ok "summary.json counts the rejected operator line" || bad "summary.json operator rejections"
expect "--strict-operator: a rejected line exits 2" 2 "reject.txt:3:" -- \
  "$bin" run --duration 1h --operator "$work/reject.txt" --out "$work/rejrun2" --quiet --strict-operator
summary_is "$work/rejrun2/summary.json" "d['result'] == 'error' and d['duration_s'] < 3600" &&
  ok "--strict-operator ends the run at the rejection" || bad "--strict-operator summary"

# Limits: set live, and a paused plan while the day runs out raises the schedule alarm.
printf '60 limit yaw_err red 0.9\n120 limit yaw_err red 0.1\n' >"$work/limit.txt"
expect "limit red inside yellow is rejected" 1 "limit.txt:2: limit yaw_err red 0.1: limit yaw_err red 0.100 deg: red must not be inside yellow" -- \
  "$bin" run --duration 10m --operator "$work/limit.txt" --out "$work/limrun" --quiet
grep -q "limit yaw_err: yellow 0.400 deg, red 0.900 deg" "$work/limrun/events.csv" && ok "limit yaw_err red 0.9 is logged" || bad "limit logged"
printf '600 proc pause\n' >"$work/pause.txt"
"$bin" run "$src/procedures/daily_plan.lua" --duration 90000 --operator "$work/pause.txt" --out "$work/pauserun" --quiet >/dev/null 2>&1
summary_is "$work/pauserun/summary.json" "d['alarms']['by_key']['schedule_dry']['raised'] >= 1" &&
  grep -q "pivot schedule dry for" "$work/pauserun/events.csv" && ok "a paused plan with no plan for day 2 raises the schedule alarm" || bad "paused plan alarm"

# Bad input the model cannot mean: bounded orbit and periods.
geo() { printf 'return { extends = "%s", %s }\n' "$(cd "$src" && pwd)/procedures/scenarios/koreasat_i2.lua" "$1" >"$work/$2.lua"; }
geo 'orbit = { a_km = 1e30 }' huge_a
expect "semi-major axis 1e30 km is refused" 2 "orbit.a_km must be in \\[41164, 43164\\] km" -- "$bin" run --scenario "$work/huge_a.lua" --duration 1h --out "$work/x"
geo 'sensors = { telemetry_period_s = 1e-9 }' fast_tlm
expect "telemetry period 1e-9 s is refused" 2 "sensors.telemetry_period_s must be in \\[0.1, 600\\] s" -- "$bin" run --scenario "$work/fast_tlm.lua" --duration 1h --out "$work/x"
geo 'control = { pitch = { update_s = 1e-9 } }' fast_pitch
expect "pitch update 1e-9 s is refused" 2 "control.pitch.update_s must be in \\[1, 3600\\] s" -- "$bin" run --scenario "$work/fast_pitch.lua" --duration 1h --out "$work/x"
geo 'limits = { yaw_error = { red = 1 } }' bad_limit
expect "an unknown limit is named with a suggestion" 2 "unknown field limits.yaw_error; did you mean yaw_err" -- "$bin" run --scenario "$work/bad_limit.lua" --duration 1h --out "$work/x"
geo 'limits = { yaw_err = { yellow = 0.5, red = 0.3 } }' inside_limit
expect "a scenario red limit inside yellow is refused" 2 "limits: limit yaw_err red 0.300 deg: red must not be inside yellow" -- "$bin" run --scenario "$work/inside_limit.lua" --duration 1h --out "$work/x"

# telemetry decimation: one row a minute in the file, every frame in the summary
expect "a run with --telemetry-every 1m" 0 "" -- "$bin" run --duration 2h --telemetry-every 1m --quiet --out "$work/dec"
expect "a full-rate run of the same" 0 "" -- "$bin" run --duration 2h --quiet --out "$work/full"
[ "$(($(wc -l <"$work/dec/telemetry.csv") - 1))" -eq 121 ] && ok "--telemetry-every 1m: 121 rows for 2 h" \
  || bad "--telemetry-every 1m rows" "$(wc -l <"$work/dec/telemetry.csv")"
awk -F, 'NR == FNR { if (FNR > 1) full[$1] = $0; next } FNR > 1 && full[$1] != $0 { bad = 1 } END { exit bad }' \
  "$work/full/telemetry.csv" "$work/dec/telemetry.csv" && ok "the decimated rows are the full run's rows" || bad "decimated rows differ"
python3 - "$work/full/summary.json" "$work/dec/summary.json" <<'PY' && ok "the summary does not depend on the decimation" || bad "summary differs with --telemetry-every"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for d in (a, b): d.pop("performance", None); d.pop("run", None)
sys.exit(a != b)
PY
expect "--telemetry-every takes the time grammar" 2 "--telemetry-every: duration \"5x\": unknown unit" -- "$bin" run --duration 1h --telemetry-every 5x --out "$work/x"

# reference
expect "reference writes Fig. 2 data" 0 "" -- "$bin" reference --days 1 --out "$work/ref.csv"
head -1 "$work/ref.csv" | grep -q "t_s,t_node_s,roll_ref_deg,pitch_ref_deg,yaw_ref_deg" && ok "reference columns" || bad "reference columns"
[ "$(($(wc -l <"$work/ref.csv") - 1))" -eq 1441 ] && ok "reference: one row a minute for a day" || bad "reference rows"
expect "reference bad days" 2 "--days must be a number in \(0, 3650\] d" -- "$bin" reference --days -1

# plot
if command -v gnuplot >/dev/null; then
  cp "$work/ref.csv" "$work/run1/reference.csv"
  expect "plot makes figures" 0 "fig5_attitude.png" -- "$bin" plot "$work/run1"
  for f in fig2_reference fig5_attitude fig6_pivot fig8_estimation fig9_pointing; do
    [ "$(head -c 4 "$work/run1/$f.png" | od -An -c | tr -d ' ')" = "211PNG" ] && ok "plot $f.png is a PNG" || bad "plot $f.png"
  done
  expect "plot of an empty folder" 2 "no telemetry.csv" -- "$bin" plot "$work"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
