#!/usr/bin/env bash
# Builds the benchmarks in Release into build-bench/ and runs them all.
# Each prints ratios against a baseline measured in the same run.
# Usage: tools/bench.sh [NAME]   (NAME: run only benchmarks matching it)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash tools/setup.sh
# Tests are not needed to time anything; leaving them out also keeps the
# benchmarks buildable while a test is being edited.
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null
cmake --build build-bench -j"$(nproc)" >/dev/null
echo "== benchmarks ($(uname -m), $(nproc) cores, $(date -u +%Y-%m-%d))"
for b in build-bench/bench/*_bench; do
  [[ -x $b ]] || continue
  [[ -n ${1:-} && $b != *$1* ]] && continue
  echo "== $(basename "$b")"
  "$b"
done
