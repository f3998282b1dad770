#!/usr/bin/env bash
# The Slurm backend end to end on a real Slurm: a one-node cluster on 127.0.0.1 (Debian's
# slurm-wlm: slurmctld + slurmd, AuthType=auth/none, every path in a temporary folder), a
# 20-run Monte-Carlo campaign submitted as one job array, its results compared byte for byte
# with the local backend's (telemetry, commands, events; summary.json without its wall-time
# "performance" line), then a resume through --detach and `campaign status`.
# The daemons are killed on every exit path. Needs root and slurm-wlm (scripts/bootstrap.sh).
#   bash tests/cli/slurm_campaign_test.sh BUILD/tiltops SOURCE_DIR
set -euo pipefail
bin=$(readlink -f "$1")
src=$(readlink -f "$2")
export TILTOPS_PROCEDURES="$src/procedures"

fail() { echo "FAIL: $*" >&2; exit 1; }
for tool in slurmctld slurmd sbatch squeue sinfo scancel python3; do
  command -v "$tool" >/dev/null || fail "$tool not found: install slurm-wlm (scripts/bootstrap.sh does)"
done
[ "$(id -u)" -eq 0 ] || fail "the test cluster runs its daemons as root; run as root"

T=$(mktemp -d /tmp/tiltops-slurm.XXXXXX)
export SLURM_CONF="$T/slurm.conf"
cleanup() {
  set +e
  scancel --quiet --user=root >/dev/null 2>&1
  for d in slurmd slurmctld; do
    [ -f "$T/$d.pid" ] && kill "$(cat "$T/$d.pid")" 2>/dev/null
  done
  for _ in $(seq 50); do
    alive=0
    for d in slurmd slurmctld; do
      [ -f "$T/$d.pid" ] && kill -0 "$(cat "$T/$d.pid")" 2>/dev/null && alive=1
    done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for d in slurmd slurmctld; do
    [ -f "$T/$d.pid" ] && kill -9 "$(cat "$T/$d.pid")" 2>/dev/null
  done
  if [ "${keep:-0}" = 1 ]; then echo "kept $T" >&2; else rm -rf "$T"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Two free ports, so that a Slurm on this machine (or a second run of this test) is untouched.
read -r p1 p2 < <(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1",0)) for x in s]
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
mkdir -p "$T/state" "$T/spool"
cat > "$SLURM_CONF" <<EOF
ClusterName=tiltopsci
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$p1
SlurmdPort=$p2
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=500 State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -i || fail "slurmctld did not start: $(tail -5 "$T/slurmctld.log" 2>/dev/null)"
slurmd || fail "slurmd did not start: $(tail -5 "$T/slurmd.log" 2>/dev/null)"
for i in $(seq 150); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  [ "$i" -eq 150 ] && fail "the node never became idle (sinfo: '$state'); slurmctld.log: $(tail -5 "$T/slurmctld.log")"
  sleep 0.2
done
echo "slurm: $(slurmctld -V), node $host idle on ports $p1/$p2"

cat > "$T/mc.lua" <<'EOF'
return {
  name = "slurm_e2e",
  scenario = "koreasat_i2",
  procedure = "daily_plan.lua",
  duration = "1h",
  timeout = "5m",
  metrics = { "tracking.roll.max_deg", "tracking.yaw.rms_deg", "torquer.duty", "result" },
  monte_carlo = {
    runs = 20, seed0 = 100,
    vary = {
      ["initial.roll_deg"] = normal(0.5, 0.1),
      ["sensors.earth_sensor_noise_var_rad2"] = uniform(4e-8, 1.2e-7),
      ["control.torquer.law"] = choice{ "paper", "momentum" },
    },
  },
}
EOF

"$bin" campaign "$T/mc.lua" --out "$T/local" --jobs 2 --no-report > "$T/local.log" 2>&1 || fail "local backend: $(cat "$T/local.log")"
"$bin" campaign "$T/mc.lua" --out "$T/slurm" --backend slurm --poll 0.5 --time 00:05:00 --mem 100M \
  --sbatch-option=--job-name=tiltops-ci > "$T/slurm.log" 2>&1 || fail "slurm backend: $(cat "$T/slurm.log")"
grep -q "submitted Slurm job array" "$T/slurm.log" || fail "no job array submitted: $(cat "$T/slurm.log")"
# Issue 26: the options are sbatch arguments (recorded in sbatch.json), never script lines.
grep -q -- '"--job-name=tiltops-ci"' "$T/slurm/slurm/sbatch.json" || fail "extra sbatch option missing from sbatch.json"
grep -q -- '"--mem=100M"' "$T/slurm/slurm/sbatch.json" || fail "--mem missing from sbatch.json"
grep -q "SBATCH" "$T/slurm/slurm/job.sh" && fail "job.sh must hold no #SBATCH line: $(cat "$T/slurm/slurm/job.sh")"
job=$(grep -o "submitted Slurm job array [0-9]*" "$T/slurm.log" | head -1 | awk '{print $NF}')
if command -v scontrol > /dev/null && scontrol show job "$job" > "$T/job.txt" 2>/dev/null; then
  grep -q "JobName=tiltops-ci" "$T/job.txt" || fail "the job name given as an argument: $(cat "$T/job.txt")"
fi
ls "$T"/slurm/slurm/*_*.out >/dev/null || fail "no Slurm task output in $T/slurm/slurm"

compare() {  # every run folder of $1 against $2
  local n=0
  for d in "$1"/runs/*/; do
    id=$(basename "$d")
    grep -q '"state": "done"' "$d/run.json" || fail "run $id in $1 is not done: $(cat "$d/run.json" 2>/dev/null)"
    for f in telemetry.csv commands.csv events.csv operator.txt scenario.lua; do
      cmp -s "$d/$f" "$2/runs/$id/$f" || fail "run $id: $f differs between $1 and $2"
    done
    cmp -s <(grep -v '"performance"' "$d/summary.json") <(grep -v '"performance"' "$2/runs/$id/summary.json") ||
      fail "run $id: summary.json differs: $(diff <(grep -v '"performance"' "$d/summary.json") <(grep -v '"performance"' "$2/runs/$id/summary.json") | head -5)"
    n=$((n + 1))
  done
  [ "$n" -eq 20 ] || fail "expected 20 runs in $1, found $n"
}
compare "$T/local" "$T/slurm"
"$bin" campaign report "$T/local" --no-figures > /dev/null
"$bin" campaign report "$T/slurm" --no-figures > /dev/null
cmp -s "$T/local/results.csv" "$T/slurm/results.csv" || fail "results.csv differs: $(diff "$T/local/results.csv" "$T/slurm/results.csv" | head)"
echo "slurm: 20 runs identical to the local backend's"

# Resume on Slurm: forget three runs, submit detached, follow with `campaign status`.
rm -f "$T"/slurm/runs/{0003,0011,0019}/run.json
"$bin" campaign status "$T/slurm" > "$T/status.log" && fail "status with 3 runs missing must exit 1"
grep -q "17 done, 0 failed, 3 not run yet" "$T/status.log" || fail "status: $(cat "$T/status.log")"
"$bin" campaign "$T/mc.lua" --out "$T/slurm" --backend slurm --detach > "$T/detach.log" 2>&1 || fail "detach: $(cat "$T/detach.log")"
grep -q "3 runs, --array=3,11,19" "$T/detach.log" || fail "the resume must submit exactly the 3 missing runs: $(cat "$T/detach.log")"
for i in $(seq 300); do
  if "$bin" campaign status "$T/slurm" > "$T/status.log" 2>&1; then break; fi
  [ "$i" -eq 300 ] && fail "the detached runs never finished: $(cat "$T/status.log")"
  sleep 0.2
done
grep -q "20 done" "$T/status.log" || fail "status after the resume: $(cat "$T/status.log")"
compare "$T/local" "$T/slurm"
echo "PASS: slurm campaign (20 runs, resume of 3 with --detach) equals the local backend"
