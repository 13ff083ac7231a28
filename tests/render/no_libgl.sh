#!/usr/bin/env bash
# Each program that draws links libOSMesa and not libGL as well: with both
# in one process, frames come out black with no GL error (seen on this
# machine; the dispatch goes to libGL's entry points, which have no
# context). Checked with ldd, which lists the whole dependency tree.
#
# usage: no_libgl.sh EXE...
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 EXE..." >&2
  exit 2
fi
passed=0
failed=0
for exe in "$@"; do
  if ! deps=$(ldd "$exe" 2>&1); then
    echo "FAIL $exe: ldd failed: $deps"
    failed=$((failed + 1))
    continue
  fi
  if ! grep -q 'libOSMesa\.so' <<<"$deps"; then
    echo "FAIL $(basename "$exe"): libOSMesa is not linked"
    failed=$((failed + 1))
  elif grep -qE '(^|[[:space:]/])lib(GL|GLX|OpenGL)\.so' <<<"$deps"; then
    echo "FAIL $(basename "$exe"): links libGL as well:"
    grep -E 'lib(GL|GLX|OpenGL)\.so' <<<"$deps"
    failed=$((failed + 1))
  else
    echo "ok   $(basename "$exe"): libOSMesa, no libGL"
    passed=$((passed + 1))
  fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
