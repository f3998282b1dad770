#!/usr/bin/env bash
# Issue 26, generated scripts and campaign state, end to end:
#  - gnuplot: a backquote or $(...) payload in a scenario name, a campaign name, a parameter
#    value, a run folder or an --out path runs nothing when figures are made (forecast,
#    plot, campaign report) and the figures are still made; a file name with a newline is
#    refused with a clear error;
#  - Slurm: a value with a newline or another control character, an option that is not one,
#    --wrap: refused before anything is submitted (no Slurm needed: the refusal comes first);
#  - campaign state: a relative --out from another directory; a resume (and a Slurm task)
#    after the base scenario, the procedure or an OPM changed is refused naming the file; a
#    half-written, missing or malformed summary.json or run.json is reported unreadable
#    (exit 1) and run again on resume; a manifest with a bad field is refused naming its
#    file and field; an empty run list is a clear error.
#   bash tests/cli/campaign_hostile_test.sh BUILD/tiltops SOURCE_DIR
set -euo pipefail
bin=$(readlink -f "$1")
src=$(readlink -f "$2")
export TILTOPS_PROCEDURES="$src/procedures"
T=$(mktemp -d /tmp/tiltops-hostile.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
mark="$T/pwned"
payload='`touch '"$mark"'` $(touch '"$mark"')'"'q\"d"
# File names cannot hold the absolute $mark (a '/' is a folder): theirs touch PWNED, relative
# to wherever a shell would run it, so any file of that name under $T is a command that ran.
fpayload='`touch PWNED` $(touch PWNED)'
cd "$T"
nopwn() {
  [ ! -e "$mark" ] || fail "$1: a payload ran a shell command"
  [ -z "$(find "$T" -name PWNED)" ] || fail "$1: a payload ran a shell command: $(find "$T" -name PWNED)"
}
# expect_exit CODE TEXT LOG -- command...: the exit code and a text in its output.
expect_exit() {
  local want=$1 text=$2 log=$3
  shift 4
  set +e
  "$@" > "$log" 2>&1
  local rc=$?
  set -e
  [ $rc -eq "$want" ] || fail "exit $rc, expected $want: $* : $(head -c 2000 "$log")"
  grep -qF -- "$text" "$log" || fail "output of $* does not say '$text': $(head -c 2000 "$log")"
}
png() { [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$1 is not a PNG"; }
have_gnuplot=0
command -v gnuplot > /dev/null && have_gnuplot=1

# ---- gnuplot: forecast with a hostile scenario name and --out path.
printf 'return { extends = "koreasat_i2", name = [[forecast %s]] }\n' "$payload" > "$T/name.lua"
fdir="$T/f \`touch $mark\` \$(touch $mark) it's"
mkdir -p "$fdir"
fcsv="$fdir/fc $fpayload.csv"
if [ $have_gnuplot = 1 ]; then
  "$bin" forecast --scenario "$T/name.lua" --years 1 --step 30 --out "$fcsv" > "$T/fc.log" 2>&1 ||
    fail "forecast: $(cat "$T/fc.log")"
  png "$fdir/fc $fpayload.png"
  grep -qF "touch $mark" "$fdir/fc $fpayload.png.gp" || fail "the payload must be in the script, as data"
  nopwn forecast
fi
expect_exit 2 "control characters" "$T/fc_nl.log" -- "$bin" forecast --years 1 --step 30 --out "$T/a
b.csv"
[ ! -e "$T/a
b.csv" ] || fail "forecast with a newline in --out wrote its CSV before the refusal"
expect_exit 2 "forecast --plot" "$T/fc_nl2.log" -- "$bin" forecast --years 1 --step 30 --out "$T/ok.csv" --plot "$T/x
system('touch $mark').png"
nopwn "forecast newline"
echo "forecast: ok"

# ---- gnuplot: tiltops plot of a run folder with a hostile path.
rdir="$T/run \`touch $mark\` \$(touch $mark) it's"
"$bin" run --scenario koreasat_i2 --duration 10m --out "$rdir" --quiet --no-journal > "$T/run.log" 2>&1 ||
  fail "run: $(cat "$T/run.log")"
if [ $have_gnuplot = 1 ]; then
  "$bin" plot "$rdir" > "$T/plot.log" 2>&1 || fail "plot: $(cat "$T/plot.log")"
  png "$rdir/fig5_attitude.png"
  nopwn plot
  nl_dir="$T/run
nl"
  cp -r "$rdir" "$nl_dir"
  expect_exit 2 "control character" "$T/plot_nl.log" -- "$bin" plot "$nl_dir"
fi
echo "plot: ok"

# ---- gnuplot: campaign report with a hostile name, parameter values and folder.
printf '%s\n' 'return {' "  name = [[fig $payload]], scenario = \"koreasat_i2\", duration = \"10m\"," \
  '  metrics = { "tracking.roll.max_deg", "result" },' \
  '  cases = { { ["initial.roll_deg"] = 0.1, ["control.torquer.law"] = "paper" },' \
  '            { ["initial.roll_deg"] = 0.2, ["control.torquer.law"] = "momentum" } },' '}' > "$T/fig.lua"
cdir="$T/camp \`touch $mark\` \$(touch $mark) it's"
"$bin" campaign "$T/fig.lua" --out "$cdir" --jobs 2 > "$T/camp.log" 2>&1 || fail "campaign: $(cat "$T/camp.log")"
if [ $have_gnuplot = 1 ]; then
  grep -q "gnuplot failed" "$T/camp.log" && fail "gnuplot failed: $(cat "$T/camp.log")"
  png "$cdir/figures/tracking_roll_max_deg.png"
fi
nopwn "campaign report"
echo "campaign figures: ok"

# ---- Slurm values: refused before submission, naming the field.
printf '%s\n' 'return { name = "small", scenario = "koreasat_i2", duration = "10m", metrics = { "result" },' \
  '         sweep = { ["initial.roll_deg"] = { 0.1, 0.2 } } }' > "$T/small.lua"
expect_exit 2 "slurm partition" "$T/s1.log" -- "$bin" campaign "$T/small.lua" --out "$T/s1" --backend slurm --partition "ci
hostname"
expect_exit 2 "slurm time" "$T/s2.log" -- "$bin" campaign "$T/small.lua" --out "$T/s2" --backend slurm --time $'1:00\r'
expect_exit 2 "slurm option" "$T/s3.log" -- "$bin" campaign "$T/small.lua" --out "$T/s3" --backend slurm \
  --sbatch-option "--qos=a
#SBATCH --wrap=id"
expect_exit 2 "must be one sbatch option" "$T/s4.log" -- "$bin" campaign "$T/small.lua" --out "$T/s4" --backend slurm \
  --sbatch-option /tmp/evil.sh
expect_exit 2 "not allowed" "$T/s5.log" -- "$bin" campaign "$T/small.lua" --out "$T/s5" --backend slurm --sbatch-option --wrap=id
printf '%s\n' 'return { name = "s", scenario = "koreasat_i2", duration = "10m", metrics = { "result" },' \
  '  sweep = { ["initial.roll_deg"] = { 0.1 } }, slurm = { mem = "1G\nrm -rf /" } }' > "$T/sl.lua"
expect_exit 2 "slurm mem" "$T/s6.log" -- "$bin" campaign "$T/sl.lua" --out "$T/s6" --dry-run
[ ! -e "$T/s6" ] || fail "a refused campaign made its folder"
echo "slurm values: ok"

# ---- A relative --out from another directory (the README's form).
mkdir -p "$T/elsewhere"
(cd "$T/elsewhere" && "$bin" campaign "$T/small.lua" --out runs/small --no-report > "$T/rel.log" 2>&1) ||
  fail "relative --out: $(cat "$T/rel.log")"
for id in 0000 0001; do
  grep -q '"state": "done"' "$T/elsewhere/runs/small/runs/$id/run.json" || fail "relative --out: run $id: $(cat "$T/rel.log")"
done
(cd "$T/elsewhere/runs" && "$bin" campaign report small --no-figures > "$T/rel_report.log" 2>&1) ||
  fail "relative report: $(cat "$T/rel_report.log")"
(cd "$T/elsewhere" && "$bin" campaign-run runs/small 1 > "$T/rel_cr.log" 2>&1) || fail "relative campaign-run: $(cat "$T/rel_cr.log")"
echo "relative --out: ok"

# ---- Resume after an input changed: refused, naming the file (the campaign, and a task).
mkdir -p "$T/inputs"
cp "$src/procedures/orbits/koreasat_116e.opm" "$T/inputs/orbit.opm"
echo 'return { extends = "koreasat_i2", name = "base", orbit = { opm = "orbit.opm" } }' > "$T/inputs/base.lua"
echo 'return { extends = "base.lua", name = "child" }' > "$T/inputs/child.lua"
printf 'wait(60)\nlog("done")\n' > "$T/inputs/proc.lua"
printf '%s\n' 'return { name = "inputs", scenario = "child.lua", procedure = "proc.lua", duration = "10m",' \
  '         metrics = { "result" }, sweep = { ["initial.roll_deg"] = { 0.1, 0.2 } } }' > "$T/inputs/camp.lua"
"$bin" campaign "$T/inputs/camp.lua" --out "$T/in_out" --no-report > "$T/in1.log" 2>&1 || fail "inputs campaign: $(cat "$T/in1.log")"
"$bin" campaign "$T/inputs/camp.lua" --out "$T/in_out" --no-report > "$T/in2.log" 2>&1 || fail "unchanged resume: $(cat "$T/in2.log")"
for f in base.lua proc.lua orbit.opm child.lua; do
  cp "$T/inputs/$f" "$T/inputs/$f.orig"
  if [ "$f" = orbit.opm ]; then
    sed -i '0,/^COMMENT/s/^COMMENT.*/COMMENT changed by the test/' "$T/inputs/$f"
    cmp -s "$T/inputs/$f" "$T/inputs/$f.orig" && echo "COMMENT changed by the test" >> "$T/inputs/$f"
  else
    echo "-- changed" >> "$T/inputs/$f"
  fi
  expect_exit 2 "$T/inputs/$f changed since the campaign was prepared" "$T/in_$f.log" -- \
    "$bin" campaign "$T/inputs/camp.lua" --out "$T/in_out" --no-report
  expect_exit 2 "$T/inputs/$f changed since the campaign was prepared" "$T/in_cr_$f.log" -- "$bin" campaign-run "$T/in_out" 0
  mv "$T/inputs/$f.orig" "$T/inputs/$f"
done
"$bin" campaign "$T/inputs/camp.lua" --out "$T/in_out" --no-report > "$T/in3.log" 2>&1 || fail "restored resume: $(cat "$T/in3.log")"
echo "inputs by hash: ok"

# ---- Unreadable per-run results: reported as such, never a pass; run again on resume.
S="$T/elsewhere/runs/small"
"$bin" campaign report "$S" --no-figures > "$T/whole.log" 2>&1 || fail "the report of a whole campaign must exit 0: $(cat "$T/whole.log")"
head -c 20 "$S/runs/0000/summary.json" > "$T/cut" && mv "$T/cut" "$S/runs/0000/summary.json"
rm "$S/runs/0001/summary.json"
expect_exit 1 "2 unreadable" "$T/unr.log" -- "$bin" campaign report "$S" --no-figures
grep -q "run 0000 unreadable: .*runs/0000/summary.json: unreadable: not complete JSON" "$S/report.md" || fail "report.md: $(cat "$S/report.md")"
grep -q "run 0001 unreadable: .*runs/0001/summary.json: unreadable: cannot open" "$S/report.md" || fail "report.md: $(cat "$S/report.md")"
python3 - "$S" << 'PY' || fail "summary.json must count the unreadable runs"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["unreadable"] == 2 and s["done"] == 0 and len(s["unreadable_runs"]) == 2, s
assert "pass" not in s["metrics"]["result"].get("counts", {}), s["metrics"]["result"]
PY
grep -q "^0000,.*,unreadable," "$S/results.csv" || fail "results.csv: $(cat "$S/results.csv")"
expect_exit 1 "2 unreadable" "$T/unr_status.log" -- "$bin" campaign status "$S"
grep -q "run 0000: unreadable: " "$T/unr_status.log" || fail "status: $(cat "$T/unr_status.log")"
"$bin" campaign "$T/small.lua" --out "$S" --no-report > "$T/rerun.log" 2>&1 || fail "resume of unreadable runs: $(cat "$T/rerun.log")"
grep -q "2 runs (0 done, 2 to run)" "$T/rerun.log" || fail "the unreadable runs must be run again: $(cat "$T/rerun.log")"
echo '{"state": "done", "exit_code": "zero"' > "$S/runs/0001/run.json"
expect_exit 1 "run.json: unreadable: not complete JSON" "$T/rj.log" -- "$bin" campaign status "$S"
echo '{"state": "done", "exit_code": "zero"}' > "$S/runs/0001/run.json"
expect_exit 1 "field exit_code: expected an integer" "$T/rj2.log" -- "$bin" campaign status "$S"
echo "unreadable results: ok"

# ---- A bad manifest field: named with its file; an empty run list: a clear error.
M="$S/campaign.json"
cp "$M" "$T/manifest.orig"
edit() { python3 -c 'import json, sys; m = json.load(open(sys.argv[1])); exec(sys.argv[2]); json.dump(m, open(sys.argv[1], "w"))' "$M" "$1"; }
edit 'm["runs"][1]["id"] = 7'
expect_exit 2 "campaign.json: field runs[1].id: expected a string, got number 7" "$T/m1.log" -- "$bin" campaign status "$S"
expect_exit 2 "campaign.json: field runs[1].id" "$T/m1r.log" -- "$bin" campaign report "$S"
cp "$T/manifest.orig" "$M"
edit 'm["runs"] = []'
expect_exit 2 "field runs: expected a non-empty list" "$T/m2.log" -- "$bin" campaign-run "$S" 0
cp "$T/manifest.orig" "$M"
edit 'm["metrics"] = "result"'
expect_exit 2 "field metrics: expected a list" "$T/m3.log" -- "$bin" campaign report "$S"
cp "$T/manifest.orig" "$M"
edit 'm["runs"][0]["params"]["initial.roll_deg"] = [1]'
expect_exit 2 "field runs[0].params.initial.roll_deg" "$T/m5.log" -- "$bin" campaign-run "$S" 0
head -c 100 "$T/manifest.orig" > "$M"
expect_exit 2 "campaign.json: unreadable: not complete JSON" "$T/m4.log" -- "$bin" campaign status "$S"
cp "$T/manifest.orig" "$M"
echo "manifest fields: ok"
nopwn all
echo "PASS: campaign hostile input"
