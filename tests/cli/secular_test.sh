#!/usr/bin/env bash
# A run on the secular orbit (issue 13, orbit.model = "secular") with the daily plan
# re-planning each day: the telemetry's inclination of date follows `tiltops forecast` (the
# same secular model, integrated on its own) to the CSV's 1e-4 deg, summary.json has the
# orbit day by day, plan_dayN.csv names the orbit knowledge; a two-body run has none of the
# secular columns.
# usage: secular_test.sh TILTOPS_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [ -n "${2:-}" ] && printf '     %s\n' "$2"; }

plan="$src/procedures/daily_plan.lua"
if "$bin" run --scenario koreasat_secular --duration 3d --quiet --out "$work/s" "$plan" 2>"$work/err"; then
  ok "a 3-day secular run with the daily plan exits 0"
else
  bad "a 3-day secular run with the daily plan exits 0" "$(tail -3 "$work/err")"
fi
if "$bin" forecast --scenario koreasat_secular --years 0.01 --out "$work/f.csv" --no-plot >"$work/fout" 2>&1; then
  ok "forecast exits 0"
else
  bad "forecast exits 0" "$(tail -3 "$work/fout")"
fi
# The telemetry's i_deg at t = 0, 1, 2 days against the forecast's i_deg (of date).
worst=$(awk -F, '
  FNR == 1 { for (k = 1; k <= NF; ++k) col[FILENAME, $k] = k; next }
  FILENAME ~ /f.csv$/ { fi[$1 + 0] = $(col[FILENAME, "i_deg"]); next }
  { t = $(col[FILENAME, "t_s"]) + 0; if (t % 86400 == 0 && t <= 172800) ti[t / 86400] = $(col[FILENAME, "i_deg"]) }
  END { w = -1; n = 0
        for (d in ti) { if (!(d in fi)) continue; x = ti[d] - fi[d]; if (x < 0) x = -x; if (x > w) w = x; ++n }
        printf "%s %d\n", w, n }' "$work/f.csv" "$work/s/telemetry.csv")
read -r diff count <<<"$worst"
if [ "${count:-0}" -eq 3 ] && awk -v d="$diff" 'BEGIN { exit !(d >= 0 && d <= 1.01e-4) }'; then
  ok "telemetry i_deg follows the forecast at days 0, 1, 2 (worst $diff deg)"
else
  bad "telemetry i_deg follows the forecast at days 0, 1, 2" "worst '$diff' over '$count' days"
fi
if grep -q '"orbit": {"model": "secular"' "$work/s/summary.json" &&
   grep -o '"days": \[\[1, ' "$work/s/summary.json" >/dev/null; then
  ok "summary.json has the orbit day by day"
else
  bad "summary.json has the orbit day by day" "$(grep -o '"orbit".\{0,120\}' "$work/s/summary.json")"
fi
if grep -q '^[0-9.]*,[^,]*,orbit_knowledge,"K0 scenario 2026-03-19T22:59:41Z",' "$work/s/plan_day2.csv" &&
   grep -q ',inclination,' "$work/s/plan_day3.csv"; then
  ok "plan_dayN.csv names the orbit knowledge and the day's inclination"
else
  bad "plan_dayN.csv names the orbit knowledge" "$(grep orbit "$work/s/plan_day2.csv")"
fi
if grep -q 'day 3 plan: feasible' "$work/s/events.csv"; then
  ok "the plan re-planned day 3 on the drifted orbit"
else
  bad "the plan re-planned day 3" "$(grep -o 'day 3 plan[^"]*' "$work/s/events.csv" | head -2)"
fi

# Two-body: none of it in the telemetry, model two_body in the summary.
if "$bin" run --scenario koreasat_i2 --duration 2h --quiet --out "$work/t" 2>"$work/err2" &&
   ! head -1 "$work/t/telemetry.csv" | grep -q 'i_deg' && grep -q '"orbit": {"model": "two_body"' "$work/t/summary.json"; then
  ok "a two-body run has no secular columns"
else
  bad "a two-body run has no secular columns" "$(head -1 "$work/t/telemetry.csv" | tail -c 80)"
fi

echo "secular: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
