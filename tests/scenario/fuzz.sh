#!/usr/bin/env bash
# Fuzzes the scenario (YAML) parser with libFuzzer under AddressSanitizer
# and UndefinedBehaviorSanitizer: configures and builds the clang build
# tests/urdf/fuzz.sh uses (build-fuzz/), runs every seed once (the bad
# scenario corpus, vehicles/*.yaml, tests/**/*.yaml: none may crash, leak
# or hang), then fuzzes for SECONDS (default 60) seeded by them. New inputs
# go to a temporary corpus, never into the source tree; a crash leaves its
# input in build-fuzz/scenario-fuzz/ and fails.
#
# usage: tests/scenario/fuzz.sh [SECONDS]
# env:   SIDCAR_SHARED_DIR (default ../shared), SIDCAR_FUZZ_BUILD (build dir)
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
secs=${1:-60}
build=${SIDCAR_FUZZ_BUILD:-$src/build-fuzz}
shared=${SIDCAR_SHARED_DIR:-$src/../shared}
jobs=$(nproc 2>/dev/null || echo 2)
for tool in clang clang++ cmake; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: needs $tool" >&2; exit 2; }
done

mkdir -p "$build"
cmake -S "$src" -B "$build" -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSIDCAR_FUZZ=ON -DSIDCAR_SANITIZE=ON -DSIDCAR_FUZZ_TEST=OFF \
  -DSIDCAR_SHARED_DIR="$shared" >"$build/fuzz-configure.log" 2>&1 ||
  { cat "$build/fuzz-configure.log" >&2; exit 2; }
cmake --build "$build" --target fuzz_scenario -j"$jobs" \
  >"$build/fuzz-scenario-build.log" 2>&1 ||
  { tail -n 40 "$build/fuzz-scenario-build.log" >&2; exit 2; }
fuzzer=$build/tests/scenario/fuzz_scenario

work=$(mktemp -d "${TMPDIR:-/tmp}/sidcar-fuzz-scenario-XXXXXX")
trap 'rm -rf -- "$work"' EXIT
mkdir -p "$work/seeds" "$work/new" "$build/scenario-fuzz"
n=0
while IFS= read -r f; do
  cp -- "$f" "$work/seeds/seed_$n.yaml"
  n=$((n + 1))
done < <(find "$src/tests" "$src/vehicles" -name '*.yaml' | sort)
echo "fuzz.sh: $n seed files"

. "$src/tests/fuzz_lib.sh"
sc_fuzz_run "$fuzzer" "$build/scenario-fuzz" "$work" "$src/tests/scenario/fuzz.dict" "$secs"
