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
. "$src/tests/fuzz_lib.sh"
sc_fuzz_build "$src" "$build" "$shared" fuzz_scenario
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

sc_fuzz_run "$fuzzer" "$build/scenario-fuzz" "$work" "$src/tests/scenario/fuzz.dict" "$secs"
