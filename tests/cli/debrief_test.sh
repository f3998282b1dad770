#!/usr/bin/env bash
# `tiltops debrief RUN_DIR` (issue 29): on the run folder of a headless drill (a scenario's
# torquer fault, an instructor's pivot fault from an inputs file, the torquer recovery
# procedure) it writes report.md with every fault, the timeline and one figure a fault as PNGs
# (checked when gnuplot is installed), and prints the files; --out elsewhere; a missing folder,
# a folder without session.db, a session.db that is not SQLite, an empty one: exit 2 with the
# reason named. The drill's headless run leaves inputs.txt, whose replay is byte-identical.
# usage: debrief_test.sh TILTOPS_BINARY SOURCE_DIR
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

base="$(cd "$src" && pwd)/procedures/scenarios/koreasat_i2.lua"
cat >"$work/drill.lua" <<LUA
return { extends = "$base", name = "drill",
  faults = { { at = "6h", kind = "torquer_failed_off", duration = "1h" } } }
LUA
printf '3600 instructor fault pivot stuck for 30m\n3720 operator hold pivot\n5400 operator release pivot\n' >"$work/inputs.txt"
"$bin" run "$src/procedures/torquer_anomaly.lua" --scenario "$work/drill.lua" --duration 10h --answer settle_s=3600 \
  --inputs "$work/inputs.txt" --out "$work/run" --quiet >"$work/run.out" 2>&1
[ -s "$work/run/session.db" ] || bad "the drill ran" "$(tail -3 "$work/run.out")"

if "$bin" debrief "$work/run" >"$work/d.out" 2>"$work/d.err"; then
  ok "debrief of the drill exits 0"
else
  bad "debrief of the drill exits 0" "$(cat "$work/d.err")"
fi
md="$work/run/debrief/report.md"
if [ -s "$md" ] && grep -q '^### Fault #1: torquer\\_failed\\_off' "$md" && grep -q '^### Fault #2: pivot\\_stuck' "$md" &&
   grep -q '\*\*Operator response\*\* `hold pivot` at 01:02:00, \*\*120 s\*\* after the onset' "$md" &&
   grep -q '\*\*Recovery\*\* procedure torquer\\_anomaly from' "$md"; then
  ok "report.md lists both faults, the response time and the recovery"
else
  bad "report.md lists both faults, the response time and the recovery" "$(head -40 "$md" 2>&1)"
fi
grep -qx "$md" "$work/d.out" || bad "the report's path is printed" "$(cat "$work/d.out")"
if command -v gnuplot >/dev/null; then
  pngs=0
  for f in report_timeline.png report_fault1.png report_fault2.png; do
    if [ -s "$work/run/debrief/$f" ] && [ "$(head -c 4 "$work/run/debrief/$f" | tail -c 3)" = PNG ] &&
       grep -qF "]($f)" "$md" && grep -qx "$work/run/debrief/$f" "$work/d.out"; then
      pngs=$((pngs + 1))
    fi
  done
  [ "$pngs" = 3 ] && ok "the timeline and both fault figures are PNGs the report shows" ||
    bad "the timeline and both fault figures are PNGs the report shows" "$(ls "$work/run/debrief")"
else
  echo "skip PNG checks: gnuplot not installed"
fi
if "$bin" debrief "$work/run" --out "$work/elsewhere/drill.md" >/dev/null 2>&1 && [ -s "$work/elsewhere/drill.md" ] &&
   [ -s "$work/elsewhere/drill.gp" ]; then
  ok "--out puts the report, its data and script elsewhere"
else
  bad "--out puts the report elsewhere" "$(ls "$work/elsewhere" 2>&1)"
fi

# Hostile folders: exit 2, the reason named.
refused() {  # NAME DIR PATTERN
  "$bin" debrief "$2" >"$work/h.out" 2>&1
  local rc=$?
  if [ "$rc" = 2 ] && grep -q "$3" "$work/h.out"; then ok "$1: exit 2, says so"; else bad "$1: exit 2, says so" "rc $rc: $(head -3 "$work/h.out")"; fi
}
refused "a missing folder" "$work/nope" "no such run folder"
mkdir -p "$work/bare"
refused "a folder without session.db" "$work/bare" "no session.db"
mkdir -p "$work/text"
printf 'not a database at all, a text file\n%.0s' {1..20} >"$work/text/session.db"
refused "a session.db that is not SQLite" "$work/text" "not a readable tiltops journal"
mkdir -p "$work/empty"
: >"$work/empty/session.db"
refused "an empty session.db" "$work/empty" "empty"
refused "a file given as the folder" "$work/inputs.txt" "debrief"
"$bin" debrief "$work/run" --out "$work/x.txt" >"$work/h.out" 2>&1
[ $? = 2 ] && grep -q 'FILE.md' "$work/h.out" && ok "--out that is not a .md file: exit 2" ||
  bad "--out that is not a .md file: exit 2" "$(cat "$work/h.out")"

# The drill's own inputs.txt replays it byte for byte (instructor line included).
if [ -s "$work/run/inputs.txt" ] && grep -q '^3600 instructor fault pivot stuck for 30m$' "$work/run/inputs.txt"; then
  "$bin" run "$src/procedures/torquer_anomaly.lua" --scenario "$work/drill.lua" --duration 10h --answer settle_s=3600 \
    --inputs "$work/run/inputs.txt" --out "$work/again" --quiet >/dev/null 2>&1
  cmp -s "$work/run/telemetry.csv" "$work/again/telemetry.csv" && cmp -s "$work/run/inputs.txt" "$work/again/inputs.txt" &&
    ok "the run's inputs.txt replays it byte-identically" || bad "the run's inputs.txt replays it byte-identically"
else
  bad "the run folder's inputs.txt holds the instructor's line" "$(cat "$work/run/inputs.txt" 2>&1 | head -5)"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
