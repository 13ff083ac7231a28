#!/usr/bin/env bash
# The README's second command: installs what is missing, builds with
# warnings fatal, runs every test; then again under AddressSanitizer +
# UndefinedBehaviorSanitizer (without the global car's full acceptance);
# then fuzzes the URDF loader and the scenario parser. Idempotent.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh
jobs=$(nproc)

# The global car's full acceptance (global_car_test, minutes) runs in this
# round only; the sanitizer round runs its one-second smoke
# (global_car_smoke, in both rounds) instead.
cmake -S . -B build -DSIDCAR_WERROR=ON -DSIDCAR_FULL_ACCEPTANCE=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

cmake -S . -B build-asan -DSIDCAR_WERROR=ON -DSIDCAR_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=Debug -DSIDCAR_FULL_ACCEPTANCE=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

# The URDF loader under libFuzzer (clang, ASan + UBSan) for a bounded time,
# seeded with the bad, good and zoo corpora (tests/urdf/fuzz.sh).
bash tests/urdf/fuzz.sh "${SIDCAR_FUZZ_SECONDS:-60}"

# The scenario (YAML) parser likewise, 30 s, seeded with the bad scenario
# corpus and every scenario in the tree (tests/scenario/fuzz.sh).
bash tests/scenario/fuzz.sh "${SIDCAR_SCENARIO_FUZZ_SECONDS:-30}"
