#!/usr/bin/env bash
# End-to-end test of the operator console: the real `tiltops` in a tmux pane of a fixed
# size, driven with send-keys and read with capture-pane.
#
#   1. `tiltops` (the default scenario, the daily plan) shows the header, upcoming pivot
#      pairs with countdowns and the estimated yaw.
#   2. On the : line: `hold pivot`, then `pivot step 0.1`: the history shows the step with
#      source operator, the schedule shows the automatic pivot pairs suspended.
#   3. A mistyped command closes the : line with the error on the status line (as vim does)
#      and changes nothing (operator.txt, queue); keys typed after it are keys again; : then
#      Up brings the line back for editing.
#   4. Resizing to 80x24 and to 200x60 redraws without garbage (the screen equals its own
#      full repaint, Ctrl-L, and fills the new size).
#   5. Quitting with the plan running asks first; the terminal is restored (stty: icanon,
#      echo; the console's screen is gone) and the run folder holds the operator inputs.
#   6. Replayed headless from its operator.txt, the session gives byte-identical telemetry.
#   7. Ctrl-C: the run folder is complete, exit status 130, the terminal restored; replay.
#   5a. `:proc abort` asks for confirmation exactly as the x key does (n: it runs on).
#   5b. `/` searches the log (less-style: n older, N newer, Enter shows the whole event) and
#      never falls through to hotkeys (`/query` once quit the console: q, then y).
#   8. A procedure's ask, answered in the dialog after some simulated time (a choice picked
#      with Tab): recorded as `answer KEY VALUE` in operator.txt; the headless replay waits
#      for that line, so the procedure's trim happens at the same instant and the telemetry
#      is byte-identical.
#   10. Issue 11: Ctrl-R searches the : line's history (type to narrow, Ctrl-R older, Esc
#      cancels, Enter takes); `:mark NAME` and `:rewind NAME` branch the session into DIR-b1,
#      paused at the mark; `tiltops --from DIR --at NAME` does the same from the shell, and
#      Ctrl-R there finds the parent's lines (the history comes from the journal).
#   9. A long session at 30000x (the effective warp is printed), paused: under 1 % CPU
#      (/proc/PID/stat over 5 s); Ctrl-C ends it within a second.
#
# usage: e2e_console.sh TILTOPS_BINARY [WORK_DIR] [PROCEDURES_DIR]
set -euo pipefail

BIN=$(readlink -f "${1:?usage: e2e_console.sh TILTOPS_BINARY [WORK_DIR] [PROCEDURES_DIR]}")
WORK=${2:-$(mktemp -d)}
PROCS=${3:-$(cd "$(dirname "$0")/../../procedures" && pwd)}
HERE=$(cd "$(dirname "$0")" && pwd)
[[ -x $BIN ]] || { echo "FAIL: no executable $BIN" >&2; exit 1; }
command -v tmux >/dev/null || { echo "FAIL: tmux is not installed" >&2; exit 1; }
rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(readlink -f "$WORK")

# A private tmux server: nothing of the user's sessions is touched. CI has no TERM.
export TERM=xterm-256color LANG=C.UTF-8
unset LC_ALL TMUX
SOCK="tiltops-e2e-$$"
tmx() { tmux -u -L "$SOCK" "$@"; }
cleanup() { tmx kill-server 2>/dev/null || true; }
trap cleanup EXIT

PANE=e2e
capture() { tmx capture-pane -p -t "$PANE"; }
fail() {
  echo "FAIL: $*" >&2
  echo "----- screen -----" >&2
  capture >&2 || true
  exit 1
}
pass() { echo "ok: $*"; }
# wait_for PATTERN [SECONDS]: until the screen matches the extended regex.
wait_for() {
  local pattern=$1 limit=${2:-15} i=0
  while ((i < limit * 10)); do
    if capture | grep -qE -- "$pattern"; then return 0; fi
    sleep 0.1
    i=$((i + 1))
  done
  fail "timed out after ${limit}s waiting for /$pattern/"
}
keys() { tmx send-keys -t "$PANE" "$@"; }
# An operator line on the : line (typed literally), then Enter.
command_line() {
  keys ':'
  sleep 0.15
  keys -l "$1"
  keys Enter
  sleep 0.3
}
# Runs the console in a new pane; afterwards the shell reports the exit status and the
# terminal modes (stty), then waits (the pane stays for capture).
start() {
  local w=$1 h=$2
  shift 2
  tmx kill-session -t "$PANE" 2>/dev/null || true
  # Killing the last session ends the private server; a new one may race its exit
  # ("server exited unexpectedly"): try again.
  local try
  for try in 1 2 3 4 5; do
    tmx new-session -d -s "$PANE" -x "$w" -y "$h" \
      "cd '$WORK' && env TERM=xterm-256color LANG=C.UTF-8 '$BIN' $*; echo TILTOPS_EXIT=\$?; \
       echo STTY: \$(stty -a | tr ' ;' '\n\n' | grep -xE -- '-?(icanon|echo)' | tr '\n' ' '); sleep 600" 2>/dev/null && return 0
    sleep 0.5
  done
  fail "tmux: cannot start a session"
}
# The inputs that ran (issue 28: a line that did not is there too, as `TIME # not run: ...`).
lines_of() { grep -cvE '^#|^$|^[0-9.e+]+ #' "$1" || true; }
json_number() { grep -oE "\"$2\": [0-9.]+" "$1" | head -1 | awk '{print $2}'; }
# same_prefix A B: the telemetry rows both files have are byte-identical.
same_prefix() {
  local a=$1 b=$2 na nb n
  na=$(wc -l <"$a")
  nb=$(wc -l <"$b")
  n=$((na < nb ? na : nb))
  ((n > 50)) || fail "too few telemetry rows to compare ($na console, $nb replay)"
  ((nb + 1 >= na)) || fail "the replay is shorter than the console session ($nb < $na rows)"
  cmp <(head -n "$n" "$a") <(head -n "$n" "$b") || fail "replay telemetry differs from the console's ($a vs $b)"
  echo "$n"
}

T0=$(date +%s)

# --- 1. the default console: header, schedule with countdowns, estimated yaw ---------------
RUN=$WORK/console
start 100 30 --warp 300 --out "$RUN"
wait_for 'T\+[0-9]{2}:[0-9]{2}:[0-9]{2}' 15
wait_for 'proc daily_plan' 10
pass "header: simulated UTC, elapsed time, procedure"
capture | grep -qE 'node\+[0-9]{2}:[0-9]{2}:[0-9]{2}' || fail "no time since the ascending node"
wait_for '^ [0-9]{2}:[0-9]{2}:[0-9]{2} +#[0-9]+ +pivot_pair .*(plan|ground_loop) +planned' 10
[[ $(capture | grep -cE '^ [0-9]{2}:[0-9]{2}:[0-9]{2} +#[0-9]+ +pivot_pair') -ge 3 ]] ||
  fail "fewer than 3 upcoming pivot pairs with countdowns"
pass "schedule: upcoming pivot pairs with countdowns"
capture | grep -qE '^YAW +(—|-) +[-+][0-9]+\.[0-9]{4}' || fail "the estimated yaw is not shown"
capture | grep -qE 'meas +est +ref +est-ref' || fail "no attitude table header"
pass "attitude: estimated yaw shown"
if capture | grep -qi 'truth'; then fail "truth shown to an operator"; fi

# --- 2. manual override on the : line ----------------------------------------------------------
# Between the plan's first pair (00:01:00, pulses until ~00:03) and the next (00:31:00),
# and paused while typing: no pulse runs when the step is sent (the session would rightly
# reject it: "pivot busy").
wait_for 'T\+00:(0[4-9]|1[0-9]):' 20
keys ' '
wait_for 'PAUSED' 5
command_line "hold pivot"
wait_for 'HELD pivot' 5
wait_for 'pivot_pair .* suspended' 5
pass "hold pivot: the automatic pivot pairs are suspended"
command_line "pivot step 0.1"
keys ' '  # run: the step is sent at once
wait_for 'RUN 300x' 5
keys 2  # focus the history
wait_for 'History' 5
wait_for '#[0-9]+ +pivot_step +\+0\.1000 deg +\+0\.1000 deg +operator +executed' 10
pass "history: pivot_step with source operator, executed"
capture | grep -qE 'pivot_pair .* suspended' || fail "the pivot pairs are no longer shown suspended"
grep -qE '^[0-9.e+]+ hold pivot$' "$RUN/operator.txt" || fail "operator.txt lacks 'hold pivot'"
grep -qE '^[0-9.e+]+ pivot step 0\.1$' "$RUN/operator.txt" || fail "operator.txt lacks 'pivot step 0.1'"
grep -qE ',operator,operator,[0-9]+,hold pivot' "$RUN/events.csv" || fail "events.csv lacks the operator's hold"
pass "run folder: operator.txt and events.csv record the override"

# --- 3. a bad command: error in place, nothing changes --------------------------------------
before=$(lines_of "$RUN/operator.txt")
keys ' '  # pause: nothing moves while we look
wait_for 'PAUSED' 5
screen_before=$(capture | sed -n '13,30p' | grep -E '^ [0-9]' || true)
command_line "pivto step 1"
wait_for "unknown command 'pivto'" 5
capture | tail -1 | grep -q "pivto step 1: unknown command 'pivto'" || fail "the error is not on the status line"
if capture | grep -qE '^:'; then fail "the mistyped line stays open"; fi
[[ $(lines_of "$RUN/operator.txt") == "$before" ]] || fail "a bad command was recorded as an input that ran"
grep -qE "^[0-9.e+]+ # not run: pivto step 1  \(unknown command 'pivto'" "$RUN/operator.txt" ||
  fail "operator.txt lacks the mistyped line (as a comment: # not run: ...)"
grep -q "pivto step 1: unknown command" "$RUN/events.csv" || fail "events.csv lacks the rejected input"
keys ']'  # a key typed after it is a key: the chart window gets longer
wait_for 'last 6 h' 5
keys '['
wait_for 'last 3 h' 5
keys ':'
sleep 0.15
keys Up  # : then Up brings the line back to edit
wait_for '^:pivto step 1' 5
keys Escape
sleep 0.2
keys Escape  # clears the status message
sleep 0.3
screen_after=$(capture | sed -n '13,30p' | grep -E '^ [0-9]' || true)
[[ "$screen_before" == "$screen_after" ]] || fail "a bad command changed the schedule or history"
if capture | grep -q "unknown command"; then fail "the error stays after Esc"; fi
pass "mistyped command: the line closes with the error, keys are keys again, Up recalls it"
command_line "pivot step 2"
wait_for 'out of family' 5
keys n
sleep 0.3
[[ $(lines_of "$RUN/operator.txt") == "$before" ]] || fail "an out-of-family step was sent although answered no"
keys Escape
sleep 0.2
pass "an out-of-family pivot step asks for confirmation; no: not sent"

# --- 4. resize: 60x15, 80x24 and 200x60 redraw without garbage, nothing drawn over anything ----
# Issue 28: panels are dropped, never drawn over one another: the header's clocks are whole
# beside the alarm badge, every panel title line is whole ("─ Title ─...─" to its edge), the
# schedule never says "rows 1-0", the log (or the lower panel's tabs) is there.
check_overwrites() {
  local a=$1 w=$2 h=$3 first
  first=$(head -1 <<<"$a")
  grep -qE 'T\+([0-9]+d)?[0-9]{2}:[0-9]{2}:[0-9]{2}( |$)' <<<"$first" || fail "${w}x${h}: the elapsed clock is cut: $first"
  grep -qE '(no alarms|alarms [0-9]+ active|[0-9]+ active|ALARMS [0-9]+( \(a: ack\))?|![0-9]+) *$' <<<"$first" ||
    fail "${w}x${h}: the alarm badge is not whole at the right end: $first"
  if grep -qE 'Z  T\+' <<<"$first"; then
    grep -qE ' 2[0-9]{3}-[0-9]{2}-[0-9]{2} [0-9]{2}:[0-9]{2}:[0-9]{2}Z  T\+' <<<"$first" || fail "${w}x${h}: the UTC clock is cut: $first"
  fi
  if grep -q 'rows 1-0' <<<"$a"; then fail "${w}x${h}: the schedule says rows 1-0"; fi
  grep -qE '(─ Log ─|\[Log\]|─ .*\]? Log( |\[))' <<<"$a" || fail "${w}x${h}: no log panel or tab"
  # The lower panels' title lines run to the right edge and end in the rule's last dash
  # (console/panel_view.cpp keeps it): text drawn over one would not.
  local l n=0
  while IFS= read -r l; do
    [[ $l =~ ^─\ (\[?)(Schedule|History|Log|Procedure|Service) ]] || continue
    n=$((n + 1))
    [[ $l =~ ─$ ]] || fail "${w}x${h}: a panel title line is cut or drawn over: $l"
  done <<<"$a"
  ((n >= 2)) || fail "${w}x${h}: fewer than two lower panels (schedule and log)"
}
check_size() {
  local w=$1 h=$2 a b
  tmx resize-window -t "$PANE" -x "$w" -y "$h"
  keys Escape  # clears the status message: the key hints reach the bottom-right corner
  # The redraw at the new size, however loaded the machine (up to 10 s): all rows there,
  # none wider than the pane, the schedule panel drawn.
  local i
  for ((i = 0; i < 50; ++i)); do
    sleep 0.2
    a=$(capture)
    [[ $(echo "$a" | wc -l) -eq $h ]] && (($(wc -L <<<"$a") <= w)) && echo "$a" | grep -qE '^─ Schedule' && break
  done
  sleep 0.4
  a=$(capture)
  keys C-l  # a full repaint: what the incremental redraw shows must equal it
  sleep 0.4
  b=$(capture)
  [[ "$a" == "$b" ]] || { diff <(echo "$a") <(echo "$b") >&2; fail "${w}x${h}: the redraw differs from a full repaint"; }
  [[ $(echo "$a" | wc -l) -eq $h ]] || fail "${w}x${h}: not $h rows"
  (($(wc -L <<<"$a") <= w)) || fail "${w}x${h}: a line wider than the pane"
  check_overwrites "$a" "$w" "$h"
  if ((w >= 80)); then
    echo "$a" | head -1 | grep -qE '^ tiltops +2[0-9]{3}-' || fail "${w}x${h}: no header on the first row"
    echo "$a" | grep -qE '^YAW ' || fail "${w}x${h}: no estimated yaw"
  fi
  echo "$a" | grep -qE '^─ Attitude' || fail "${w}x${h}: no attitude panel"
  echo "$a" | grep -qE '^─ Schedule' || fail "${w}x${h}: no schedule panel"
  [[ $(echo "$a" | grep -c 'Schedule') -eq 1 ]] || fail "${w}x${h}: stale panels left on screen"
  tail -1 <<<"$a" | grep -qE '^ \? help  Space pause( +\+/- warp( +: command( +n next cmd( +Tab focus( +q quit( +/ search( +a ack( +\[ \] window( +L limits)?)?)?)?)?)?)?)?)?$' ||
    fail "${w}x${h}: the status line is not clean to the right edge"
  # The header's right end (the alarm count) sits at the new right edge.
  local len
  len=$(head -1 <<<"$a" | wc -L)
  ((len >= w - 2)) || fail "${w}x${h}: the header does not span the width ($len of $w)"
}
check_size 60 15
a=$(capture)
grep -qE '^─ Schedule ─ [0-9]+ upcoming' <<<"$a" || fail "60x15: the schedule title"
pass "resize to 60x15: panels dropped, none drawn over another, the log kept"
check_size 80 24
pass "resize to 80x24"
check_size 200 60
capture | grep -qE '─ History' || fail "200x60: no history panel"
capture | grep -qE '─ Procedure' || fail "200x60: no procedure panel"
capture | grep -qE '─ Log' || fail "200x60: no log panel"
pass "resize to 200x60 (all four lower panels)"
check_size 100 30

# --- 5a. :proc abort asks as x does ------------------------------------------------------------
command_line "proc abort"
wait_for 'Abort the procedure\?' 5
keys n
wait_for 'the procedure keeps running' 5
capture | grep -qE 'proc daily_plan: (running|waiting)' || fail "the plan did not keep running after n"
grep -q 'proc abort' "$RUN/operator.txt" && fail "a declined proc abort was recorded"
keys x
wait_for 'Abort the procedure\?' 5
keys n
sleep 0.2
pass ":proc abort asks for confirmation as x does; n keeps the plan"

# --- 5b. / searches the log and never falls through to hotkeys ---------------------------------
keys '/'
sleep 0.15
keys -l 'query'
keys Enter
wait_for '/query: not found' 5
capture | grep -q 'Quit anyway' && fail "/query reached the q and y hotkeys"
keys 3  # the log has the focus: / searches it (from the history, the history)
keys '/'
sleep 0.15
keys -l 'pivot_pair executed'
keys Enter
wait_for '/pivot_pair executed: match 1 of [0-9]+ in the log' 5
n_matches=$(capture | grep -oE 'match 1 of [0-9]+' | awk '{print $4}')
if ((n_matches > 1)); then
  keys n
  wait_for 'match 2 of' 5
  keys N
  wait_for 'match 1 of' 5
fi
keys Enter
wait_for 'Log: the full record' 5
capture | grep -qE 'pivot_pair executed rate=' || fail "the record does not show the whole event"
keys Escape
sleep 0.2
keys Escape
wait_for 'search ended' 5
pass "/ search: $n_matches matches of 'pivot_pair executed', n/N step, Enter shows the event; /query is a search"

# --- 5. quit asks while the plan runs; the terminal is restored ----------------------------
keys ' '  # run again
keys q
wait_for 'Quit anyway' 5
keys n
sleep 0.3
if capture | grep -q 'Quit anyway'; then fail "n did not keep the console open"; fi
keys q
wait_for 'Quit anyway' 5
keys y
wait_for 'STTY:' 15
capture | grep -q 'TILTOPS_EXIT=0' || fail "tiltops did not exit with 0"
capture | grep -qE 'STTY: icanon echo' || fail "the terminal is not restored (canonical mode, echo)"
if capture | grep -qE '─ Schedule|─ Attitude'; then fail "the console's screen is left behind"; fi
capture | grep -q "run folder: $RUN" || fail "no run folder line"
for f in telemetry.csv events.csv commands.csv operator.txt summary.json; do
  [[ -s $RUN/$f ]] || fail "run folder lacks $f"
done
grep -qE '^[0-9]+,pivot_step,operator,operator,executed,' "$RUN/commands.csv" || fail "commands.csv lacks the operator's step"
pass "quit: asked first, terminal restored, run folder written"
# Issue 28: the journal's inputs hold what operator.txt holds, the mistyped line included.
if command -v sqlite3 >/dev/null; then
  [[ $(sqlite3 "$RUN/session.db" "SELECT count(*) FROM inputs") == $(grep -cvE '^#|^$' "$RUN/operator.txt") ]] ||
    fail "the journal's inputs and operator.txt differ"
  [[ $(sqlite3 "$RUN/session.db" "SELECT count(*) FROM inputs WHERE line LIKE '# not run: pivto step 1%'") == 1 ]] ||
    fail "the journal's inputs lack the mistyped line"
  pass "operator.txt and the journal's inputs both hold every input, the mistyped one as a comment"
fi

# --- 6. replay headless from operator.txt: byte-identical telemetry ---------------------------
DUR=$(json_number "$RUN/summary.json" duration_s)
[[ -n $DUR ]] || fail "no duration_s in summary.json"
"$BIN" run "$PROCS/daily_plan.lua" --scenario koreasat_i2 --operator "$RUN/operator.txt" --duration "$DUR" \
  --out "$WORK/replay" --quiet || fail "the headless replay failed"
n=$(same_prefix "$RUN/telemetry.csv" "$WORK/replay/telemetry.csv")
pass "replay with the daily plan: $n telemetry rows byte-identical"

# --- 7. Ctrl-C: the run folder is complete, the terminal restored ------------------------------
RUN2=$WORK/ctrlc
start 80 24 --no-procedure --warp 1000 --out "$RUN2"
wait_for 'T\+[0-9]{2}:[0-9]{2}:[0-9]{2}' 15
command_line "hold pivot"
wait_for 'HELD pivot' 5
command_line "torquer auto"
command_line "pivot step -0.2"
command_line "release pivot"
wait_for 'released pivot' 5
sleep 1
keys C-c
wait_for 'STTY:' 15
capture | grep -q 'TILTOPS_EXIT=130' || fail "Ctrl-C: exit status is not 130"
capture | grep -qE 'STTY: icanon echo' || fail "Ctrl-C: the terminal is not restored"
[[ -s $RUN2/summary.json && -s $RUN2/commands.csv ]] || fail "Ctrl-C: the run folder is incomplete"
grep -qE '"result": "interrupted"' "$RUN2/summary.json" && grep -qE '"exit_code": 130' "$RUN2/summary.json" &&
  grep -qE '"interrupted": "SIGINT"' "$RUN2/summary.json" || fail "Ctrl-C: summary.json does not say interrupted, 130"
[[ $(lines_of "$RUN2/operator.txt") -eq 4 ]] || fail "Ctrl-C: operator.txt should hold 4 inputs"
DUR2=$(json_number "$RUN2/summary.json" duration_s)
"$BIN" run --scenario koreasat_i2 --operator "$RUN2/operator.txt" --duration "$DUR2" --out "$WORK/replay2" --quiet ||
  fail "the headless replay of the Ctrl-C session failed"
n=$(same_prefix "$RUN2/telemetry.csv" "$WORK/replay2/telemetry.csv")
pass "Ctrl-C: run folder complete, exit 130, terminal restored; replay $n rows byte-identical"

# --- 8. a prompt answered in the dialog after some simulated time; replayed headless ----------
RUN3=$WORK/prompt
start 100 30 --procedure "$HERE/prompt_trim.lua" --warp 100 --out "$RUN3"
wait_for 'prompt_trim asks' 15
wait_for 'Trim the pivot by \(deg\)\?' 5
wait_for 'one of: 0\.05 \| -0\.05' 5
wait_for '> 0\.05 ' 5
pass "dialog: the procedure's question, its choices and the default"
wait_for 'T\+00:0[4-9]:' 20  # the clock runs on behind the dialog; the procedure waits
capture | grep -q 'prompt_trim asks' || fail "the dialog closed by itself"
keys Tab
wait_for '> -0\.05' 5
keys Enter
wait_for 'answered -0\.05' 5
if capture | grep -q 'prompt_trim asks'; then fail "the dialog stays after the answer"; fi
pass "dialog: a choice picked with Tab and answered while the clock runs"
wait_for 'prompt_trim +trim executed' 20  # the log panel: the procedure went on after the answer
keys q
wait_for 'Quit anyway' 5
keys y
wait_for 'STTY:' 15
capture | grep -q 'TILTOPS_EXIT=0' || fail "tiltops did not exit with 0 after the prompt session"
line=$(grep -E '^[0-9.e+]+ answer trim -0\.05$' "$RUN3/operator.txt") || fail "operator.txt lacks 'answer trim -0.05'"
t_answer=${line%% *}
awk -v t="$t_answer" 'BEGIN { exit !(t >= 240) }' || fail "the answer's time tag $t_answer is not after some simulated time"
grep -qE ',prompt_trim,[0-9]*,ask trim: answered -0\.05 by the operator' "$RUN3/events.csv" ||
  fail "events.csv lacks the answer"
grep -qE 'trim executed' "$RUN3/events.csv" || fail "the procedure's trim did not execute in the console"
console_trim=$(grep -E '^[0-9]+,pivot_step,procedure,prompt_trim,' "$RUN3/commands.csv") ||
  fail "commands.csv lacks the procedure's trim"
pass "run folder: the dialog's answer is in operator.txt at t=$t_answer s"
DUR3=$(json_number "$RUN3/summary.json" duration_s)
"$BIN" run "$HERE/prompt_trim.lua" --scenario koreasat_i2 --operator "$RUN3/operator.txt" --duration "$DUR3" \
  --out "$WORK/replay3" --quiet || fail "the headless replay of the prompt session failed"
grep -qE ',prompt_trim,[0-9]*,ask trim: answered -0\.05 by the operator' "$WORK/replay3/events.csv" ||
  fail "the replay did not take the operator file's answer"
replay_trim=$(grep -E '^[0-9]+,pivot_step,procedure,prompt_trim,' "$WORK/replay3/commands.csv") ||
  fail "the replay lacks the procedure's trim"
[[ "$console_trim" == "$replay_trim" ]] ||
  fail "the trim differs: console '$console_trim', replay '$replay_trim'"
n=$(same_prefix "$RUN3/telemetry.csv" "$WORK/replay3/telemetry.csv")
pass "replay of the prompt session: the trim at the answer's time, $n telemetry rows byte-identical"

# --- 10. Ctrl-R, mark and rewind (issue 11) ------------------------------------------------
RUN5=$WORK/rewind
rm -rf "$RUN5" "$RUN5"-b*
start 100 30 --no-procedure --warp 600 --out "$RUN5"
wait_for 'T\+00:(0[2-9]|[1-5][0-9]):' 20
keys ' '
wait_for 'PAUSED' 5
command_line "pitch bias 0.01"
command_line "hold torquer"
command_line "mark here"
wait_for 'mark here at' 5
keys C-r
wait_for "\(reverse-i-search\)'':" 5
keys -l 'bias'
wait_for "\(reverse-i-search\)'bias': pitch bias 0\.01" 5
keys -l 'zz'
wait_for "\(failing reverse-i-search\)'biaszz': pitch bias 0\.01" 5
keys Escape
sleep 0.2
capture | grep -q 'reverse-i-search' && fail "Esc did not cancel the reverse search"
keys Escape
sleep 0.2
keys C-r
keys -l 'o'
wait_for "\(reverse-i-search\)'o': hold torquer" 5
keys C-r
wait_for "\(failing reverse-i-search\)'o': hold torquer" 5
keys Enter
sleep 0.2
capture | grep -q 'reverse-i-search' && fail "Enter did not take the match"
keys C-u
keys Escape
pass "Ctrl-R: narrows as typed, says failing, Esc cancels, Enter takes the match onto the line"
keys ' '
wait_for 'RUN 600x' 5
sleep 2
keys ' '
wait_for 'PAUSED' 5
command_line "rewind here"
wait_for 'rewound to mark here' 10
[[ -s $RUN5/summary.json ]] || fail "rewind: the parent's run folder is not complete"
keys q
wait_for 'TILTOPS_EXIT=0' 10
capture | grep -q "run folder: $RUN5-b1" || fail "the console does not name the branch's folder at exit"
grep -q '"parent": "'"$RUN5"'"' "$RUN5-b1/summary.json" || fail "the branch's summary.json does not name its parent"
"$BIN" journal "$RUN5-b1" | grep -q "^branch of $RUN5 at " || fail "tiltops journal does not show the branch"
pass "mark and rewind: the session went on in $RUN5-b1, which names its parent"
start 100 30 --from "$RUN5" --at here
wait_for 'rewound to mark here' 15
keys C-r
keys -l 'bias'
wait_for "\(reverse-i-search\)'bias': pitch bias 0\.01" 5
keys Escape
keys Escape
keys q
wait_for 'TILTOPS_EXIT=0' 10
capture | grep -q "run folder: $RUN5-b2" || fail "--from --at did not take the next branch folder"
cmp <(head -n 20 "$RUN5/telemetry.csv") <(head -n 20 "$RUN5-b2/telemetry.csv") || fail "--from: telemetry differs"
pass "--from DIR --at MARK: a new branch $RUN5-b2, its : history read from the parent's journal"
start 100 30 --from "$RUN5" --at 30d
wait_for 'TILTOPS_EXIT=2' 10
tmx capture-pane -p -J -t "$PANE" | tr -s ' ' | grep -q 'beyond the end of that run' || fail "--at beyond the parent's end: no clear message"
pass "--at beyond the parent's end: exit 2 with the reason"

# --- 9. a long session: pace at 30000x, under 1 % CPU paused, Ctrl-C within a second ----------
RUN4=$WORK/long
start 200 60 --warp 30000 --out "$RUN4"
wait_for 'T\+[0-9]{2}:[0-9]{2}:[0-9]{2}' 15
sleep 12
elapsed=$(capture | grep -oE 'T\+([0-9]+d)?[0-9]{2}:[0-9]{2}:[0-9]{2}' | head -1 | sed 's/T+//')
echo "info: after 12 s at 30000x the console is at T+$elapsed ($(capture | grep -oE '\(eff [0-9]+x\)' | head -1 || echo 'keeping pace'))"
pane_pid=$(tmx list-panes -t "$PANE" -F '#{pane_pid}')
pid=$(pgrep -P "$pane_pid" | head -1)
[[ -n $pid && -r /proc/$pid/stat ]] || fail "cannot find the console's process"
keys ' '
wait_for 'PAUSED' 5
sleep 1
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
c0=$(ticks "$pid")
sleep 5
c1=$(ticks "$pid")
hz=$(getconf CLK_TCK)
cpu=$(awk -v a="$c0" -v b="$c1" -v hz="$hz" 'BEGIN { printf "%.2f", (b - a) / hz / 5 * 100 }')
echo "info: paused CPU $cpu % over 5 s"
awk -v c="$cpu" 'BEGIN { exit !(c <= 1.0) }' || fail "paused, the console uses $cpu % CPU (more than 1 %)"
keys ' '
sleep 2
t0=$(date +%s.%N)
keys C-c
wait_for 'STTY:' 15
t1=$(date +%s.%N)
dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
echo "info: Ctrl-C after T+$elapsed: ended in $dt s"
awk -v d="$dt" 'BEGIN { exit !(d <= 1.0) }' || fail "Ctrl-C took $dt s (more than a second)"
capture | grep -q 'TILTOPS_EXIT=130' || fail "Ctrl-C: exit status is not 130"
[[ -s $RUN4/summary.json ]] || fail "Ctrl-C after a long session: no summary.json"
pass "long session: paused $cpu % CPU, Ctrl-C ended it in $dt s with the run folder written"

echo "PASS: console end-to-end ($(($(date +%s) - T0)) s)"
