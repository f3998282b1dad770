#!/usr/bin/env bash
# docs/physics.md says what the program measures: the short tables of
# scripts/physics-tables.sh (the paper's figures, the default scenario, the disturbed
# filter, the service, the products) are measured again and compared with the document's,
# digit for digit at their printed precision. The long ones (the torquer sweep, the secular
# 60 days and year) are checked by `scripts/physics-tables.sh --check` only.
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

if out=$(bash "$src/scripts/physics-tables.sh" --quick --check "$bin" "$work/tables" 2>&1); then
  ok "docs/physics.md: the short tables equal what the program measures"
else
  bad "docs/physics.md: a short table differs from what the program measures" "$out"
fi

# The check is a real comparison: a document whose table differs by one digit fails it,
# with the diff and the regeneration command.
sed '/<!-- table:eq8 -->/,/<!-- \/table -->/s/0\.1195 day/0.1196 day/' "$src/docs/physics.md" >"$work/physics.md"
if out=$(bash "$src/scripts/physics-tables.sh" --quick --check --reuse --doc "$work/physics.md" "$bin" "$work/tables" 2>&1); then
  bad "a changed digit in docs/physics.md passes the check"
elif grep -q 'table eq8 differs' <<<"$out" && grep -q -- '-| t = (ω + ν)/ω0.*0.1196 day' <<<"$out" &&
     grep -q 'physics-tables.sh --quick --update' <<<"$out"; then
  ok "a changed digit fails the check, with the diff and how to regenerate"
else
  bad "the failed check does not show the diff and the regeneration command" "$out"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
