#!/usr/bin/env bash
# ROS's check_urdf (liburdfdom-tools) accepts every vehicles/*.urdf and
# tests/urdf/good/*.urdf: the sidcar: elements keep files valid URDF.
# check_urdf runs under `timeout 10` (urdfdom loops for ever on some bad
# trees).
#
# usage: check_urdf.sh SOURCE_DIR   (exit 77: no check_urdf, skipped)
set -u
if [ $# -ne 1 ]; then
  echo "usage: $0 SOURCE_DIR" >&2
  exit 2
fi
SRC=$1
if ! command -v check_urdf >/dev/null 2>&1; then
  echo "skip: check_urdf is not installed (package liburdfdom-tools)"
  exit 77
fi
passed=0
failed=0
shopt -s nullglob
files=("$SRC"/vehicles/*.urdf "$SRC"/tests/urdf/good/*.urdf)
for f in "${files[@]}"; do
  out=$(timeout 10 check_urdf "$f" 2>&1)
  rc=$?
  if [ $rc -eq 0 ]; then
    echo "ok   check_urdf ${f#"$SRC"/}"
    passed=$((passed + 1))
  else
    echo "FAIL check_urdf ${f#"$SRC"/}: exit $rc: $(echo "$out" | head -c 300)"
    failed=$((failed + 1))
  fi
done
echo "$passed passed, $failed failed (${#files[@]} files)"
[ ${#files[@]} -gt 0 ] && [ $failed -eq 0 ]
