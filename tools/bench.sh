#!/usr/bin/env bash
# Builds the benchmarks in Release into build-bench/ and runs them.
# Usage: tools/bench.sh [steps [repeats]]   (arguments go to each benchmark;
# a tiny step count, e.g. `tools/bench.sh 100 1`, is a quick smoke run)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
# Tests are not needed to time anything; leaving them out also keeps the
# benchmark buildable while a test is being edited.
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null
cmake --build build-bench -j2 --target sid_channel_bench >/dev/null
echo "== sid_channel_bench ($(uname -m), $(nproc) cores, $(date -u +%Y-%m-%d))"
build-bench/bench/sid_channel_bench "$@"
