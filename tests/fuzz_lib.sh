# What tests/urdf/fuzz.sh and tests/scenario/fuzz.sh share (source it):
# the clang build with ASan + UBSan + libFuzzer, and the run: every seed
# once (none may crash, leak or hang), then fuzzing for a bounded time; a
# failure prints the sanitizer's report and leaves the input in OUT.

# sc_fuzz_build SRC BUILD SHARED TARGET: configures BUILD as the fuzz build
# and builds TARGET (exit 2 with the log's tail if either fails).
sc_fuzz_build() {
  local src=$1 build=$2 shared=$3 target=$4 jobs tool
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
  cmake --build "$build" --target "$target" -j"$jobs" \
    >"$build/fuzz-$target-build.log" 2>&1 ||
    { tail -n 40 "$build/fuzz-$target-build.log" >&2; exit 2; }
}

#
# sc_fuzz_run FUZZER OUT WORK DICT SECONDS
#   OUT   folder kept for crash inputs (emptied of old ones first)
#   WORK  temporary folder with seeds/ (filled) and new/ (the new corpus)
sc_fuzz_run() {
  local fuzzer=$1 out=$2 work=$3 dict=$4 secs=$5
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  cd "$out"
  rm -f crash-* leak-* timeout-* oom-* slow-unit-*
  local status=0
  # 1) every seed once
  "$fuzzer" -runs=0 "$work/seeds" >"$work/seeds.log" 2>&1 || status=$?
  tail -n 2 "$work/seeds.log"
  # 2) fuzz for a bounded time
  if [ $status -eq 0 ]; then
    "$fuzzer" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -dict="$dict" -print_final_stats=1 \
      "$work/new" "$work/seeds" >"$work/fuzz.log" 2>&1 || status=$?
    grep -E '^(Done|stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb))' \
      "$work/fuzz.log" || true
  fi
  if [ $status -ne 0 ]; then
    local log
    for log in "$work/seeds.log" "$work/fuzz.log"; do
      # (a log without a match must not end the script under set -e)
      if [ -f "$log" ]; then
        grep -A 30 -E '^==[0-9]+==|runtime error|SUMMARY' "$log" |
          head -n 60 >&2 || true
      fi
    done
    echo "fuzz.sh: FAILED (exit $status); inputs in $out/:" >&2
    ls "$out" >&2
    exit 1
  fi
  echo "fuzz.sh: ok ($secs s; $(ls "$work/new" | wc -l) new corpus inputs)"
}
