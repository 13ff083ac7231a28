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

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$build/scenario-fuzz"
rm -f crash-* leak-* timeout-* oom-* slow-unit-*
status=0
# 1) every seed once
"$fuzzer" -runs=0 "$work/seeds" >"$work/seeds.log" 2>&1 || status=$?
tail -n 2 "$work/seeds.log"
# 2) fuzz for a bounded time
if [ $status -eq 0 ]; then
  "$fuzzer" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -dict="$src/tests/scenario/fuzz.dict" -print_final_stats=1 \
    "$work/new" "$work/seeds" >"$work/fuzz.log" 2>&1 || status=$?
  grep -E '^(Done|stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb))' \
    "$work/fuzz.log" || true
fi
if [ $status -ne 0 ]; then
  for log in "$work/seeds.log" "$work/fuzz.log"; do
    # (a log without a match must not end the script under set -e)
    if [ -f "$log" ]; then
      grep -A 30 -E '^==[0-9]+==|runtime error|SUMMARY' "$log" |
        head -n 60 >&2 || true
    fi
  done
  echo "fuzz.sh: FAILED (exit $status); inputs in $build/scenario-fuzz/:" >&2
  ls "$build/scenario-fuzz" >&2
  exit 1
fi
echo "fuzz.sh: ok ($secs s; $(ls "$work/new" | wc -l) new corpus inputs)"
