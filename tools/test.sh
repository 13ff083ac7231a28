#!/usr/bin/env bash
# The README's second command: installs what is missing, builds with
# warnings fatal, runs every test; then again under AddressSanitizer +
# UndefinedBehaviorSanitizer. Idempotent.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh
jobs=$(nproc)

cmake -S . -B build -DSIDCAR_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

cmake -S . -B build-asan -DSIDCAR_WERROR=ON -DSIDCAR_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=Debug
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

# The URDF loader under libFuzzer (clang, ASan + UBSan) for a bounded time,
# seeded with the bad, good and zoo corpora (tests/urdf/fuzz.sh).
bash tests/urdf/fuzz.sh "${SIDCAR_FUZZ_SECONDS:-60}"
