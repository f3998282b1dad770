#!/usr/bin/env bash
# The libFuzzer targets of tests/fuzz/, one per parser (issue 26):
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]
# builds build-fuzz/ (clang++, -DTILTOPS_FUZZ=ON: ASan + UBSan + libFuzzer) when needed, then
# runs each TARGET (default: all) for SECONDS (default 300) from a copy of its seed corpus
# tests/fuzz/corpus/<target>/ in build-fuzz/corpus/<target>/ (what a run finds is kept there
# for the next run; the repository is never written). A crash, a leak, an input slower than
# 5 s or one that takes more than 1 GiB fails the target: its reproducer is left in
# build-fuzz/findings/<target>/ and `build-fuzz/tests/fuzz/tiltops_fuzz_<target> FILE`
# replays it. One line per target says what happened; the exit status is 1 if any failed.
# SECONDS = 0 only builds. FUZZ_JOBS=N runs N targets at a time (default 1); SUNDIALS_DIR
# as for the main build; FUZZ_BUILD as below.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
[ $# -gt 0 ] && shift
case "$seconds" in '' | *[!0-9]*) echo "usage: bash scripts/fuzz.sh [SECONDS] [TARGET...]" >&2; exit 2 ;; esac
all=()
for f in tests/fuzz/*_fuzz.cpp; do
  name=$(basename "$f" _fuzz.cpp)
  all+=("$name")
done
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")
for t in "${targets[@]}"; do
  [ -f "tests/fuzz/${t}_fuzz.cpp" ] || { echo "fuzz: no target $t (targets: ${all[*]})" >&2; exit 2; }
done

# FUZZ_BUILD=DIR: an existing tree with the fuzz targets (scripts/bootstrap.sh test's
# build-sanitize/, which holds them beside the sanitized unit tests) instead of build-fuzz/.
build=${FUZZ_BUILD:-build-fuzz}
if [ ! -f "$build/CMakeCache.txt" ]; then
  CXX=${FUZZ_CXX:-clang++} cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTILTOPS_FUZZ=ON \
    -DTILTOPS_WERROR=OFF -DBUILD_TESTING=OFF -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    ${SUNDIALS_DIR:+-DSUNDIALS_DIR="$SUNDIALS_DIR"} >/dev/null || exit 1
fi
cmake --build "$build" -j"$(nproc 2>/dev/null || echo 2)" --target "${targets[@]/#/tiltops_fuzz_}" >"$build/build.log" 2>&1 ||
  { tail -n 40 "$build/build.log" >&2; echo "fuzz: the build failed ($build/build.log)" >&2; exit 1; }
[ "$seconds" -eq 0 ] && { echo "fuzz: built ${#targets[@]} targets in $build/tests/fuzz/"; exit 0; }

# One target: its result line on stdout, its log in build-fuzz/logs/<target>.log.
run_one() {
  local t=$1 corpus=$build/corpus/$1 findings=$build/findings/$1 log=$build/logs/$1.log
  mkdir -p "$corpus" "$findings" "$build/logs"
  cp -n "tests/fuzz/corpus/$t/"* "$corpus/" 2>/dev/null
  local rc=0
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/tests/fuzz/tiltops_fuzz_$t" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=1024 \
    -artifact_prefix="$findings/" -print_final_stats=1 "$corpus" >"$log" 2>&1 || rc=$?
  local runs cov
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*$')
  if [ "$rc" -eq 0 ]; then
    echo "fuzz $t: ok, ${runs:-?} inputs in ${seconds} s, coverage ${cov:-?} edges, corpus $(ls "$corpus" | wc -l) files"
  else
    local what artifact
    what=$(grep -m 1 -o 'ERROR: [A-Za-z]*: [a-z-]*\|ERROR: libFuzzer: [a-z-]*\|runtime error: .*\|==[0-9]*== ERROR: [A-Za-z]*' "$log" | head -n 1)
    artifact=$(grep -o "Test unit written to .*" "$log" | tail -n 1 | sed 's/Test unit written to //')
    echo "fuzz $t: FAILED (exit $rc: ${what:-see the log}) reproducer ${artifact:-none} log $log"
    return 1
  fi
}

jobs=${FUZZ_JOBS:-1}
failed=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || failed=1; done
[ "$failed" -eq 0 ] || { echo "fuzz: a target failed (reproducers in $build/findings/)" >&2; exit 1; }
echo "fuzz: ${#targets[@]} targets, ${seconds} s each, no crash, leak, timeout or OOM"
