#!/usr/bin/env bash
# `tiltops campaign` end to end with the local backend: bad campaigns refused before any run
# (naming the entry), deterministic draws, resume, a crash and a timeout recorded without
# stopping the campaign, `campaign-run`, `status` and the report files.
#   bash tests/cli/campaign_test.sh BUILD/tiltops SOURCE_DIR
set -euo pipefail
bin=$(readlink -f "$1")
src=$(readlink -f "$2")
export TILTOPS_PROCEDURES="$src/procedures"
T=$(mktemp -d /tmp/tiltops-campaign.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# refuse NAME EXPECTED-TEXT LUA-BODY: exit 2, the message names the entry, no folder made.
refuse() {
  printf 'return {\n  scenario = "koreasat_i2", duration = "10m", metrics = { "result" },\n%s\n}\n' "$3" > "$T/$1.lua"
  set +e
  "$bin" campaign "$T/$1.lua" --out "$T/out_$1" > "$T/$1.out" 2>&1
  local rc=$?
  set -e
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2: $(cat "$T/$1.out")"
  grep -qF -- "$2" "$T/$1.out" || fail "$1: message does not say '$2': $(cat "$T/$1.out")"
  [ ! -e "$T/out_$1" ] || fail "$1: the campaign folder was created before the refusal"
}
refuse bad_path 'sweep["orbit.i_dg"]: scenario runs/check/scenario.lua: unknown field orbit.i_dg; did you mean i_deg?' \
  'sweep = { ["orbit.i_dg"] = { 1, 2 } },'
refuse bad_section 'monte_carlo.vary["orbitt.i_deg"]' \
  'monte_carlo = { runs = 3, vary = { ["orbitt.i_deg"] = normal(2, 0.1) } },'
refuse negative_sigma 'monte_carlo.vary["initial.roll_deg"] normal(mu, sigma): sigma must be >= 0, got -0.3' \
  'monte_carlo = { runs = 3, vary = { ["initial.roll_deg"] = normal(0, -0.3) } },'
refuse empty_sweep 'sweep must name at least one field' 'sweep = {},'
refuse empty_values 'sweep["orbit.i_deg"] must be a non-empty list of values' 'sweep = { ["orbit.i_deg"] = {} },'
refuse out_of_range 'run 0001 (orbit.i_deg = 200): scenario runs/0001/scenario.lua: orbit.i_deg must be in [0, 180], got 200' \
  'sweep = { ["orbit.i_deg"] = { 1, 200 } },'
refuse bad_uniform 'uniform(a, b): b must be >= a, got a = 2, b = 1' \
  'monte_carlo = { runs = 2, vary = { ["orbit.i_deg"] = uniform(2, 1) } },'
refuse zero_runs 'monte_carlo.runs must be in [1, 1000000], got 0' 'monte_carlo = { runs = 0 },'
refuse both 'needs exactly one of sweep' 'sweep = { ["orbit.i_deg"] = {1} }, monte_carlo = { runs = 2 },'
refuse unknown_field 'metric is not a campaign field' 'metric = "x", sweep = { ["orbit.i_deg"] = {1} },'
refuse undefined_global "undefined global 'gauss'" 'monte_carlo = { runs = 2, vary = { ["orbit.i_deg"] = gauss(2, 1) } },'
refuse seed_path 'not extends, seed or name' 'sweep = { ["seed"] = { 1, 2 } },'
refuse bad_every 'telemetry_every must be a duration such as "1m", or "frame"' \
  'telemetry_every = "often", sweep = { ["orbit.i_deg"] = {1} },'
refuse bad_journal 'journal must be true or false' 'journal = "yes", sweep = { ["orbit.i_deg"] = {1} },'
echo "refusals: ok"

# Deterministic draws: the same file gives the same scenarios; another seed0 others.
cat > "$T/mc.lua" <<'EOF'
return {
  name = "mc", scenario = "paper_fig8", duration = "10m",
  metrics = { "ekf_error.t_30min.yaw_deg", "tracking.roll.max_deg", "result" },
  bands = { "yaw_ekf_err_deg" },
  consistency = { { error = "tracking.roll.mean_deg", sigma = "tracking.roll.rms_deg" } },
  monte_carlo = { runs = 6, seed0 = 7, vary = {
    ["initial.roll_deg"] = normal(0.5, 0.2), ["control.torquer.law"] = choice{ "paper", "momentum" } } },
}
EOF
"$bin" campaign "$T/mc.lua" --out "$T/mc_a" --dry-run 2> /dev/null
"$bin" campaign "$T/mc.lua" --out "$T/mc_b" --dry-run 2> /dev/null
for id in 0000 0005; do
  cmp -s "$T/mc_a/runs/$id/scenario.lua" "$T/mc_b/runs/$id/scenario.lua" || fail "run $id drew differently twice"
done
grep -q "seed = 12," "$T/mc_a/runs/0005/scenario.lua" || fail "run 5 of seed0 = 7 must have seed 12: $(cat "$T/mc_a/runs/0005/scenario.lua")"
[ "$(grep -h roll_deg "$T"/mc_a/runs/*/scenario.lua | sort -u | wc -l)" -eq 6 ] || fail "6 runs must draw 6 different rolls"
sed 's/seed0 = 7/seed0 = 8/' "$T/mc.lua" > "$T/mc8.lua"
"$bin" campaign "$T/mc8.lua" --out "$T/mc_c" --dry-run 2> /dev/null
cmp -s "$T/mc_a/runs/0001/scenario.lua" "$T/mc_c/runs/0000/scenario.lua" && fail "seed0 = 8 run 0 must not repeat seed0 = 7 run 1"
[ ! -e "$T/mc_a/runs/0000/telemetry.csv" ] || fail "--dry-run ran something"
echo "draws: ok"

# Run, report, resume.
"$bin" campaign "$T/mc.lua" --out "$T/mc_a" --jobs 2 > "$T/run1.out" 2> "$T/run1.err" || fail "campaign: $(cat "$T/run1.err")"
grep -q "6 runs (0 done, 6 to run)" "$T/run1.err" || fail "first invocation: $(cat "$T/run1.err")"
for f in results.csv summary.json report.md figures/report.gp figures/band_yaw_ekf_err_deg.png figures/hist_tracking_roll_max_deg.png; do
  [ -s "$T/mc_a/$f" ] || fail "report file $f missing"
done
[ "$(wc -l < "$T/mc_a/results.csv")" -eq 7 ] || fail "results.csv must have a header and 6 rows"
# By default a run keeps a telemetry row a minute (10 min: t = 0 ... 600 s and the header) and
# no session journal; the summary still saw every 2-s frame.
[ "$(wc -l < "$T/mc_a/runs/0000/telemetry.csv")" -eq 12 ] || fail "a campaign run's telemetry must be one row a minute"
[ ! -e "$T/mc_a/runs/0000/session.db" ] || fail "a campaign run keeps no session.db unless asked"
grep -q -- "--telemetry-every 1m" "$T/mc_a/runs/0000/command.txt" || fail "command.txt: $(cat "$T/mc_a/runs/0000/command.txt")"
head -1 "$T/mc_a/results.csv" | grep -qx "id,seed,state,exit_code,control.torquer.law,initial.roll_deg,ekf_error.t_30min.yaw_deg,tracking.roll.max_deg,result" ||
  fail "results.csv header: $(head -1 "$T/mc_a/results.csv")"
python3 - "$T/mc_a" <<'EOF' || fail "summary.json statistics"
import json, sys, csv, statistics
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
rows = list(csv.DictReader(open(d + "/results.csv")))
v = sorted(float(r["tracking.roll.max_deg"]) for r in rows)
m = s["metrics"]["tracking.roll.max_deg"]
assert m["n"] == 6 and m["failures"] == 0, m
assert abs(m["mean"] - statistics.mean(v)) < 1e-9 and abs(m["std"] - statistics.stdev(v)) < 1e-9, (m, v)
# type-7 percentile: h = q (n - 1)
h = 0.95 * 5; lo = int(h)
assert abs(m["p95"] - (v[lo] + (h - lo) * (v[lo + 1] - v[lo]))) < 1e-9, m
assert abs(m["p50"] - (v[2] + v[3]) / 2) < 1e-9 and m["min"] == v[0] and m["max"] == v[-1], m
assert s["metrics"]["result"]["counts"]["pass"] + s["metrics"]["result"]["counts"].get("fail", 0) == 6
assert s["throughput"]["runs"] == 6 and s["consistency"][0]["n"] == 6
EOF
mtime=$(stat -c %Y "$T/mc_a/runs/0002/telemetry.csv")
"$bin" campaign "$T/mc.lua" --out "$T/mc_a" --no-report 2> "$T/run2.err" || fail "resume: $(cat "$T/run2.err")"
grep -q "6 runs (6 done, 0 to run)" "$T/run2.err" || fail "second invocation must run nothing: $(cat "$T/run2.err")"
rm "$T/mc_a/runs/0004/run.json"
"$bin" campaign "$T/mc.lua" --out "$T/mc_a" --no-report 2> "$T/run3.err" || fail "resume: $(cat "$T/run3.err")"
grep -q "6 runs (5 done, 1 to run)" "$T/run3.err" || fail "third invocation must run only 0004: $(cat "$T/run3.err")"
[ "$(stat -c %Y "$T/mc_a/runs/0002/telemetry.csv")" = "$mtime" ] || fail "a done run was run again"
set +e
"$bin" campaign "$T/mc8.lua" --out "$T/mc_a" > "$T/other.out" 2>&1
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "holds a different campaign" "$T/other.out" || fail "another campaign into the same folder: exit $rc $(cat "$T/other.out")"
# campaign-run by index, as a Slurm task does it; its result equals the pool's.
cp "$T/mc_a/runs/0003/telemetry.csv" "$T/tel3.csv"
"$bin" campaign-run "$T/mc_a" 3 > "$T/cr.out" || fail "campaign-run: $(cat "$T/cr.out")"
grep -q "0003: done" "$T/cr.out" || fail "campaign-run: $(cat "$T/cr.out")"
cmp -s "$T/tel3.csv" "$T/mc_a/runs/0003/telemetry.csv" || fail "campaign-run must reproduce the run byte for byte"
echo "run, report, resume: ok"

# journal = true and telemetry_every = "frame": every run keeps session.db and every frame.
cat > "$T/full.lua" <<'EOF'
return {
  name = "full", scenario = "koreasat_i2", duration = "10m", metrics = { "result" },
  telemetry_every = "frame", journal = true, sweep = { ["initial.roll_deg"] = { 0.1 } },
}
EOF
"$bin" campaign "$T/full.lua" --out "$T/full" --no-report 2> "$T/full.err" || fail "full: $(cat "$T/full.err")"
[ "$(wc -l < "$T/full/runs/0000/telemetry.csv")" -eq 302 ] || fail "telemetry_every = frame must keep all 301 frames"
[ "$(sqlite3 "$T/full/runs/0000/session.db" 'PRAGMA integrity_check')" = ok ] || fail "journal = true must keep session.db"
echo "telemetry and journal options: ok"

# A crash and a timeout are recorded; the campaign goes on to the end and exits 1. The
# timed-out run is 400 days (about half a minute here): 60 days came to finish inside the
# 6-s timeout once the runs got faster.
cat > "$T/long.lua" <<'EOF'
return {
  name = "long", scenario = "koreasat_i2", duration = "400d", timeout = "6",
  metrics = { "result" }, sweep = { ["initial.roll_deg"] = { 0.1, 0.2 } },
}
EOF
"$bin" campaign "$T/long.lua" --out "$T/long" --jobs 1 --no-report > "$T/long.out" 2>&1 &
pid=$!
child=""
for _ in $(seq 100); do
  child=$(pgrep -P "$pid" || true)
  [ -n "$child" ] && break
  sleep 0.1
done
[ -n "$child" ] || fail "no run started"
sleep 0.5
kill -SEGV "$child"
set +e
wait "$pid"
rc=$?
set -e
[ $rc -eq 1 ] || fail "a campaign with failed runs must exit 1, got $rc: $(cat "$T/long.out")"
grep -q '"state": "crashed"' "$T/long/runs/0000/run.json" && grep -q '"signal": 11' "$T/long/runs/0000/run.json" ||
  fail "run 0000 must be recorded as crashed by signal 11: $(cat "$T/long/runs/0000/run.json")"
grep -q '"state": "timeout"' "$T/long/runs/0001/run.json" || fail "run 0001 must time out: $(cat "$T/long/runs/0001/run.json")"
set +e
"$bin" campaign status "$T/long" > "$T/status.out"
rc=$?
set -e
[ $rc -eq 1 ] && grep -q "0 done, 2 failed" "$T/status.out" && grep -q "run 0000: crashed" "$T/status.out" ||
  fail "status: exit $rc $(cat "$T/status.out")"
echo "crash and timeout: ok"
echo "PASS: campaign"
