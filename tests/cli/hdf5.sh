#!/usr/bin/env bash
# `sidcar run --format hdf5` (issue 16, issue 13): channels.h5 read back
# with h5py equals the CSV of the same run within the CSV's rounding, its
# time and summary attributes exactly; byte-identical between runs;
# --channels applies; and the CSV's guarantees hold: a bad --format is exit
# 2 naming it, an interrupted run keeps a complete, closed file (status
# interrupted), interrupted in the settle nothing (an earlier result of
# either format removed), a diverged run keeps its rows, a special file
# where channels.h5 goes is refused, never a temporary file.
# Usage: hdf5.sh SIDCAR_EXE SOURCE_DIR WORKDIR PYTHON3 (the system's, with
# python3-h5py)
set -u
exe=$1 src=$2 work=$3 py=$4
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$work"
check="$(dirname "${BASH_SOURCE[0]}")/hdf5_check.py"
rig="$src/vehicles/mount_rig.urdf"
shake=(--shake-freq 12 --shake-amp 5e-4 --quiet)
no_temp() { ! find "$1" -name '*.tmp*' 2>/dev/null | grep -q .; }

# 1. The same run in both formats.
"$exe" run "$rig" "${shake[@]}" --duration 0.3 --output "$work/csv" > /dev/null \
  && "$exe" run "$rig" "${shake[@]}" --duration 0.3 --format hdf5 \
     --output "$work/h5" > "$work/h5.out" \
  && grep -q "$work/h5/channels.h5" "$work/h5.out" \
  && [[ ! -e $work/h5/channels.csv ]] \
  && out=$("$py" "$check" compare "$work/csv" "$work/h5" 2>&1) \
  && ok "hdf5 against csv: $out" || bad "hdf5 against csv: $out"

# 2. Byte-identical: the same command (the same --output name) twice.
mkdir -p "$work/d1" "$work/d2"
for d in d1 d2; do
  (cd "$work/$d" && "$exe" run "$rig" "${shake[@]}" --duration 0.1 \
     --format hdf5 --output o > /dev/null)
done
cmp "$work/d1/o/channels.h5" "$work/d2/o/channels.h5" \
  && ok "two runs: byte-identical channels.h5" \
  || bad "two runs: channels.h5 differ"

# 3. --channels selects the datasets.
sel='mount_*.z_force[N],block.com_z[m]'
"$exe" run "$rig" "${shake[@]}" --duration 0.05 --format hdf5 \
  --channels "$sel" --output "$work/sel" > /dev/null \
  && out=$("$py" "$check" names "$work/sel" \
     'mount_engine.z_force[N],mount_gearbox.z_force[N],mount_torque_rod.z_force[N],block.com_z[m]' 2>&1) \
  && ok "--channels: $out" || bad "--channels: $out"

# 4. A bad --format: exit 2 naming the option, nothing made.
"$exe" run "$rig" --duration 0.01 --format xml --output "$work/xml" \
  > /dev/null 2> "$work/xml.err"
rc=$?
[[ $rc -eq 2 && ! -e $work/xml ]] \
  && grep -q "option --format: 'xml' is not one of csv, hdf5" "$work/xml.err" \
  && ok "--format xml: exit 2, $(cat "$work/xml.err")" \
  || bad "--format xml: rc $rc, $(cat "$work/xml.err")"

# 5. SIGINT in the run: a complete, closed file, status interrupted, its
# datasets made for the whole run's rows (1 + 1e6 steps / 10) and cut to
# those recorded. The signal once the settle's last progress line is out
# (a sanitized build settles slower), and a few rows later.
"$exe" run "$rig" --shake-freq 12 --shake-amp 5e-4 --duration 100 \
  --format hdf5 --output "$work/int" > /dev/null 2> "$work/int.err" &
pid=$!
for _ in $(seq 300); do
  grep -q "settle: .*, done" "$work/int.err" && break
  sleep 0.1
done
sleep 0.3
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 ]] && no_temp "$work/int" \
  && grep -q "rows up to then kept in $work/int/channels.h5" "$work/int.err" \
  && out=$("$py" "$check" complete "$work/int" interrupted 100001 2>&1) \
  && ok "SIGINT in the run: exit 130, $out" \
  || bad "SIGINT in the run: rc $rc: ${out:-} $(cat "$work/int.err")"

# 6. SIGTERM while the global car settles, into a folder holding an earlier
# result of both formats: nothing of this run, the earlier files gone.
mkdir -p "$work/term"
cp "$work/h5/channels.h5" "$work/csv/channels.csv" "$work/h5/summary.json" \
  "$work/term/"
# (At a fiftieth of the car's dt the settle takes some 7 s here; the
# signal goes once its first progress line is out.)
"$exe" run "$src/vehicles/global_car.urdf" --scenario \
  "$src/vehicles/startup_flat.yaml" --format hdf5 --dt 2e-6 \
  --output "$work/term" > /dev/null 2> "$work/term.err" &
pid=$!
for _ in $(seq 600); do
  grep -q "settle: " "$work/term.err" && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
rc=$?
[[ $rc -eq 143 && -z $(ls -A "$work/term") ]] \
  && grep -q "nothing recorded" "$work/term.err" \
  && ok "SIGTERM while settling: exit 143, nothing left, old results removed" \
  || bad "SIGTERM while settling: rc $rc: $(ls "$work/term") $(cat "$work/term.err")"

# 7. A diverged run keeps its rows (tests/cli/faults.sh's torque ramp),
# its datasets cut from the 0.5 s run's 501 planned.
printf 'duration: 0.5\ninputs:\n  torque.block.y:\n    points: [[0.0, 0.0], [0.2, 1e308]]\n' \
  > "$work/ramp.yaml"
"$exe" run "$rig" --scenario "$work/ramp.yaml" --format hdf5 --quiet \
  --output "$work/div" > /dev/null 2> "$work/div.err"
rc=$?
[[ $rc -eq 1 ]] && no_temp "$work/div" \
  && grep -q "rows up to then kept in $work/div/channels.h5" "$work/div.err" \
  && out=$("$py" "$check" complete "$work/div" diverged 501 2>&1) \
  && ok "diverged: exit 1, $out" \
  || bad "diverged: rc $rc: ${out:-} $(cat "$work/div.err")"

# 8. channels.h5 a FIFO: refused before the settle, the FIFO kept.
mkdir -p "$work/fifo" && mkfifo "$work/fifo/channels.h5"
timeout 60 "$exe" run "$rig" --duration 0.01 --format hdf5 \
  --output "$work/fifo" > /dev/null 2> "$work/fifo.err"
rc=$?
[[ $rc -eq 2 && -p $work/fifo/channels.h5 && ! -e $work/fifo/summary.json ]] \
  && grep -q "option --output: '.*channels.h5' is a FIFO" "$work/fifo.err" \
  && ok "channels.h5 a FIFO: exit 2, $(cat "$work/fifo.err")" \
  || bad "channels.h5 a FIFO: rc $rc: $(cat "$work/fifo.err")"

# 9. A run in one format removes the other's file of an earlier run.
cp "$work/csv/channels.csv" "$work/h5/"
"$exe" run "$rig" "${shake[@]}" --duration 0.01 --format hdf5 \
  --output "$work/h5" > /dev/null
[[ ! -e $work/h5/channels.csv && -s $work/h5/channels.h5 ]] \
  && "$exe" run "$rig" "${shake[@]}" --duration 0.01 --output "$work/h5" \
     > /dev/null && [[ ! -e $work/h5/channels.h5 && -s $work/h5/channels.csv ]] \
  && ok "one format's run removes the other's earlier file" \
  || bad "earlier file of the other format: $(ls "$work/h5")"

sc_done
