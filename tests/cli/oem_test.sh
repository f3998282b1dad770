#!/usr/bin/env bash
# An OEM written by one run is the truth of another (issue 13): `tiltops ephemeris --format
# oem` of koreasat_i2, read back by a scenario `orbit = { oem = ... }`, gives the same
# reference attitudes (tiltops reference) to 1e-6 deg; bad OEMs are refused with file:line.
# usage: oem_test.sh TILTOPS_BINARY SOURCE_DIR
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

base="$(cd "$src" && pwd)/procedures/scenarios/koreasat_i2.lua"
scenario() {  # scenario FILE OEM_PATH
  printf 'return {\n  extends = "%s",\n  name = "koreasat_from_oem",\n  orbit = { oem = "%s" },\n}\n' "$base" "$2" >"$1"
}

# 1. Write the OEM of the default scenario's orbit over one day every 10 minutes.
if "$bin" ephemeris --scenario "$base" --format oem --days 1 --step 10m --out "$work/k.oem" 2>"$work/err"; then
  ok "ephemeris --format oem exits 0"
else
  bad "ephemeris --format oem exits 0" "$(head -3 "$work/err")"
fi
lines=$(grep -cE '^[0-9]{4}-[0-9]{2}-[0-9]{2}T' "$work/k.oem")
if [ "$lines" -eq 145 ] && grep -q '^CCSDS_OEM_VERS = 2.0' "$work/k.oem" && grep -q '^REF_FRAME = EME2000' "$work/k.oem"; then
  ok "the OEM has the header and 145 states (1 d / 10 min + 1)"
else
  bad "the OEM has the header and 145 states" "$lines state lines"
fi
if "$bin" ephemeris --scenario "$base" --format oem --days 1 --step 10m --out "$work/k2.oem" && cmp -s "$work/k.oem" "$work/k2.oem"; then
  ok "the OEM is byte-identical run to run"
else
  bad "the OEM is byte-identical run to run"
fi

# 2. Read it back as the orbit (relative path: next to the scenario file).
scenario "$work/from_oem.lua" "k.oem"
"$bin" reference --scenario "$base" --days 1 --step 600 --out "$work/ref_a.csv" 2>"$work/err_a"
"$bin" reference --scenario "$work/from_oem.lua" --days 1 --step 600 --out "$work/ref_b.csv" 2>"$work/err_b"
if [ -s "$work/ref_a.csv" ] && [ -s "$work/ref_b.csv" ]; then
  worst=$(paste -d, "$work/ref_a.csv" "$work/ref_b.csv" | awk -F, '
    NR == 1 { n = NF / 2; next }
    { for (k = 1; k <= n; ++k) { d = $k - $(k + n); if (d < 0) d = -d; if (d > w) w = d } }
    END { printf "%.3g", w + 0 }')
  rows_a=$(wc -l <"$work/ref_a.csv")
  rows_b=$(wc -l <"$work/ref_b.csv")
  if [ "$rows_a" -eq "$rows_b" ] && [ "$rows_a" -gt 100 ] && awk -v w="$worst" 'BEGIN { exit !(w <= 1e-6) }'; then
    ok "reference from the OEM agrees with the original scenario (worst |diff| $worst over $rows_a rows)"
  else
    bad "reference from the OEM agrees with the original scenario" "rows $rows_a/$rows_b, worst |diff| $worst"
  fi
else
  bad "reference of both scenarios" "$(head -3 "$work/err_a") $(head -3 "$work/err_b")"
fi

# 3. A shifted window: the OEM of --start 1d begins one day after the scenario epoch.
"$bin" ephemeris --scenario "$base" --format oem --start 1d --days 0.1 --step 10m --out "$work/late.oem"
first=$(grep -m1 -oE '^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}' "$work/k.oem")
want=$(date -u -d "${first}Z + 1 day" +%Y-%m-%dT%H:%M:%S)
if grep -qE "^$want" "$work/late.oem"; then
  ok "--start 1d moves the OEM's first epoch by one day"
else
  bad "--start 1d moves the OEM's first epoch by one day" "$(grep -m1 -E '^[0-9]{4}-' "$work/late.oem")"
fi

# 4. Bad OEMs: refused naming the scenario field and the OEM's file:line.
expect_refused() {  # NAME PATTERN OEM_CONTENT
  printf '%b' "$3" >"$work/bad.oem"
  scenario "$work/bad.lua" "bad.oem"
  local out rc
  out=$("$bin" reference --scenario "$work/bad.lua" --days 0.01 --out "$work/bad.csv" 2>&1)
  rc=$?
  if [ "$rc" -ne 0 ] && grep -qE -- "$2" <<<"$out"; then
    ok "$1"
  else
    bad "$1" "exit $rc: $(echo "$out" | head -3)"
  fi
}
expect_refused "an empty OEM is refused with file:line" "bad\.oem:1: CCSDS_OEM_VERS" ""
expect_refused "an OEM with no states is refused with file:line" "bad\.oem:[0-9]+: no ephemeris lines" \
  "CCSDS_OEM_VERS = 2.0\nMETA_START\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\nMETA_STOP\n"
expect_refused "a short state line is refused with file:line" "bad\.oem:7: ephemeris line needs" \
  "CCSDS_OEM_VERS = 2.0\nMETA_START\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\nMETA_STOP\n2026-03-20T00:00:00.000 42164 0 0\n"
rm -f "$work/bad.oem"
scenario "$work/bad.lua" "missing.oem"
out=$("$bin" reference --scenario "$work/bad.lua" --days 0.01 --out "$work/bad.csv" 2>&1)
if [ $? -ne 0 ] && grep -qE "missing\.oem: cannot open the OEM file" <<<"$out"; then ok "a missing OEM file is refused naming it"; else bad "a missing OEM file is refused naming it" "$out"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
