#!/usr/bin/env bash
# Issue 26: files that are not files, by class, through every entry point of the executable
# that reads a file. Each entry point gets a FIFO nobody writes, a directory, a link to
# /dev/zero, a file over its cap and (text inputs) a file holding a NUL byte; every one must
# be refused at once (exit 2, the file named, what it is said). `timeout 10` around each
# command turns a hang into a failure instead of a stalled suite. Then the names and output
# folders: a rewind into its parent run folder, a run folder that would overwrite its own
# operator file, a NUL in a path from a scenario, a campaign run id that is a path, and
# messages bounded however long the value.
# usage: hostile_files_test.sh TILTOPS_BINARY SOURCE_DIR
. "$(cd "$(dirname "$0")/.." && pwd)/cli/lib.sh" "$@"

# expect NAME EXIT_CODE PATTERN -- command...: the exit code, and PATTERN (ERE) in the output.
expect() {
  local name=$1 code=$2 pattern=$3
  shift 4
  local out rc
  out=$(timeout 10 "$@" 2>&1 </dev/null)
  rc=$?
  if [ "$rc" -eq 124 ]; then
    bad "$name" "hung: killed after 10 s"
  elif [ "$rc" -ne "$code" ]; then
    bad "$name" "exit $rc, expected $code: $(echo "$out" | head -3 | cut -c1-300)"
  elif [ -n "$pattern" ] && ! grep -qE -- "$pattern" <<<"$out"; then
    bad "$name" "output lacks /$pattern/: $(echo "$out" | head -3 | cut -c1-300)"
  else
    ok "$name"
  fi
}

# What the refusal of each kind of hostile file says.
declare -A said=([fifo]="FIFO" [dir]="directory" [zero]="character device" [big]="too large" [nul]="NUL|\\\\x00")

# h/KIND.EXT for every kind and extension: the hostile files.
h=$work/h
mkdir -p "$h"
for ext in lua opm oem txt; do
  mkfifo "$h/fifo.$ext"
  mkdir "$h/dir.$ext"
  ln -s /dev/zero "$h/zero.$ext"
  truncate -s 70M "$h/big.$ext"  # sparse: over every text input's cap (64 MiB at most)
done
printf 'return {\n  name = "x\0y",\n}\n' >"$h/nul.lua"
printf 'CCSDS_OPM_VERS = 2.0\n\0\n' >"$h/nul.opm"
printf 'CCSDS_OEM_VERS = 2.0\n\0\n' >"$h/nul.oem"
printf '0 note a\n0 note b\0c\n' >"$h/nul.txt"

scen=$src/procedures/scenarios/koreasat_i2.lua
out=$work/out
run=("$bin" run --scenario "$scen" --duration 1m --quiet --out "$out")  # an array: `timeout` runs no function

for kind in fifo dir zero big nul; do
  pat=${said[$kind]}
  # The run's own files.
  expect "run --opm $kind" 2 "$kind\.opm.*($pat)" -- "${run[@]}" --opm "$h/$kind.opm"
  expect "run --operator $kind" 2 "$kind\.txt.*($pat)" -- "${run[@]}" --operator "$h/$kind.txt"
  expect "run PROCEDURE $kind" 2 "$kind\.lua.*($pat)" -- "${run[@]}" "$h/$kind.lua"
  # --scenario FILE: a directory is no scenario file there (the name is looked for instead).
  [ "$kind" = dir ] && spat="dir\.lua" || spat="$kind\.lua.*($pat)"
  expect "run --scenario $kind" 2 "$spat" -- "$bin" run --scenario "$h/$kind.lua" --duration 1m --out "$out"
  expect "check $kind" 2 "$kind\.lua.*($pat)" -- "$bin" check "$h/$kind.lua"
  [ "$kind" = dir ] || expect "test $kind" 2 "$kind\.lua.*($pat)" -- "$bin" test "$h/$kind.lua"
  expect "campaign $kind" 2 "$kind\.lua.*($pat)" -- "$bin" campaign "$h/$kind.lua" --out "$work/camp-$kind" --dry-run
  # Files a scenario names: orbit = { opm/oem = ... } and extends.
  printf 'return { extends = "koreasat_i2", orbit = { opm = "h/%s.opm" } }\n' "$kind" >"$work/s-opm-$kind.lua"
  expect "scenario orbit.opm $kind" 2 "$kind\.opm.*($pat)" -- "$bin" run --scenario "$work/s-opm-$kind.lua" --duration 1m --out "$out"
  printf 'return { extends = "koreasat_i2", orbit = { oem = "h/%s.oem" } }\n' "$kind" >"$work/s-oem-$kind.lua"
  expect "scenario orbit.oem $kind" 2 "$kind\.oem.*($pat)" -- "$bin" run --scenario "$work/s-oem-$kind.lua" --duration 1m --out "$out"
  if [ "$kind" != dir ]; then  # extends looks for a file: a directory of that name is not one
    printf 'return { extends = "h/%s.lua" }\n' "$kind" >"$work/s-ext-$kind.lua"
    expect "scenario extends $kind" 2 "$kind\.lua.*($pat)" -- "$bin" run --scenario "$work/s-ext-$kind.lua" --duration 1m --out "$out"
  fi
  # An operator line's file: orbit update FILE.opm, from an --operator file.
  printf '0 orbit update %s\n' "$h/$kind.opm" >"$work/op-$kind.txt"
  expect "operator orbit update $kind" 2 "$kind\.opm.*($pat)" -- "${run[@]}" --operator "$work/op-$kind.txt" --strict-operator
done

# require() in a procedure: a library that is not a file (TILTOPS_PROCEDURES moves lib/).
P=$work/procs
mkdir -p "$P/lib"
ln -s "$src/procedures/scenarios" "$P/scenarios"
for kind in fifo dir zero big nul; do
  pat=${said[$kind]}
  if [ "$kind" = dir ]; then mkdir "$P/lib/h_$kind.lua"; elif [ "$kind" = fifo ]; then mkfifo "$P/lib/h_$kind.lua";
  else cp -P "$h/$kind.lua" "$P/lib/h_$kind.lua"; fi
  printf 'local m = require("h_%s")\nwait(1)\n' "$kind" >"$work/req-$kind.lua"
  expect "require $kind" 2 "h_$kind\.lua.*($pat)" -- env TILTOPS_PROCEDURES="$P" "$bin" run "$work/req-$kind.lua" \
    --scenario "$scen" --duration 1m --quiet --out "$out"
done

# Run folders whose files are not files: journal, plot, --from.
for kind in fifo dir zero; do
  pat=${said[$kind]}
  d=$work/run-$kind
  mkdir -p "$d"
  case $kind in
    fifo) mkfifo "$d/session.db" "$d/telemetry.csv" ;;
    dir) mkdir "$d/session.db" "$d/telemetry.csv" ;;
    zero) ln -s /dev/zero "$d/session.db"; ln -s /dev/zero "$d/telemetry.csv" ;;
  esac
  expect "journal $kind session.db" 2 "session\.db.*($pat)" -- "$bin" journal "$d"
  expect "plot $kind telemetry.csv" 2 "telemetry\.csv.*($pat)" -- "$bin" plot "$d"
  expect "run --from $kind session.db" 2 "session\.db.*($pat)" -- "$bin" run --from "$d" --at 30 --out "$work/b-$kind"
done
mkfifo "$work/fifo-folder"
expect "run --from a FIFO" 2 "fifo-folder" -- "$bin" run --from "$work/fifo-folder" --at 30 --out "$work/b-x"
expect "plot a FIFO" 2 "fifo-folder" -- "$bin" plot "$work/fifo-folder"

# --- Output folders: never an input of the same command, never the parent of a branch.
parent=$work/parent
if "$bin" run --scenario "$scen" --duration 2m --quiet --out "$parent" >/dev/null 2>&1; then
  ok "a parent run"
else
  bad "a parent run" "tiltops run --out $parent failed"
fi
before=$(md5sum "$parent/session.db" | cut -d' ' -f1)
expect "rewind into its own parent folder" 2 "parent run" -- "$bin" run --from "$parent" --at 60 --out "$parent"
expect "rewind into its parent folder (another spelling)" 2 "parent run" -- "$bin" run --from "$parent" --at 60 --out "$parent/../parent/"
expect "rewind inside its parent folder" 2 "inside the parent run" -- "$bin" run --from "$parent" --at 60 --out "$parent/b1"
after=$(md5sum "$parent/session.db" | cut -d' ' -f1)
[ "$before" = "$after" ] && ok "the parent's journal is untouched" || bad "the parent's journal is untouched" "$before != $after"
expect "rewind beside its parent" 0 "" -- "$bin" run --from "$parent" --at 60 --quiet --out "$work/parent-b"
cp "$parent/operator.txt" "$work/op-copy.txt"
expect "a run folder over its own --operator file" 2 "operator\.txt.*--operator" -- \
  "$bin" run --scenario "$scen" --duration 1m --operator "$parent/operator.txt" --out "$parent"
cmp -s "$parent/operator.txt" "$work/op-copy.txt" && ok "the operator file is untouched" || bad "the operator file is untouched"
cp "$scen" "$work/sc.lua"
expect "forecast --out over its scenario" 2 "scenario" -- "$bin" forecast --scenario "$work/sc.lua" --out "$work/sc.lua" --no-plot
cmp -s "$scen" "$work/sc.lua" && ok "the scenario is untouched" || bad "the scenario is untouched"
expect "ephemeris --out over its scenario" 2 "scenario" -- "$bin" ephemeris --scenario "$work/sc.lua" --out "$work/sc.lua"
expect "reference --out over its scenario" 2 "scenario" -- "$bin" reference --scenario "$work/sc.lua" --out "$work/sc.lua"

# --- NUL in a path from a scenario: the file shown is the file opened, or nothing is.
cp "$src/procedures/orbits/koreasat_116e.opm" "$work/ok.opm"
printf 'return { extends = "koreasat_i2", orbit = { opm = "ok.opm\\0.other" } }\n' >"$work/s-nul-path.lua"
expect "a NUL in orbit.opm's path" 2 "NUL" -- "$bin" run --scenario "$work/s-nul-path.lua" --duration 1m --out "$out"
printf 'return { extends = "koreasat_i2", orbit = { oem = "ok.oem\\0x" } }\n' >"$work/s-nul-oem.lua"
expect "a NUL in orbit.oem's path" 2 "NUL" -- "$bin" run --scenario "$work/s-nul-oem.lua" --duration 1m --out "$out"
printf 'return { extends = "koreasat_i2\\0.lua" }\n' >"$work/s-nul-ext.lua"
expect "a NUL in extends" 2 "NUL|no such" -- "$bin" run --scenario "$work/s-nul-ext.lua" --duration 1m --out "$out"

# --- A campaign run id is a path component: plain names only.
cat >"$work/camp.lua" <<EOF
return { name = "hostile", scenario = "$scen", duration = "1m", metrics = { "result" },
         sweep = { ["orbit.i_deg"] = { 1, 2 } } }
EOF
if "$bin" campaign "$work/camp.lua" --out "$work/camp" --dry-run >/dev/null 2>&1; then
  python3 - "$work/camp/campaign.json" <<'EOF'
import json, sys
p = sys.argv[1]
m = json.load(open(p))
m["runs"][0]["id"] = "../../escape"
m["runs"][1]["id"] = "a\nb"
json.dump(m, open(p, "w"))
EOF
  expect "campaign-run: a run id with ../" 2 "run id must be a plain name" -- "$bin" campaign-run "$work/camp" 0
  expect "campaign-run: a run id with a newline" 2 "run id must not hold a control character" -- "$bin" campaign-run "$work/camp" 1
  [ -e "$work/escape" ] && bad "nothing written outside the campaign folder" || ok "nothing written outside the campaign folder"
else
  bad "campaign --dry-run" "could not prepare $work/camp"
fi

# --- Messages stay bounded: at most ~100 characters of a value, whatever its length.
long=$(head -c 100000 /dev/zero | tr '\0' a)
msg=$("$bin" "frob$long" 2>&1)
[ ${#msg} -lt 400 ] && grep -q "(100004 bytes)" <<<"$msg" && ok "a 100-kB command name is echoed cut, with its length" ||
  bad "a 100-kB command name is echoed cut, with its length" "${#msg} bytes: ${msg:0:200}"
{ printf '0 '; head -c 10485760 /dev/zero | tr '\0' x; printf '\n'; } >"$work/op-long.txt"
msg=$(timeout 10 "$bin" run --scenario "$scen" --duration 1m --quiet --operator "$work/op-long.txt" --strict-operator --out "$out" 2>&1)
[ ${#msg} -lt 65536 ] && grep -q "op-long.txt" <<<"$msg" && ok "a 10-MiB operator token: under 64 KiB of error naming the file" ||
  bad "a 10-MiB operator token: under 64 KiB of error naming the file" "${#msg} bytes: ${msg:0:200}"

echo "hostile files: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
