#!/usr/bin/env bash
# Numbers and orbits from every route (issue 26): every numeric option of the command line,
# an operator file and a scenario file refuse nan, inf, -inf, 1e300, hex floats, trailing
# text and empty values with the field named (exit 2, nothing written); a table larger than
# the row limit is refused before its first row; every orbit route (--opm, orbit = { opm },
# orbit update) refuses the orbits the scenario block refuses, by the same words; --opm keeps
# the scenario's orbit model.
# usage: hostile_numbers_test.sh TILTOPS_BINARY SOURCE_DIR
set -u
bin=$1
src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [ -n "${2:-}" ] && printf '     %s\n' "$2"; }

# refused NAME PATTERN COMMAND...: exit 2, the pattern in the output, at most 64 KiB of it.
refused() {
  local name=$1 pattern=$2
  shift 2
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -ne 2 ]; then
    bad "$name" "exit $rc, expected 2: $(echo "$out" | head -3)"
  elif ! grep -qE -- "$pattern" <<<"$out"; then
    bad "$name" "output lacks /$pattern/: $(echo "$out" | head -3)"
  elif [ "${#out}" -gt 65536 ]; then
    bad "$name" "${#out} bytes of output"
  else
    ok "$name"
  fi
}
accepted() {
  local name=$1
  shift
  local out
  if out=$("$@" 2>&1); then ok "$name"; else bad "$name" "$(echo "$out" | head -3)"; fi
}

hostile=(nan inf -inf 1e300 -1e300 0x1p3 12abc "" 1e400 "1 2")

# --- the command line: every numeric option
for v in "${hostile[@]}"; do
  refused "ephemeris --days '$v'" "ephemeris: --days" "$bin" ephemeris --days "$v" --out "$work/e.csv"
  refused "ephemeris --step '$v'" "ephemeris: --step" "$bin" ephemeris --step "$v" --out "$work/e.csv"
  refused "ephemeris --start '$v'" "ephemeris: --start" "$bin" ephemeris --start "$v" --out "$work/e.csv"
  refused "reference --days '$v'" "reference: --days" "$bin" reference --days "$v" --out "$work/r.csv"
  refused "reference --step '$v'" "reference: --step" "$bin" reference --step "$v" --out "$work/r.csv"
  refused "forecast --years '$v'" "forecast: --years" "$bin" forecast --years "$v" --out "$work/f.csv" --no-plot
  refused "forecast --step '$v'" "forecast: --step" "$bin" forecast --step "$v" --out "$work/f.csv" --no-plot
  refused "run --duration '$v'" "run: --duration" "$bin" run --duration "$v" --out "$work/run"
  refused "run --telemetry-every '$v'" "run: --telemetry-every" "$bin" run --duration 60 --telemetry-every "$v" --out "$work/run"
  refused "run --seed '$v'" "run: --seed must be a whole number" "$bin" run --duration 60 --seed "$v" --out "$work/run"
  refused "console --warp '$v'" "console: --warp must be a number in \[1, 100000\]" "$bin" console --warp "$v" --out "$work/c"
done
for f in e.csv r.csv f.csv run c; do
  [ -e "$work/$f" ] && bad "a refused command wrote nothing ($f)" "$(ls -la "$work/$f")" || ok "a refused command wrote nothing ($f)"
done
# The bounds and one step beyond them.
refused "ephemeris --days 3650.0000000000005" "--days must be a number in \(0, 3650\] d" "$bin" ephemeris --days 3650.0000000000005 --out "$work/e.csv"
refused "ephemeris --days 0" "--days must be a number in \(0, 3650\] d" "$bin" ephemeris --days 0 --out "$work/e.csv"
refused "ephemeris --days -0" "--days must be a number in \(0, 3650\] d" "$bin" ephemeris --days -0 --out "$work/e.csv"
refused "ephemeris --step 0.9999999999999999" "--step must be a number in \[1, 2592000\] s" "$bin" ephemeris --step 0.9999999999999999 --out "$work/e.csv"
refused "ephemeris --step 1e-300" "--step must be a number" "$bin" ephemeris --step 1e-300 --out "$work/e.csv"
accepted "ephemeris --step 1 --days 0.001 (the smallest step)" "$bin" ephemeris --step 1 --days 0.001 --out "$work/e1.csv"
[ "$(($(wc -l <"$work/e1.csv") - 1))" -eq 87 ] && ok "0.001 d at 1 s is 87 rows" || bad "0.001 d at 1 s is 87 rows" "$(wc -l <"$work/e1.csv")"
refused "reference --step 86400.00000000001" "--step must be a number in \[1, 86400\] s" "$bin" reference --step 86400.00000000001 --out "$work/r.csv"
accepted "reference --step 86400 --days 3650 (the bounds)" "$bin" reference --step 86400 --days 3650 --out "$work/r1.csv"
refused "forecast --years 50.00000000000001" "--years must be a number in \(0, 50\] years" "$bin" forecast --years 50.00000000000001 --out "$work/f.csv" --no-plot
accepted "forecast --years 0.01 --step 0.01 (the smallest step)" "$bin" forecast --years 0.01 --step 0.01 --out "$work/f1.csv" --no-plot
accepted "run --seed 18446744073709551615 (the largest seed)" "$bin" run --duration 10 --seed 18446744073709551615 --quiet --no-journal --out "$work/seed"
refused "run --seed 18446744073709551616" "seed must be a whole number from 0 to 18446744073709551615" "$bin" run --duration 10 --seed 18446744073709551616 --out "$work/run"
# Tables beyond the row limit: refused before a row is written, with the limit named.
refused "ephemeris of 3650 d at 1 s" "at most 1000000 rows" "$bin" ephemeris --days 3650 --step 1 --out "$work/big.csv"
refused "ephemeris OEM of 3650 d at 1 s" "at most 1000000 rows" "$bin" ephemeris --format oem --days 3650 --step 1 --out "$work/big.oem"
refused "reference of 3650 d at 1 s" "at most 1000000 rows" "$bin" reference --days 3650 --step 1 --out "$work/big.csv"
refused "forecast of 50 y at 0.01 d" "at most 1000000 rows" "$bin" forecast --years 50 --step 0.01 --out "$work/big.csv" --no-plot
[ -e "$work/big.csv" ] || [ -e "$work/big.oem" ] && bad "a table beyond the limit wrote nothing" || ok "a table beyond the limit wrote nothing"

# --- an operator file: each numeric field of a line, refused with file:line and the field
i=0
for v in nan inf 1e300 0x1p3 12abc; do
  for line in "pivot step $v" "pitch bias $v" "pivot pair rate $v" "pivot pair tau $v" "limit yaw_err red $v"; do
    i=$((i + 1))
    printf '00:00:10 ack\n00:00:20 %s\n' "$line" >"$work/ops$i.txt"
    refused "operator line '$line'" "ops$i\.txt:2: .*must be a number" "$bin" run --duration 60 --operator "$work/ops$i.txt" --out "$work/run"
  done
  printf '%s pivot step 0.1\n' "$v" >"$work/tag.txt"
  refused "operator time tag '$v'" "tag\.txt:1:" "$bin" run --duration 60 --operator "$work/tag.txt" --out "$work/run"
done

# --- a scenario file: numbers and times of every kind of field
scenario() {  # scenario FILE FIELDS
  printf 'return {\n  extends = "%s",\n  %s\n}\n' "$src/procedures/scenarios/koreasat_i2.lua" "$2" >"$1"
}
for v in "0/0" "math.huge" "-math.huge" "1e300" "1e-300"; do
  for f in "faults = { { at = $v, kind = 'pivot_stuck' } }|faults\[1\]\.at" \
           "faults = { { at = 60, duration = $v, kind = 'pivot_stuck' } }|faults\[1\]\.duration" \
           "stations = { { name = 's', lat_deg = 37.5, lon_deg = 127, antenna_diameter_m = 4.5, frequency_GHz = $v } }|stations\[1\]\.frequency_GHz" \
           "sensors = { telemetry_period_s = $v }|sensors\.telemetry_period_s" \
           "control = { pivot = { first_s = $v } }|control\.pivot\.first_s"; do
    fields=${f%|*}
    pattern=${f##*|}
    # 1e-300 is a fine time (a fault at 1e-300 s is at the start): only periods refuse it.
    case "$v:$pattern" in 1e-300:faults*|1e-300:control*) continue ;; esac
    scenario "$work/s.lua" "$fields"
    refused "scenario $pattern = $v" "s\.lua: .*$pattern" "$bin" run --scenario "$work/s.lua" --duration 60 --out "$work/run"
  done
done

# --- orbits: every route refuses the orbits the scenario block refuses
opm() {  # opm FILE X Y Z XD YD ZD [EXTRA]
  sed -e "s/^X = .*/X = $2 [km]/" -e "s/^Y = .*/Y = $3 [km]/" -e "s/^Z = .*/Z = $4 [km]/" \
      -e "s/^X_DOT = .*/X_DOT = $5 [km\/s]/" -e "s/^Y_DOT = .*/Y_DOT = $6 [km\/s]/" -e "s/^Z_DOT = .*/Z_DOT = $7 [km\/s]/" \
      -e '/^COMMENT Keplerian/,$d' "$src/procedures/orbits/koreasat_116e.opm" >"$1"
  [ -n "${8:-}" ] && printf '%b' "$8" >>"$1"
  return 0
}
opm "$work/leo.opm" 7000 0 0 0 7.546 0
opm "$work/below.opm" 40000 0 0 0 3.1567 0
opm "$work/retro.opm" 16608.694401556735 -38735.502511836385 1247.156218616221 -2.824823280212438 -1.212904595755018 -0.056956485928992
opm "$work/inside.opm" 6000 0 0 0 8.15 0
opm "$work/maneuver.opm" 16608.694401556735 -38735.502511836385 1247.156218616221 2.824823280212438 1.212904595755018 0.056956485928992 \
  "MAN_EPOCH_IGNITION = 2026-03-20T01:00:00\nMAN_DURATION = 10 [s]\n"
opm "$work/cov.opm" 16608.694401556735 -38735.502511836385 1247.156218616221 2.824823280212438 1.212904595755018 0.056956485928992 \
  "COV_REF_FRAME = EME2000\nCX_X = abc\n"
sed 's/^INCLINATION = .*/INCLINATION = 3.000000000 [deg]/' "$src/procedures/orbits/koreasat_116e.opm" >"$work/contra.opm"
for c in "leo|orbit.a_km must be in \[41164, 43164\] km" "below|orbit.a_km must be in \[41164, 43164\] km" \
         "retro|is a retrograde orbit" "inside|inside the Earth" "maneuver|MAN_EPOCH_IGNITION is a maneuver" \
         "cov|CX_X \(covariance\) must be a number" "contra|the Keplerian elements contradict the state vector"; do
  name=${c%%|*}
  pattern=${c#*|}
  refused "run --opm $name.opm" "$name\.opm.*$pattern" "$bin" run --duration 60 --opm "$work/$name.opm" --out "$work/run"
  printf 'return {\n  extends = "%s",\n  orbit = { opm = "%s" },\n}\n' "$src/procedures/scenarios/koreasat_i2.lua" "$name.opm" >"$work/o_$name.lua"
  refused "orbit = { opm = $name.opm }" "$pattern" "$bin" run --scenario "$work/o_$name.lua" --duration 60 --out "$work/run"
  printf '00:00:10 orbit update %s\n' "$work/$name.opm" >"$work/upd_$name.txt"
  refused "orbit update $name.opm" "$pattern" "$bin" run --duration 60 --strict-operator --operator "$work/upd_$name.txt" --out "$work/upd_$name"
done
printf 'return {\n  extends = "%s",\n  orbit = { opm = "%s", i_deg = 2 },\n}\n' "$src/procedures/scenarios/koreasat_i2.lua" "$src/procedures/orbits/koreasat_116e.opm" >"$work/both.lua"
refused "orbit = { opm = ..., i_deg = ... }" "orbit\.i_deg must be absent when orbit\.opm is given" "$bin" run --scenario "$work/both.lua" --duration 60 --out "$work/run"
# Another satellite's orbit (a GEO at another longitude): the scenario's slot holds on --opm and orbit update.
refused "run --opm of an orbit off the slot" "the orbit must keep the slot orbit\.slot_lon_deg = 116\.0000" "$bin" run --duration 60 --opm "$src/procedures/orbits/example_geo.opm" --out "$work/run"
printf '00:00:10 orbit update %s\n' "$src/procedures/orbits/example_geo.opm" >"$work/upd_slot.txt"
refused "orbit update of an orbit off the slot" "the orbit must keep the slot" "$bin" run --duration 60 --strict-operator --operator "$work/upd_slot.txt" --out "$work/upd_slot"
# --opm keeps the scenario's orbit model: a secular scenario's run still has the drifting orbit's columns.
accepted "run --opm on a secular scenario" "$bin" run --scenario koreasat_secular --opm "$src/procedures/orbits/koreasat_116e.opm" --duration 60 --quiet --no-journal --out "$work/sec"
head -1 "$work/sec/telemetry.csv" 2>/dev/null | grep -q "i_deg" && ok "--opm keeps orbit.model = secular" || bad "--opm keeps orbit.model = secular" "$(head -1 "$work/sec/telemetry.csv" 2>&1)"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
