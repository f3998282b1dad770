#!/usr/bin/env bash
# Every figure docs/physics.md quotes from a run, measured by the program:
#
#   scripts/physics-tables.sh [--quick] [--check | --update] [--doc FILE] [--reuse] TILTOPS OUT
#
# runs what each table needs (`tiltops run`, `reference`, `ephemeris`, `forecast`) into
# OUT/runs/ and writes OUT/<table>.md, one markdown table each (scripts/physics_tables.py
# computes them). docs/physics.md carries each table verbatim between <!-- table:NAME -->
# and <!-- /table -->: --check compares them (exit 1 on any difference, with the diff),
# --update writes them into the document. --quick makes only the short tables (about 20 s
# of runs on 2 cores: what the suite checks, tests/cli/physics_tables_test.sh); without it
# also the long ones (the torquer sweep, 60 days and a year on the secular orbit: about
# 3 minutes on an idle machine). The year's wall time and memory (year_perf) are written,
# never compared. --doc compares with (or updates) another copy of the document; --reuse
# takes the tables an earlier call left in OUT instead of measuring again.
set -euo pipefail

usage() {
  echo "usage: $0 [--quick] [--check | --update] [--doc FILE] [--reuse] TILTOPS OUT" >&2
  exit 2
}

quick=0
mode=
doc=
reuse=0
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=1 ;;
    --check | --update) mode=$1 ;;
    --doc)
      [ $# -ge 2 ] || usage
      doc=$2
      shift ;;
    --reuse) reuse=1 ;;
    -h | --help) usage ;;
    -*) echo "$0: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
  shift
done
[ $# -eq 2 ] || usage
tiltops=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
[ -x "$tiltops" ] || { echo "$0: $1 is not an executable" >&2; exit 2; }
mkdir -p "$2/runs"
out=$(cd "$2" && pwd)
runs=$out/runs
src=$(cd "$(dirname "$0")/.." && pwd)
doc=${doc:-$src/docs/physics.md}
[ -f "$doc" ] || { echo "$0: no document $doc" >&2; exit 2; }
tables=$src/scripts/physics_tables.py
jobs=${PHYSICS_TABLES_JOBS:-2}

# The short tables and the long ones; each is scripts/physics_tables.py's t_<name>.
quick_tables="constants figures fig8 eq8 reference pivot settling seoul disturbed service ephemeris forecast orbit_error"
long_tables="torquer_sweep secular60 year"
unchecked_tables="year_perf"

# A job is NAME and the tiltops arguments; $jobs run at once. Its output goes to
# runs/NAME.txt (the i11 set and the forecast's verdict are read from there), its errors to
# runs/NAME.log; a failed job ends the script with its log.
running=0
job() {
  local name=$1
  shift
  if [ $running -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
  (
    if ! "$tiltops" "$@" >"$runs/$name.txt" 2>"$runs/$name.log"; then
      echo "$0: tiltops $* failed:" >&2
      cat "$runs/$name.log" >&2
      exit 1
    fi
  ) &
  running=$((running + 1))
}
run() {  # NAME SCENARIO DURATION [more tiltops run arguments]
  local name=$1 scenario=$2 duration=$3
  shift 3
  rm -rf "${runs:?}/$name"
  job "$name" run --scenario "$scenario" --duration "$duration" --out "$runs/$name" --quiet --no-journal "$@"
}
variant() {  # NAME BODY: a scenario file OUT/runs/NAME.lua
  printf 'return %s\n' "$2" >"$runs/$1.lua"
}

names=$quick_tables
[ $quick -eq 1 ] || names="$names $long_tables $unchecked_tables"
if [ $reuse -eq 0 ]; then
  # Quick: the paper's figures, the default scenario, the disturbed filter, the products.
  run fig5 paper_fig5 4d
  run fig9 paper_fig9 4d
  run fig9_eq32 paper_fig9_eq32 4d --telemetry-every 1h  # the summary sees every frame
  variant fig9_lead0 '{ extends = "paper_fig9", control = { pivot = { lead_s = 0 } } }'
  run fig9_lead0 "$runs/fig9_lead0.lua" 4d --telemetry-every 1h
  run fig8 paper_fig8 2h
  run default koreasat_i2 4d
  run orbit_error koreasat_orbit_error 4d
  run disturbed koreasat_i2_disturbed 2d
  # The paper's rate process noise (koreasat_i2's, Eq. 36) in the disturbed environment.
  paper_q=$(sed -n 's/^ *Q = {.* rate = \([^,}]*\).*/\1/p' "$src/procedures/scenarios/koreasat_i2.lua")
  [ -n "$paper_q" ] || { echo "$0: no Q rate in procedures/scenarios/koreasat_i2.lua" >&2; exit 2; }
  variant disturbed_paperQ "{ extends = \"koreasat_i2_disturbed\", estimator = { Q = { rate = $paper_q } } }"
  run disturbed_paperQ "$runs/disturbed_paperQ.lua" 1d
  job reference reference --days 2 --step 60 --out "$runs/reference.csv"
  job i11 ephemeris --format i11 --days 7
  job forecast forecast --years 10 --out "$runs/forecast.csv"

  if [ $quick -eq 0 ]; then
    for law in paper momentum; do
      for th in 0.05 0.10 0.15 0.20 0.25 0.30 0.40 0.50; do
        variant "sweep_${law}_$th" "{ extends = \"paper_fig9\", control = { torquer = { law = \"$law\", threshold_deg = $th } } }"
        run "sweep_${law}_$th" "$runs/sweep_${law}_$th.lua" 4d
      done
    done
    run secular60 koreasat_secular 60d --telemetry-every 1h
    rm -rf "$runs/year"
    job year run "$src/procedures/daily_plan.lua" --scenario koreasat_secular --duration 1y \
      --telemetry-every 10m --out "$runs/year" --quiet
  fi

  while [ $running -gt 0 ]; do
    wait -n
    running=$((running - 1))
  done

  # shellcheck disable=SC2086
  printf '%s\n' $names | xargs -P "$jobs" -I{} python3 "$tables" {} "$out"
  for name in $names; do echo "$out/$name.md"; done
fi

checked=$quick_tables
[ $quick -eq 1 ] || checked="$checked $long_tables"
case $mode in
  --check)
    # shellcheck disable=SC2086
    if ! python3 "$tables" --check "$doc" "$out" $checked; then
      q=
      [ $quick -eq 1 ] && q="--quick "
      echo "$doc does not say what the program measures; if the program is right," \
        "regenerate it: scripts/physics-tables.sh ${q}--update build/tiltops /tmp/physics-tables" >&2
      exit 1
    fi
    echo "$doc: every table equals what the program measures ($checked)" ;;
  --update)
    [ $quick -eq 1 ] || checked="$checked $unchecked_tables"
    # shellcheck disable=SC2086
    python3 "$tables" --update "$doc" "$out" $checked ;;
esac
