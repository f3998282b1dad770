#!/usr/bin/env bash
# Issue 29: a rehearsal as a training exercise. `tiltops serve` hosts one session; three
# stations attach in tmux panes (instructor, operator, observer). Every frame taken of the
# operator's pane is free of truth and of the fault's name; the observer's inputs and the
# operator's clock keys are refused on their own screens (and journaled with user and
# station); every screen says who paused; the instructor injects `fault pivot stuck` and the
# operator's screen raises the alarm. Broken stations (garbage, a truncated message, a
# 100-MiB length, kill -9) close alone; an idle station stays under 1 % CPU. As root: a
# second Unix user is refused unless named in --operators, and gets the role the host maps.
# usage: stations_test.sh TILTOPS_BINARY SOURCE_DIR
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"
command -v tmux >/dev/null || { echo "SKIP: tmux is not installed"; exit 0; }
command -v python3 >/dev/null || { echo "SKIP: python3 is not installed"; exit 0; }
bin=$(readlink -f "$bin")
export TERM=xterm-256color LANG=C.UTF-8
unset LC_ALL TMUX
sock="tiltops-stations-$$"
tmx() { tmux -u -L "$sock" "$@"; }
host_pid=
trap 'tmx kill-server 2>/dev/null; [ -n "$host_pid" ] && kill "$host_pid" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
chmod 755 "$work"
run="$work/run"
me=$(id -un)

"$bin" serve --no-procedure --out "$run" >"$work/serve.out" 2>&1 &
host_pid=$!
for _ in $(seq 50); do [ -S "$run/station.sock" ] && break; sleep 0.1; done
[ -S "$run/station.sock" ] && ok "serve makes the station socket" || { bad "serve makes the station socket" "$(cat "$work/serve.out")"; exit 1; }
[ "$(stat -c %a "$run/station.sock")" = 660 ] && ok "the socket is mode 0660" || bad "the socket is mode 0660" "$(stat -c %a "$run/station.sock")"

op_frames="$work/op_frames.txt"
: >"$op_frames"
cap() { tmx capture-pane -p -t "$1"; }
snap_op() { cap op >>"$op_frames"; }  # every frame taken of the operator's pane is kept
wait_for() {  # pane text timeout_s
  local end=$((SECONDS + $3))
  while [ $SECONDS -lt $end ]; do
    [ "$1" = op ] && snap_op
    cap "$1" | grep -q -- "$2" && return 0
    sleep 0.2
  done
  return 1
}
tmx new-session -d -s ins -x 120 -y 40 "$bin attach $run --role instructor"
tmx new-session -d -s op -x 120 -y 40 "$bin attach $run --role operator; sleep 30"
tmx new-session -d -s obs -x 120 -y 40 "$bin attach $run --role observer; sleep 30"
for p in ins op obs; do
  wait_for $p "PAUSED (warp 60x) by the host" 10 && ok "$p attached: its screen shows the paused clock" || bad "$p attached" "$(cap $p)"
done

# The observer sends nothing; the operator has no clock.
tmx send-keys -t obs Space
wait_for obs "run: refused, the clock is not an observer's" 5 && ok "the observer's Space is refused on its screen" || bad "the observer's Space is refused" "$(cap obs | tail -3)"
tmx send-keys -t obs ':' 'note from the observer' Enter
wait_for obs "refused, an operator input is not an observer's" 5 && ok "the observer's line is refused on its screen" || bad "the observer's line is refused" "$(cap obs | tail -3)"
tmx send-keys -t op Space
wait_for op "run: refused, the clock is not an operator's" 5 && ok "the operator's Space is refused on its screen" || bad "the operator's Space is refused" "$(cap op | tail -3)"
tmx send-keys -t op ':' 'note hello from the operator' Enter
wait_for op "note hello from the operator:" 5 && ok "the operator's line is accepted" || bad "the operator's line is accepted" "$(cap op | tail -3)"

# The instructor injects a fault and runs the clock fast; every screen says who paused.
tmx send-keys -t ins ':' 'fault pivot stuck for 2d' Enter
wait_for ins "pivot_stuck" 5 && ok "the instructor's screen lists the fault" || bad "the instructor's screen lists the fault" "$(cap ins)"
tmx send-keys -t ins ':' 'warp 30000' Enter
tmx send-keys -t ins Space
wait_for op "ALARM" 15 && ok "the operator's screen raises the alarm" || bad "the operator's screen raises the alarm" "$(cap op)"
tmx send-keys -t ins Space
for p in ins op obs; do
  wait_for $p "PAUSED (warp 30000x) by $me (instructor)" 5 && ok "$p shows who paused" || bad "$p shows who paused" "$(cap $p | head -2)"
done
snap_op
if grep -Eq 'pivot_stuck|pivot stuck|TRUTH|truth|Instructor' "$op_frames"; then
  bad "no frame of the operator's screen shows truth or the fault" "$(grep -Eo '.{0,30}(pivot_stuck|pivot stuck|TRUTH|truth|Instructor).{0,30}' "$op_frames" | head -3)"
else
  ok "no frame of the operator's screen ($(grep -c 'T+' "$op_frames") taken) shows truth or the fault"
fi

# Broken stations close alone; a station killed with kill -9 leaves the session.
python3 - "$run/station.sock" <<'PY'
import socket, struct, sys
def conn():
    s = socket.socket(socket.AF_UNIX); s.connect(sys.argv[1]); return s
a = conn(); a.sendall(b"GET / HTTP/1.1\r\n\r\n")
b = conn(); b.sendall(struct.pack(">I", 100 << 20) + b"{")
c = conn(); c.sendall(struct.pack(">I", 100) + b'{"type":"hel'); c.close()
for s in (a, b):
    s.settimeout(3); data = s.recv(65536)
    while data:
        more = s.recv(65536)
        if not more: break
        data += more
PY
[ $? = 0 ] && ok "garbage and a 100-MiB length are answered and closed by the host" || bad "the host closes broken stations"
obs_pid=$(pgrep -f "attach $run --role observer" | head -1)
kill -9 "$obs_pid"
tmx send-keys -t op '3'
tmx send-keys -t ins Space
wait_for op "RUN 30000x" 5 && ok "after broken stations and a kill -9, the operator's station follows the session" || bad "the operator's station follows the session" "$(cap op | head -2)"
tmx send-keys -t ins Space
kill -0 "$host_pid" 2>/dev/null && ok "the host runs on" || bad "the host runs on"

# An idle station: under 1 % CPU over 5 s (/proc/PID/stat utime + stime).
op_pid=$(pgrep -f "attach $run --role operator" | head -1)
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
t0=$(ticks "$op_pid"); sleep 5; t1=$(ticks "$op_pid")
hz=$(getconf CLK_TCK)
cpu=$(awk -v d=$((t1 - t0)) -v hz="$hz" 'BEGIN { printf "%.2f", 100 * d / hz / 5 }')
awk -v c="$cpu" 'BEGIN { exit !(c < 1.0) }' && ok "an idle station uses $cpu % CPU" || bad "an idle station under 1 % CPU" "$cpu %"

# As root: a second Unix user, refused unless named in --operators.
if [ "$(id -u)" = 0 ] && command -v useradd >/dev/null && command -v runuser >/dev/null; then
  user="tiltops_st$$"
  useradd -M -N -g nogroup "$user" 2>/dev/null || useradd -M "$user"
  trap 'tmx kill-server 2>/dev/null; kill $host_pid $host2 2>/dev/null; wait 2>/dev/null; userdel "$user" 2>/dev/null; rm -rf "$work"' EXIT
  grp=$(id -gn "$user")
  for opts in "" "--operators $user"; do
    r2="$work/r$((${#opts} > 0))"
    mkdir -p "$r2"; chgrp "$grp" "$r2"; chmod 2770 "$r2"  # the socket's group is the folder's
    # shellcheck disable=SC2086
    "$bin" serve --no-procedure --out "$r2" $opts >"$r2.out" 2>&1 &
    host2=$!
    for _ in $(seq 50); do [ -S "$r2/station.sock" ] && break; sleep 0.1; done
    tmx new-session -d -s u2 -x 100 -y 30 "runuser -u $user -- $bin attach $r2 --role instructor 2> $r2.attach; echo exit=\$? >> $r2.attach; sleep 30"
    for _ in $(seq 40); do grep -q exit= "$r2.attach" 2>/dev/null && break; sleep 0.1; done
    tmx kill-session -t u2 2>/dev/null
    tmx new-session -d -s u3 -x 100 -y 30 "runuser -u $user -- $bin attach $r2 --role operator 2> $r2.attach2; echo exit=\$? >> $r2.attach2; sleep 30"
    if [ -z "$opts" ]; then
      for _ in $(seq 40); do grep -q exit= "$r2.attach2" 2>/dev/null && break; sleep 0.1; done
      grep -q "refused: $user may not attach" "$r2.attach" && grep -q 'exit=3' "$r2.attach" &&
        grep -q 'exit=3' "$r2.attach2" && ok "another user is refused when no list names it (exit 3)" ||
        bad "another user is refused" "$(cat "$r2.attach" "$r2.attach2")"
    else
      grep -q "may attach as operator at most, not as instructor" "$r2.attach" && grep -q 'exit=3' "$r2.attach" &&
        ok "a listed operator who claims instructor is refused" || bad "a listed operator who claims instructor" "$(cat "$r2.attach")"
      wait_for u3 "PAUSED" 8 && ok "the user named in --operators attaches as operator" || bad "the listed user attaches" "$(cap u3; cat "$r2.attach2")"
      tmx send-keys -t u3 q
      sleep 0.5
      sqlite3 "$r2/session.db" 'SELECT 1' >/dev/null 2>&1 || true
    fi
    tmx kill-session -t u3 2>/dev/null
    kill "$host2"; wait "$host2" 2>/dev/null
    if [ -n "$opts" ]; then
      grep -q "station 2 ($user, operator) attached" "$r2/events.csv" && ok "the journal's events name the user and role attached" ||
        bad "the events name the user attached" "$(grep station "$r2/events.csv" | head -5)"
    fi
  done
else
  echo "skip: the second-user checks need root (useradd, runuser)"
fi

# The instructor's console as the host: its Space runs the clock on the operator's station;
# its q ends the session and the station is told.
r3="$work/console-host"
tmx new-session -d -s host -x 120 -y 40 "$bin --instructor --stations --no-procedure --out $r3; sleep 30"
for _ in $(seq 50); do [ -S "$r3/station.sock" ] && break; sleep 0.1; done
tmx new-session -d -s op3 -x 100 -y 30 "$bin attach $r3 --role operator; echo exit=\$?; sleep 30"
wait_for op3 "RUN 60x" 8 && tmx send-keys -t host Space && wait_for op3 "PAUSED (warp 60x) by $me (instructor)" 8 &&
  ok "the instructor's console hosts a station that follows its clock" || bad "the instructor's console hosts a station" "$(cap op3 | head -3)"
tmx send-keys -t host q
wait_for op3 "exit=0" 8 && cap op3 | grep -q "the session ended" && ok "the console's q ends the session; the station is told" ||
  bad "the station is told the session ended" "$(cap op3 | grep -v '^ *$' | tail -3)"

# The host ends: stations are told, the run folder is written, the journal names who typed.
kill -TERM "$host_pid"; wait "$host_pid" 2>/dev/null; host_pid=
[ -f "$run/summary.json" ] && ok "the host's run folder is written on SIGTERM" || bad "the run folder is written" "$(cat "$work/serve.out")"
if command -v sqlite3 >/dev/null; then
  got=$(sqlite3 "$run/session.db" "SELECT line, station, user, role FROM inputs")
  [ "$got" = "note hello from the operator|2|$me|operator" ] && ok "the journal's inputs name station, user and role" || bad "the journal's inputs" "$got"
  got=$(sqlite3 "$run/session.db" "SELECT line, user, role FROM instructor_inputs")
  [ "$got" = "fault pivot stuck for 2d|$me|instructor" ] && ok "the instructor's line is journaled with its user" || bad "the instructor's inputs" "$got"
  n=$(sqlite3 "$run/session.db" "SELECT count(*) FROM events WHERE source = 'station' AND text LIKE 'refused %from $me (observer) at station 3%'")
  [ "$n" = 2 ] && ok "the observer's refusals are journaled with user and station" || bad "the refusals journaled" "$n"
fi
grep -q "note hello from the operator" "$run/operator.txt" && ! grep -q "observer" "$run/operator.txt" &&
  ok "operator.txt holds the accepted operator line only" || bad "operator.txt" "$(cat "$run/operator.txt")"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
