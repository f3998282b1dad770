# Docs that cannot drift (issue 30): the committed reference pages are what `tiltops help`
# prints now; `tiltops help` lists every sub-command and topic; an unknown topic exits 2
# naming the known ones; the terminal pages fit 80 columns.
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

if sh "$src/scripts/gen-docs.sh" --check "$bin" > "$work/check.txt" 2>&1; then
  ok "docs/procedures.md, docs/scenarios.md, docs/commands.md are the code's"
else
  bad "generated docs differ" "$(cat "$work/check.txt")"
fi

"$bin" help > "$work/overview.txt"; rc=$?
if [ $rc = 0 ] && grep -q '^  run ' "$work/overview.txt" && grep -q '^  help ' "$work/overview.txt" &&
   grep -q '^  api ' "$work/overview.txt" && grep -q '^  instructor ' "$work/overview.txt"; then
  ok "tiltops help lists the sub-commands and the topics"
else
  bad "tiltops help overview (rc $rc)" "$(cat "$work/overview.txt")"
fi

"$bin" help apii > "$work/out.txt" 2> "$work/err.txt"; rc=$?
if [ $rc = 2 ] && grep -q "unknown topic" "$work/err.txt" && grep -q "api, scenario, commands, instructor" "$work/err.txt"; then
  ok "an unknown topic exits 2 naming the known ones"
else
  bad "unknown topic (rc $rc)" "$(cat "$work/err.txt")"
fi

for topic in api scenario commands instructor; do
  "$bin" help $topic > "$work/$topic.txt"; rc=$?
  # Columns, not bytes: UTF-8 characters, combining marks none.
  perl -CSD -ne 'chomp; s/\p{Mn}//g; print "$_\n" if length > 80' "$work/$topic.txt" > "$work/$topic.wide"
  wide=$(wc -l < "$work/$topic.wide")
  if [ $rc = 0 ] && [ -s "$work/$topic.txt" ] && [ "$wide" = 0 ]; then
    ok "tiltops help $topic fits 80 columns"
  else
    bad "tiltops help $topic (rc $rc, $wide lines over 80 columns)" "$(head -5 "$work/$topic.wide")"
  fi
done

echo "$pass passed, $fail failed"
[ $fail = 0 ]
