#!/usr/bin/env bash
# Issue 26: SIGTERM/SIGINT end any command within about a second, whatever it is doing (a
# Lua loop in a procedure, its error handler or error object, a scenario file, a campaign
# file, a long ephemeris or forecast, a campaign waiting for its runs), with the interrupted
# verdict: exit 128 + signal, and summary.json "interrupted" where the command writes one.
# Also: hostile Lua that used to hang (a __gc finalizer, a wait(1e-9) loop) ends by itself.
#   bash tests/cli/signals_test.sh BUILD/tiltops SOURCE_DIR
set -uo pipefail
bin=$(readlink -f "$1")
src=$(readlink -f "$2")
export TILTOPS_PROCEDURES="$src/procedures"
T=$(mktemp -d /tmp/tiltops-signals.XXXXXX)
trap 'rm -rf "$T"' EXIT
failures=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

now_ms() { date +%s%3N; }

# interrupt NAME SIGNAL DELAY_S WANT_RC CMD...: starts CMD, sends SIGNAL after DELAY_S, and
# checks that it exits with WANT_RC within 1.5 s of the signal (1 s and some scheduling slack).
interrupt() {
  local name=$1 sig=$2 delay=$3 want=$4
  shift 4
  "$@" > "$T/$name.out" 2>&1 &
  local pid=$!
  sleep "$delay"
  if ! kill -0 "$pid" 2>/dev/null; then
    wait "$pid"
    bad "$name: ended (exit $?) before the signal: $(tail -3 "$T/$name.out")"
    return
  fi
  local t0
  t0=$(now_ms)
  kill -s "$sig" "$pid"
  local waited=0
  while kill -0 "$pid" 2>/dev/null && [ $waited -lt 100 ]; do
    sleep 0.05
    waited=$((waited + 1))
  done
  local t1
  t1=$(now_ms)
  if kill -0 "$pid" 2>/dev/null; then
    kill -9 "$pid"
    wait "$pid" 2>/dev/null
    bad "$name: still running 5 s after $sig"
    return
  fi
  wait "$pid"
  local rc=$?
  local ms=$((t1 - t0))
  [ "$rc" -eq "$want" ] || { bad "$name: exit $rc after $sig, expected $want: $(tail -3 "$T/$name.out")"; return; }
  [ "$ms" -le 1500 ] || { bad "$name: took $ms ms after $sig"; return; }
  ok "$name: exit $rc ${ms} ms after $sig"
}

# --- a procedure's Lua, on every route (the default limits would let each run 10 s)
write_proc() { printf '%s\n' "$2" > "$T/$1.lua"; }
write_proc spin 'while true do local s = string.rep("x", 1 << 16) end'
write_proc handler 'xpcall(error, function() while true do local s = string.rep("x", 1 << 16) end end)'
write_proc errobj 'error(setmetatable({}, {__tostring = function() while true do local s = string.rep("x", 1 << 16) end end}))'
write_proc cond 'wait_for(function() while true do local s = string.rep("x", 1 << 16) end end, 600)'
write_proc watch 'watchdog(function() while true do local s = string.rep("x", 1 << 16) end end) wait(3600)'
write_proc later 'wait(60) while true do local s = string.rep("x", 1 << 16) end'
write_proc patient 'while true do wait(60) end'
for p in spin handler errobj cond watch later; do
  interrupt "procedure_$p" TERM 1 143 "$bin" run "$T/$p.lua" --duration 1d --out "$T/run_$p" --quiet
  if [ -f "$T/run_$p/summary.json" ]; then
    grep -q '"interrupted"' "$T/run_$p/summary.json" && ok "procedure_$p: summary.json says interrupted" ||
      bad "procedure_$p: summary.json does not say interrupted: $(head -c 400 "$T/run_$p/summary.json")"
  else
    bad "procedure_$p: no summary.json"
  fi
done
interrupt procedure_sigint INT 1 130 "$bin" run "$T/spin.lua" --duration 1d --out "$T/run_sigint" --quiet
interrupt long_run TERM 1 143 "$bin" run "$T/patient.lua" --duration 3650d --out "$T/run_long" --quiet
grep -q '"interrupted"' "$T/run_long/summary.json" 2>/dev/null && ok "long_run: summary says interrupted" || bad "long_run: summary"

# --- a scenario file's Lua, and a campaign file's
printf 'while true do local s = string.rep("x", 1 << 16) end\n' > "$T/slow_scenario.lua"
interrupt scenario_loop TERM 1 143 "$bin" run --scenario "$T/slow_scenario.lua" --duration 1h --out "$T/run_scn" --quiet
printf 'while true do local s = string.rep("x", 1 << 16) end\n' > "$T/slow_campaign.lua"
interrupt campaign_file TERM 1 143 "$bin" campaign "$T/slow_campaign.lua" --out "$T/camp_slow"

# --- long C++ work: an ephemeris, a forecast
# (within the row limit: 950,400 rows, ≈ 3 s for the IESS-412 fit over them)
interrupt ephemeris TERM 0.3 143 "$bin" ephemeris --format i11 --days 11 --step 1 --out "$T/eph.txt"
interrupt forecast TERM 1 143 "$bin" forecast --years 27 --step 0.01 --out "$T/fc.csv" --no-plot

# --- a campaign waiting for its runs
cat > "$T/camp.lua" <<EOF
return { scenario = "koreasat_i2", duration = "30d", procedure = "$T/patient.lua", metrics = { "result" },
         sweep = { ["initial.roll_deg"] = { 0.0, 0.01 } } }
EOF
interrupt campaign_wait TERM 2 143 "$bin" campaign "$T/camp.lua" --out "$T/camp_out" --jobs 2

# --- hostile Lua that used to hang ends on its own (no signal needed)
finishes() {  # NAME WANT_RC TEXT CMD...: ends within 30 s with WANT_RC and TEXT in its output
  local name=$1 want=$2 text=$3
  shift 3
  timeout 30 "$@" > "$T/$name.out" 2>&1
  local rc=$?
  [ $rc -ne 124 ] || { bad "$name: hung (30 s)"; return; }
  [ $rc -eq "$want" ] || { bad "$name: exit $rc, expected $want: $(tail -3 "$T/$name.out")"; return; }
  [ -z "$text" ] || grep -qF -- "$text" "$T/$name.out" || { bad "$name: output does not say '$text': $(tail -3 "$T/$name.out")"; return; }
  ok "$name"
}
printf 'setmetatable({}, {__gc = function() while true do end end})\nreturn {}\n' > "$T/gc_scenario.lua"
finishes scenario_gc 2 "__gc finalizers are not allowed" "$bin" run --scenario "$T/gc_scenario.lua" --duration 1h --out "$T/run_gc_scn" --quiet
write_proc gc 'setmetatable({}, {__gc = function() while true do end end}) wait(10)'
finishes procedure_gc 2 "__gc finalizers are not allowed" "$bin" run "$T/gc.lua" --duration 1h --out "$T/run_gc" --quiet
write_proc tiny 'while true do wait(1e-9) end'
finishes tiny_waits 0 "" "$bin" run "$T/tiny.lua" --duration 6h --out "$T/run_tiny" --quiet
write_proc flood 'for i = 1, 1e7 do schedule.at(3600 + i, "pivot_step", {deg = 0.001}) end'
finishes command_flood 2 "at most 1000 at once" "$bin" run "$T/flood.lua" --duration 1h --out "$T/run_flood" --quiet

[ $failures -eq 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
echo "all signal tests passed"
