#!/usr/bin/env bash
# Every file in the bad scenario corpus must make
#   sidcar run MODEL --scenario FILE --duration 0.01 --quiet --output OUT
# exit 2, print nothing on stdout, print on stderr one line naming
# FILE:LINE and containing the expected fragment, and leave nothing in
# OUT. Each file starts with a YAML comment:
#   # bad: what is wrong
#   # line: N
#   # expect: a fragment of the message
# Then a few cases a corpus file cannot hold (a zero-byte file, a UTF-16
# file, a dt or duration of the scenario against the other from the
# command line).
#
# usage: bad_corpus.sh SIDCAR_EXE BAD_DIR MODEL
set -u
if [ $# -ne 3 ]; then
  echo "usage: $0 SIDCAR_EXE BAD_DIR MODEL" >&2
  exit 2
fi
EXE=$1
DIR=$2
MODEL=$3
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sidcar-bad-scenario-XXXXXX") || exit 2
trap 'rm -rf -- "$TMP"' EXIT
OUT=$TMP/out

# expect NAME FILE LINE FRAGMENT [RUN OPTIONS...]: the run with FILE as
# its scenario (and --duration 0.01 unless options are given) fails as
# described above.
expect() {
  local name=$1 f=$2 line=$3 frag=$4
  shift 4
  local opts=("$@")
  [ ${#opts[@]} -gt 0 ] || opts=(--duration 0.01)
  rm -rf -- "$OUT"
  timeout 20 "$EXE" run "$MODEL" --scenario "$f" "${opts[@]}" --quiet \
    --output "$OUT" >"$TMP/stdout" 2>"$TMP/stderr"
  local rc=$? err why=()
  err=$(<"$TMP/stderr")
  [ $rc -eq 2 ] || why+=("exit $rc, expected 2")
  [[ $err == *"$f:$line: "* ]] || why+=("stderr lacks '$f:$line: '")
  [[ $err == *"$frag"* ]] || why+=("stderr lacks '$frag'")
  [ -s "$TMP/stdout" ] && why+=("wrote to stdout")
  [[ -n $err && $err != *$'\n'* ]] || why+=("not one line on stderr")
  if [ -e "$OUT" ] && [ -n "$(ls -A -- "$OUT")" ]; then
    why+=("left $(ls -A -- "$OUT" | tr '\n' ' ')in the output folder")
  fi
  if [ ${#why[@]} -eq 0 ]; then
    ok "$name: ${err:0:160}"
  else
    local IFS=';'
    bad "$name: ${why[*]}; stderr: ${err:0:400}"
  fi
}

count=0
for f in "$DIR"/*.yaml; do
  name=$(basename "$f")
  count=$((count + 1))
  l1= l2= l3=
  { IFS= read -r l1; IFS= read -r l2; IFS= read -r l3; } <"$f"
  line=${l2#\# line: }
  expect=${l3#\# expect: }
  if [[ $l1 != *"# bad: "* || $l2 != "# line: "* || $l3 != "# expect: "* ||
        -z $expect || ! $line =~ ^[0-9]+$ ]]; then
    bad "$name: its first lines lack '# bad:', '# line: N' or '# expect:'"
    continue
  fi
  expect "$name" "$f" "$line" "$expect"
done
[ $count -ge 40 ] || bad "only $count files in $DIR (at least 40 expected)"

# --- cases no corpus file can hold -----------------------------------------
: >"$TMP/zero_bytes.yaml"
expect "zero-byte file" "$TMP/zero_bytes.yaml" 1 "empty scenario"
printf '\xff\xfed\0u\0r\0:\0 \0001\0\n\0' >"$TMP/utf16.yaml"
expect "UTF-16 file" "$TMP/utf16.yaml" 1 \
  "a UTF-16 byte-order mark: save it as UTF-8 without it"
# the scenario's dt against its own duration (no --duration)
printf 'duration: 0.1\ndt: 0.5\n' >"$TMP/dt_own.yaml"
expect "scenario dt > scenario duration" "$TMP/dt_own.yaml" 2 \
  "dt = 0.5 s is longer than the run's duration 0.1 s" --no-settle
# --dt against the scenario's duration: the option, and the line it meets
printf '# a short run\nduration: 0.1\n' >"$TMP/dur_own.yaml"
rm -rf -- "$OUT"
"$EXE" run "$MODEL" --scenario "$TMP/dur_own.yaml" --dt 0.5 --quiet \
  --output "$OUT" >/dev/null 2>"$TMP/stderr"
rc=$?
err=$(<"$TMP/stderr")
if [ $rc -eq 2 ] && [[ $err == *"option --dt: 0.5 s is longer than the scenario's duration ($TMP/dur_own.yaml:2: 0.1 s)"* ]]; then
  ok "--dt > scenario duration: $err"
else
  bad "--dt > scenario duration: exit $rc; stderr: $err"
fi
# the scenario's duration too long for the steps of --dt
printf 'duration: 1.0e12\n' >"$TMP/dur_long.yaml"
expect "scenario duration: more than 1e9 steps" "$TMP/dur_long.yaml" 1 \
  "duration = 1e+12 s gives more than 1e9 steps of 0.0001 s (--dt)" \
  --dt 1e-4
sc_done
