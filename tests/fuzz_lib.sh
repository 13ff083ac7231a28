# The libFuzzer run shared by tests/urdf/fuzz.sh and tests/scenario/fuzz.sh
# (source it): every seed once (none may crash, leak or hang), then fuzzing
# for a bounded time; a failure prints the sanitizer's report and leaves
# the input in OUT.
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
