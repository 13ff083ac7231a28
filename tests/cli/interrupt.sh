#!/usr/bin/env bash
# SIGINT and SIGTERM during `sidcar run` (issue 15 item 3): the run stops
# after the current step; what was recorded is written whole and parseable
# with status "interrupted" (exit 130 / 143); interrupted before its first
# row, nothing of it is left and an earlier result in the folder is
# removed (it must not look like this run's); never a temporary file.
# Usage: interrupt.sh SIDCAR_EXE SOURCE_DIR WORKDIR
set -u
exe=$1 src=$2 work=$3
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$work"
rig="$src/vehicles/mount_rig.urdf"

# The result in DIR is complete: the CSV parses, every row whole and
# finite, as many rows as summary.json says, its status is $2.
complete() {
  python3 - "$1" "$2" <<'PY'
import csv, json, math, sys
d, want = sys.argv[1], sys.argv[2]
s = json.load(open(d + "/summary.json"))
rows = list(csv.reader(open(d + "/channels.csv")))
assert s["status"] == want, s["status"]
assert len(rows) - 1 == s["rows"] >= 1, (len(rows), s["rows"])
for r in rows[1:]:
    assert len(r) == len(rows[0]) and all(math.isfinite(float(v)) for v in r)
PY
}
no_temp() { ! ls -a "$1" 2>/dev/null | grep -q '\.tmp'; }

# 1. SIGINT in the run phase (the mount rig settles in well under 1 s).
"$exe" run "$rig" --shake-freq 12 --shake-amp 5e-4 --duration 200 --quiet \
  --output "$work/int" > /dev/null 2> "$work/int.err" &
pid=$!
sleep 1.5
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 ]] && complete "$work/int" interrupted && no_temp "$work/int" \
  && grep -q "interrupted at t = .* by SIGINT (rows up to then kept" "$work/int.err" \
  && ok "SIGINT in the run: exit 130, a complete result, status interrupted" \
  || bad "SIGINT in the run: rc $rc: $(cat "$work/int.err")"

# 2. SIGTERM while the global car settles, into a folder that holds an
# earlier result: nothing of this run, and the earlier result gone.
mkdir -p "$work/term" && cp "$work/int/channels.csv" "$work/int/summary.json" "$work/term/"
# The car settles in a third of a second at its dt: at a fiftieth of it
# the settle takes some 7 s here, and the signal goes once its first
# progress line is out (a faster machine or a sanitized build alike).
"$exe" run "$src/vehicles/global_car.urdf" --scenario "$src/vehicles/startup_flat.yaml" \
  --dt 2e-6 --output "$work/term" > /dev/null 2> "$work/term.err" &
pid=$!
for _ in $(seq 600); do
  grep -q "settle: " "$work/term.err" && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
rc=$?
[[ $rc -eq 143 && ! -e $work/term/channels.csv && ! -e $work/term/summary.json ]] \
  && no_temp "$work/term" && grep -q "interrupted while settling" "$work/term.err" \
  && grep -q "nothing recorded (an earlier result in .* was removed)" "$work/term.err" \
  && ok "SIGTERM while settling: exit 143, nothing left, the old result removed" \
  || bad "SIGTERM while settling: rc $rc: $(ls "$work/term") $(cat "$work/term.err")"

# 3. Either signal at ten moments spread over a short run (loading, the
# settle, the run): whatever the moment, the folder holds a complete
# result (ok or interrupted) or nothing, and never a temporary file.
i=0
for delay in 0.01 0.03 0.06 0.1 0.2 0.3 0.45 0.6 0.8 1.0; do
  i=$((i + 1))
  sig=$([[ $((i % 2)) -eq 0 ]] && echo INT || echo TERM)
  d="$work/r$i"
  "$exe" run "$rig" --shake-freq 12 --shake-amp 5e-4 --duration 20 --quiet \
    --output "$d" > /dev/null 2> "$d.err" &
  pid=$!
  sleep "$delay"
  kill -$sig $pid 2> /dev/null
  wait $pid
  rc=$?
  if [[ $rc -eq 0 ]]; then state=ok; complete "$d" ok || state=broken
  elif [[ $rc -eq 130 || $rc -eq 143 ]]; then
    if [[ -e $d/summary.json ]]; then state=interrupted; complete "$d" interrupted || state=broken
    else state=nothing; [[ ! -e $d/channels.csv ]] || state=broken; fi
  else state="rc $rc"; fi
  if [[ $state == ok || $state == interrupted || $state == nothing ]] && no_temp "$d"; then
    ok "SIG$sig after $delay s: $state"
  else
    bad "SIG$sig after $delay s: $state: $(cat "$d.err")"
  fi
done

sc_done
