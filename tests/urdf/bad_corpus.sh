#!/usr/bin/env bash
# Every file in the bad corpus must make `sidcar check` exit 2, print
# nothing on stdout, and print on stderr a message naming FILE:LINE and
# containing the expected fragment. Each file starts with a comment:
#   <!-- bad: what is wrong
#        line: N
#        expect: a fragment of the message -->
#
# usage: bad_corpus.sh SIDCAR_EXE BAD_DIR
set -u
if [ $# -ne 2 ]; then
  echo "usage: $0 SIDCAR_EXE BAD_DIR" >&2
  exit 2
fi
EXE=$1
DIR=$2
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sidcar-bad-XXXXXX") || exit 2
trap 'rm -rf -- "$TMP"' EXIT

passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }

for f in "$DIR"/*.urdf; do
  name=$(basename "$f")
  l1= l2= l3=
  { IFS= read -r l1; IFS= read -r l2; IFS= read -r l3; } <"$f"
  line=${l2#*line: }
  expect=${l3#*expect: }
  expect=${expect% -->}
  if [[ $l2 != *"line: "* || $l3 != *"expect: "* || -z $expect ]]; then
    bad "$name: its first comment lacks 'line:' or 'expect:'"
    continue
  fi
  timeout 20 "$EXE" check "$f" >"$TMP/out" 2>"$TMP/err"
  rc=$?
  err=$(<"$TMP/err")
  why=()
  [ $rc -eq 2 ] || why+=("exit $rc, expected 2")
  [[ $err == *"$f:$line: "* ]] || why+=("stderr lacks '$f:$line: '")
  [[ $err == *"$expect"* ]] || why+=("stderr lacks '$expect'")
  [ -s "$TMP/out" ] && why+=("wrote to stdout")
  [[ -n $err && $err != *$'\n'* ]] || why+=("not one line on stderr")
  if [ ${#why[@]} -eq 0 ]; then
    ok "$name: ${err:0:160}"
  else
    IFS=';'
    bad "$name: ${why[*]}; stderr: ${err:0:400}"
    unset IFS
  fi
done
count=$((passed + failed))
[ $count -ge 30 ] || bad "only $count files in $DIR (at least 30 expected)"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
