# The preamble every end-to-end shell test shares, sourced with the test's own arguments:
#   . "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"
# gives bin (the tiltops binary, $1), src (the source tree, $2), a scratch folder `work`
# removed on exit, and the counters `pass`/`fail` with ok NAME / bad NAME [DETAIL].
set -u
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [ -n "${2:-}" ] && printf '     %s\n' "$2"; }
