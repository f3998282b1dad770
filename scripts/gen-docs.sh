#!/bin/sh
# The generated reference pages: docs/procedures.md, docs/scenarios.md and docs/commands.md
# are `tiltops help TOPIC --markdown` (the pages the code prints about itself). This script
# is the one definition of which page is which topic.
#
#   scripts/gen-docs.sh [TILTOPS]           writes them (TILTOPS: default build/tiltops)
#   scripts/gen-docs.sh --check [TILTOPS]   exit 1, naming the page, when one differs
set -eu
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
src=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$src/build/tiltops}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

"$bin" help api --markdown > "$out/procedures.md"
"$bin" help scenario --markdown > "$out/scenarios.md"
{ "$bin" help commands --markdown; echo; "$bin" help instructor --markdown; } > "$out/commands.md"

status=0
for page in procedures scenarios commands; do
  if [ "$check" = 1 ]; then
    if ! cmp -s "$out/$page.md" "$src/docs/$page.md"; then
      echo "docs/$page.md differs from what the code documents:" >&2
      diff -u "$src/docs/$page.md" "$out/$page.md" | head -40 >&2 || true
      echo "regenerate with: scripts/gen-docs.sh $bin   (and commit docs/$page.md)" >&2
      status=1
    fi
  else
    cp "$out/$page.md" "$src/docs/$page.md"
    echo "wrote docs/$page.md"
  fi
done
exit $status
