#!/usr/bin/env bash
# Set up tiltops on Debian 12 (as root): install what is missing, build, then
#   bash scripts/bootstrap.sh            open the console on the default scenario
#   bash scripts/bootstrap.sh test       run the whole test suite (what CI runs)
#   bash scripts/bootstrap.sh build      only install and build
# Extra arguments after `console` go to tiltops (e.g. `console --warp 600`).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-console}
[ $# -gt 0 ] && shift

packages=(build-essential cmake pkg-config libeigen3-dev libsundials-dev liblua5.4-dev
          libncurses-dev libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox tmux python3 locales
          libfmt-dev nlohmann-json3-dev libcli11-dev libsqlite3-dev sqlite3 libexpat1-dev liberfa-dev)
# The suite also starts a one-node Slurm cluster (the campaign backend's end-to-end test).
# And clang's libFuzzer for the parsers' fuzz targets (scripts/fuzz.sh).
[ "$mode" = test ] && packages+=(slurm-wlm clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
# Each phase's start on the log, seconds since the script began (CI's 30 minutes are spent here).
phase() { echo "bootstrap: [${SECONDS} s] $*"; }
phase "packages ready; CVODE, then the build"
# Warnings are errors in every mode (Debian 12's g++ 12 builds it clean), and the same
# flags in every mode, so `test` after `console` only builds what is missing.
# CVODE from Debian's source package, compiled at the project's -O2 (scripts/sundials.sh;
# Debian's binary package is built at -O0). Where the source cannot be had: Debian's library.
sundials_dir=$(bash scripts/sundials.sh build/sundials) ||
  { echo "bootstrap: scripts/sundials.sh failed; linking Debian's libsundials" >&2; sundials_dir=; }
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTILTOPS_WERROR=ON \
      ${sundials_dir:+-DSUNDIALS_DIR="$sundials_dir"} >/dev/null
phase "configured; building build/"
if [ "$mode" = console ]; then
  cmake --build build -j"$jobs" --target tiltops   # the console first; tests when asked
else
  cmake --build build -j"$jobs"
fi

case "$mode" in
  test)
    # Then the rooms below the console again, in one clang tree (build-sanitize/, -O0 with
    # line tables: the quickest to build, line numbers in a report; docs/design.md "Build"):
    # their unit tests under AddressSanitizer + UBSan (clang's, which also catches a float
    # cast out of range), and the parsers' libFuzzer targets (scripts/fuzz.sh), which need
    # clang and the same instrumented libraries. One tree instead of a gcc sanitized tree and
    # a clang fuzz tree: 5.5 min to build both on 2 cores, against about 15 min for the two.
    # Left out: the long-run memory test (it measures the Release binary's peak RSS, which
    # ASan's shadow memory changes) and the multi-day physics replays (paper figures, service
    # figures, plan service, the orbit-knowledge days, the disturbed filter, fault detection:
    # the code they run is run by the shorter tests, and under ASan they would take half the
    # pass), neither built nor run; and the journal's 3-day inline-against-threaded replay
    # and its 2.6-day burst of retired commands (built, not run: the journal's short tests
    # run both ways), the ephemeris against ERFA (it runs the tiltops executable, which this
    # tree does not build), and three day- and year-long orbit runs (the secular day, the
    # Sun's intrusions over a day, the year against Cowell; the main suite runs them), so
    # that the whole suite stays inside CI's 30 minutes on 2 cores. Warnings are the gcc
    # build's to fail on (-Werror there). The sanitized build runs beside the main suite, at a
    # lower priority: the suite's longest tests (the console in tmux, the Slurm cluster)
    # mostly wait.
    sanitize_log=build-sanitize.log
    phase "built; the suite, beside it the sanitized and fuzz build (clang, build-sanitize/)"
    fuzz_targets=()
    for f in tests/fuzz/*_fuzz.cpp; do fuzz_targets+=("tiltops_fuzz_$(basename "$f" _fuzz.cpp)"); done
    (
      (
        CXX=clang++ cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTILTOPS_WERROR=OFF -DTILTOPS_FUZZ=ON \
              -DBUILD_TESTING=ON -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O0 -gline-tables-only" \
              ${sundials_dir:+-DSUNDIALS_DIR="$sundials_dir"} \
              -DTILTOPS_TEST_EXCLUDE="(long_run_memory|paper_figures|service_figures|plan_service|disturbed_filter|fault_detection)_test" &&
        nice -n 10 cmake --build build-sanitize -j"$jobs" --target tiltops_sim_tests tiltops_service_tests tiltops_control_tests \
          tiltops_persistence_tests tiltops_scripting_tests tiltops_campaign_tests "${fuzz_targets[@]}"
      ) > "$sanitize_log" 2>&1 || exit 1
      phase "sanitized and fuzz build done" >> "$sanitize_log"
    ) &
    sanitize_build=$!
    suite=0
    ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900 || suite=$?
    phase "the suite done; waiting for the sanitized and fuzz build"
    built=0
    wait "$sanitize_build" || built=$?
    grep -h '^bootstrap: \[' "$sanitize_log" || true
    if [ "$built" -ne 0 ]; then
      echo "bootstrap: the sanitized and fuzz build failed ($sanitize_log):" >&2
      tail -n 60 "$sanitize_log" >&2
      exit 1
    fi
    [ "$suite" -eq 0 ] || exit "$suite"
    phase "the sanitized tests (build log: $sanitize_log):"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-sanitize --output-on-failure -j"$jobs" --timeout 1200 \
            -L '^(sim|service|control|persistence|scripting|campaign)$' -E 'OrbitKnowledge.InclinationError|Journal.ThreadedAndInlineHoldTheSameRows|Journal.ABurstOfRetiredCommands|EphemerisIau2006|SecularRun.OneDayFlies|SessionFaults.SunIntrusionSpikes|SecularDrift.AgreesWithCowell' ||
      exit $?
    # Each parser's fuzz target for 10 s from a copy of its seed corpus: a crash, a leak,
    # an input slower than 5 s or over 1 GiB fails the suite. A smoke test at -O0; to fuzz
    # for real, scripts/fuzz.sh SECONDS (its own -O1 tree, build-fuzz/).
    phase "fuzzing each parser for 10 s (scripts/fuzz.sh; logs in build-sanitize/logs/):"
    FUZZ_BUILD=build-sanitize FUZZ_JOBS=$jobs SUNDIALS_DIR=$sundials_dir bash scripts/fuzz.sh 10
    phase "done"
    ;;
  build)
    echo "bootstrap: built build/tiltops"
    ;;
  console)
    if [ -t 0 ] && [ -t 1 ]; then
      echo "bootstrap: opening the console on the default scenario (? help, q quit)"
      exec build/tiltops "$@"
    fi
    echo "bootstrap: no terminal here for the console; a headless day of the daily plan instead:"
    exec build/tiltops run procedures/daily_plan.lua --duration 1d --out runs/bootstrap "$@"
    ;;
  *)
    echo "usage: bash scripts/bootstrap.sh [console|test|build] [tiltops options]" >&2
    exit 2
    ;;
esac
