#!/usr/bin/env bash
# Rewind and branch from the command line (issue 11): `tiltops run --from DIR --at T` replays
# the parent's journal up to T and goes on with its own operator file; its telemetry up to T
# is the parent's byte for byte; `tiltops journal` shows the branch; bad --at values, a
# missing or non-journal DIR, conflicting options and a changed scenario are refused with the
# reason and exit 2 (the console's --from/--at the same, before any terminal is needed).
#
# usage: rewind_test.sh TILTOPS_BINARY SOURCE_DIR
set -euo pipefail
BIN=$(readlink -f "${1:?usage: rewind_test.sh TILTOPS_BINARY SOURCE_DIR}")
SRC=$(readlink -f "${2:?usage: rewind_test.sh TILTOPS_BINARY SOURCE_DIR}")
export TILTOPS_PROCEDURES=$SRC/procedures
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "ok: $*"; }
# refused EXPECTED_TEXT ARGS...: exit 2 and the text on stderr.
refused() {
  local want=$1 rc=0
  shift
  "$BIN" "$@" >out.txt 2>err.txt || rc=$?
  ((rc == 2)) || fail "tiltops $*: exit $rc, expected 2 ($(cat err.txt))"
  grep -qF -- "$want" err.txt || fail "tiltops $*: stderr lacks '$want': $(cat err.txt)"
  echo "ok: refused: tiltops $* -> $(head -1 err.txt)"
}

cp "$SRC/procedures/scenarios/koreasat_i2.lua" mine.lua
printf '00:20:00 pitch bias 0.02\n00:40:00 mark before-node\n06:00:00 pitch bias -0.03\n' >ops.txt
"$BIN" run --scenario mine.lua --duration 12h --operator ops.txt --out parent --quiet || fail "the parent run failed"

printf '04:00:00 pitch bias 0.05\n' >other.txt
start=$(date +%s.%N)
"$BIN" run --from parent --at 04:00:00 --operator other.txt --quiet || fail "the branch run failed"
end=$(date +%s.%N)
[[ -d parent-b1 ]] || fail "the branch did not go into parent-b1"
before() { awk -F, -v t="$2" 'NR == 1 || $1 + 0 <= t' "$1"; }
after() { awk -F, -v t="$2" 'NR > 1 && $1 + 0 > t' "$1"; }
n=$(before parent/telemetry.csv 14400 | wc -l)
((n > 7000)) || fail "too few rows before the branch ($n)"
cmp <(before parent/telemetry.csv 14400) <(before parent-b1/telemetry.csv 14400) ||
  fail "the branch's telemetry up to 04:00:00 differs from the parent's"
cmp -s <(after parent/telemetry.csv 21600) <(after parent-b1/telemetry.csv 21600) &&
  fail "the branch's own input changed nothing after 06:00:00"
pass "run --from parent --at 04:00:00: $n telemetry rows byte-identical to the parent's, then its own ($(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }') s)"
grep -q '"parent": "parent"' parent-b1/summary.json || fail "summary.json does not name the parent"
"$BIN" journal parent-b1 >journal.txt
grep -q '^branch of parent at 04:00:00' journal.txt || fail "tiltops journal: no branch line"
grep -q '^── 04:00:00 ── branch' journal.txt || fail "tiltops journal: no divider at the branch time"
[[ $("$BIN" journal parent-b1 --sql "SELECT value FROM run WHERE key = 'branch_t_s'" | tail -1) == 14400.000 ]] ||
  fail "session.db: run.branch_t_s is not 14400.000"
pass "the branch's journal and summary.json name its parent and the branch time"

"$BIN" run --from parent --at before-node --duration 1h --out at-mark --quiet || fail "the branch at a mark failed"
cmp <(before parent/telemetry.csv 2400) <(before at-mark/telemetry.csv 2400) || fail "the mark's branch differs"
grep -q '"at": "mark before-node"' at-mark/summary.json || fail "summary.json does not name the mark"
pass "run --from parent --at before-node: branched at the mark (00:40:00)"

refused 'beyond the end of that run (12:00:00' run --from parent --at 13:00:00
refused 'unknown unit' run --from parent --at 1x
refused 'negative' run --from parent --at -1h
refused 'nor a mark of that run (marks: before-node)' run --from parent --at after-node
refused 'no such run folder' run --from nowhere --at 1h
mkdir -p empty
refused 'no session.db' run --from empty --at 1h
mkdir -p junk && head -c 4096 /dev/urandom >junk/session.db
refused 'not a readable tiltops journal' run --from junk --at 1h
refused '--at needs --from' run --at 1h
refused '--from needs --at' run --from parent
refused '--scenario cannot be given with --from' run --from parent --at 1h --scenario paper_fig5
refused 'before the branch point' run --from parent --at 04:00:00 --operator ops.txt
refused 'beyond the end of that run' --from parent --at 2d
refused 'no such run folder' console --from nowhere --at 1h
echo '-- changed' >>mine.lua
refused 'has changed since that run (journal scenario_hash' run --from parent --at 1h
echo "PASS: rewind from the command line"
