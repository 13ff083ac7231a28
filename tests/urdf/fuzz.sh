#!/usr/bin/env bash
# Fuzzes the URDF loader with libFuzzer under AddressSanitizer and
# UndefinedBehaviorSanitizer: configures and builds a separate clang build
# (build-fuzz/), runs every seed once (the bad, good and zoo corpora: none
# may crash, leak or hang), then fuzzes for SECONDS (default 60) seeded by
# them. New inputs go to a temporary corpus, never into the source tree; a
# crash leaves its input in build-fuzz/urdf-fuzz/ and fails.
#
# usage: tests/urdf/fuzz.sh [SECONDS]
# env:   SIDCAR_SHARED_DIR (default ../shared), SIDCAR_FUZZ_BUILD (build dir)
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
secs=${1:-60}
build=${SIDCAR_FUZZ_BUILD:-$src/build-fuzz}
shared=${SIDCAR_SHARED_DIR:-$src/../shared}
. "$src/tests/fuzz_lib.sh"
sc_fuzz_build "$src" "$build" "$shared" fuzz_loader
fuzzer=$build/tests/urdf/fuzz_loader

work=$(mktemp -d "${TMPDIR:-/tmp}/sidcar-fuzz-XXXXXX")
trap 'rm -rf -- "$work"' EXIT
mkdir -p "$work/seeds" "$work/new" "$build/urdf-fuzz"
n=0
while IFS= read -r f; do
  cp -- "$f" "$work/seeds/seed_$n.urdf"
  n=$((n + 1))
done < <(find "$src/tests/urdf/bad" "$src/tests/urdf/good" \
              "$shared/urdf-zoo" -name '*.urdf' 2>/dev/null | sort)
echo "fuzz.sh: $n seed files"

sc_fuzz_run "$fuzzer" "$build/urdf-fuzz" "$work" "$src/tests/urdf/fuzz.dict" "$secs"
