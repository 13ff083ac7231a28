# The shell tests' shared harness (source it): counters, ok/bad lines, an
# empty work folder, and the closing line CTest's log and CI read.
passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }
# Starts the test from an empty folder DIR (made); exit 2 if it cannot.
sc_work_dir() { rm -rf -- "$1" && mkdir -p -- "$1" || exit 2; }
# "N passed, M failed", and the status: 0 when nothing failed.
sc_done() { echo "$passed passed, $failed failed"; [ "$failed" -eq 0 ]; }
