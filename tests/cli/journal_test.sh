#!/usr/bin/env bash
# The session journal end to end: `tiltops journal` prints the operator's log and runs
# queries, and a kill -9 in the middle of a long headless run leaves a journal that opens,
# passes PRAGMA integrity_check and holds every command sent up to its last flush (the
# deterministic run to the same simulated time is the reference).
# usage: journal_test.sh TILTOPS_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
work=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$work"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [ -n "${2:-}" ] && printf '     %s\n' "$2"; }
q() { "$bin" journal "$1" --sql "$2" | tail -n +2; }

cd "$work"
# 1. An ordinary run: the log and a query.
printf '00:10:00 note start of shift\n00:20:00 pivot step 9\n00:30:00 hold pivot\n' > ops.txt
"$bin" run --duration 2h --operator ops.txt --out r1 --quiet >/dev/null 2>&1
[ -f r1/session.db ] && ok "session.db written" || bad "session.db written"
log=$("$bin" journal r1 2>&1)
grep -q "note start of shift" <<<"$log" && grep -q "^00:30:00 *operator" <<<"$log" \
  && ok "journal prints operator inputs with time and who" || bad "journal log" "$(head -5 <<<"$log")"
[ "$(q r1 "SELECT count(*) FROM inputs")" = 3 ] && ok "three inputs journaled" || bad "inputs"
[ "$(q r1 "PRAGMA user_version")" = 4 ] && ok "schema version 4" || bad "schema version"
n_csv=$(($(wc -l < r1/commands.csv) - 1))
[ "$(q r1 "SELECT count(*) FROM commands")" = "$n_csv" ] && ok "every command of commands.csv" \
  || bad "commands" "journal $(q r1 "SELECT count(*) FROM commands"), csv $n_csv"
"$bin" journal r1 --sql "SELEC nonsense" >out.txt 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "syntax error" out.txt && ok "bad SQL: exit 2 with SQLite's message" \
  || bad "bad SQL" "rc=$rc $(cat out.txt)"
"$bin" journal nowhere >out.txt 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "nowhere" out.txt && ok "missing folder named, exit 2" || bad "missing folder" "rc=$rc"
"$bin" journal r1 --sql "DELETE FROM events" >out.txt 2>&1; rc=$?
[ $rc -eq 2 ] && [ "$(q r1 "SELECT count(*) FROM events")" != 0 ] && ok "queries are read-only" || bad "read-only" "rc=$rc"

# 2. kill -9 in the middle of a 30-day run.
"$bin" run "$src/procedures/daily_plan.lua" --duration 30d --out r2 --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 100); do
  sleep 0.1
  t=$(sqlite3 r2/session.db "SELECT value FROM run WHERE key = 'flushed_t_s'" 2>/dev/null || echo 0)
  awk -v t="$t" 'BEGIN { exit !(t > 7200) }' && break
done
sleep 0.3
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
pid=
[ "$(sqlite3 r2/session.db "PRAGMA integrity_check")" = ok ] && ok "killed run: integrity_check ok" \
  || bad "integrity_check after kill -9"
t=$(sqlite3 r2/session.db "SELECT value FROM run WHERE key = 'flushed_t_s'")
awk -v t="$t" 'BEGIN { exit !(t > 7200 && t < 30 * 86400) }' && ok "killed run: flushed to t=$t s" \
  || bad "killed run flushed time" "t=$t"
# The reference: the same run to the flushed time (the run is deterministic).
"$bin" run "$src/procedures/daily_plan.lua" --duration "$t" --out r3 --quiet >/dev/null 2>&1
sent_journal=$(sqlite3 r2/session.db "SELECT count(*) FROM commands WHERE t_sent <= $t")
sent_ref=$(sqlite3 r3/session.db "SELECT count(*) FROM commands WHERE t_sent <= $t")
[ "$sent_journal" = "$sent_ref" ] && [ "$sent_ref" -gt 0 ] \
  && ok "killed run: every command sent up to the last flush ($sent_ref)" \
  || bad "commands sent up to the last flush" "killed $sent_journal, reference $sent_ref"

echo "journal: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
