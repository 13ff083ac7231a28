#!/usr/bin/env bash
# sidcar run --save-state / --initial-state (issues 13, 17): a run from a
# saved settled state is byte-identical to the run that settled itself
# (channels.csv, and summary.json but for its measured fields and the
# command line), on the mount rig with --set, the powertrain's engine start
# and the global car; the state file is itself deterministic; a state made
# from another model, other overrides or options, and a truncated, random,
# corrupt or foreign file are refused: exit 2 naming --initial-state and
# what differs, no output folder made.
# Usage: state.sh SIDCAR_EXE SOURCE_DIR WORKDIR [car|no-car]
# (no-car: without the global car, for the sanitizers' round)
set -u
exe=$1 src=$2 work=$3 car=${4:-car}
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$work"
veh="$src/vehicles"
rig="$veh/mount_rig.urdf"
shake=(--shake-freq 12 --shake-amp 5e-4 --duration 0.3)
sets=(--set mount_engine.z.k=2.4e5 --set link:block.mass=120)

# summary.json without what differs by construction: the measured fields
# (wall times, host) and the command line.
physics() {
  python3 - "$1" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d.pop("measured", None)
d.pop("options", None)
print(json.dumps(d, sort_keys=True))
PY
}

# same NAME ARGS...: run A settles and saves, run B starts from the state.
same() {
  local name=$1
  shift
  "$exe" run "$@" --quiet --output "$work/$name.A" \
    --save-state "$work/$name.state" > /dev/null 2> "$work/$name.A.err"
  local rca=$?
  "$exe" run "$@" --quiet --output "$work/$name.B" \
    --initial-state "$work/$name.state" > /dev/null 2> "$work/$name.B.err"
  local rcb=$?
  if [[ $rca -eq 0 && $rcb -eq 0 ]] &&
     cmp -s "$work/$name.A/channels.csv" "$work/$name.B/channels.csv" &&
     [[ "$(physics "$work/$name.A/summary.json")" == \
        "$(physics "$work/$name.B/summary.json")" ]]; then
    ok "$name: from the saved state = settled itself (channels.csv, summary.json)"
  else
    bad "$name: rc $rca/$rcb $(cat "$work/$name.A.err" "$work/$name.B.err")"
  fi
}

same rig "$rig" "${shake[@]}" "${sets[@]}"
grep -q '"done": true' "$work/rig.B/summary.json" \
  && ok "rig: summary.json of the loaded run: settled, the settle's figures" \
  || bad "rig: the loaded run's settle facts"
same powertrain "$veh/powertrain.urdf" --scenario "$veh/engine_start.yaml" \
  --duration 0.5
if [[ $car == car ]]; then
  same global_car "$veh/global_car.urdf" --scenario "$veh/startup_flat.yaml" \
    --duration 0.1 --record-every 20
  # On a grade: quaternions that ODE's normalisation would move by an ulp.
  same global_car_downhill "$veh/global_car.urdf" \
    --scenario "$veh/startup_downhill.yaml" --duration 0.05 --record-every 20
fi
# ODE contacts (three boxes on a 10 % slope) and an external torque due
# at t = 0 (it acts through the settle and the first step).
same boxes "$src/tests/cli/state_boxes.urdf" --slope 10 --dt 5e-4 \
  --duration 0.5 --torque-link b --torque-mean 3 --torque-axis 0,0,1
# ODE's QuickStep reorders its constraints with ODE's random numbers.
same boxes_quickstep "$src/tests/cli/state_boxes.urdf" --slope 10 \
  --dt 5e-4 --duration 0.5 --torque-link b --torque-mean 3 \
  --torque-axis 0,0,1 --stepper quickstep
# A state of an unsettled start (--no-settle) serves the same way, and
# the loaded run's summary says it did not settle.
"$exe" run "$rig" "${shake[@]}" --no-settle --quiet --output "$work/nos.A" \
  --save-state "$work/nos.state" > /dev/null 2>&1
"$exe" run "$rig" "${shake[@]}" --quiet --output "$work/nos.B" \
  --initial-state "$work/nos.state" > /dev/null 2>&1
cmp -s "$work/nos.A/channels.csv" "$work/nos.B/channels.csv" &&
  [[ "$(physics "$work/nos.A/summary.json")" == \
     "$(physics "$work/nos.B/summary.json")" ]] &&
  grep -q '"done": false' "$work/nos.B/summary.json" \
  && ok "a --no-settle state: the same run, not settled" \
  || bad "a --no-settle state"

# The state file is an output: the same run writes the same bytes.
"$exe" run "$rig" "${shake[@]}" "${sets[@]}" --output "$work/again" \
  --save-state "$work/again.state" > /dev/null 2>&1
cmp -s "$work/rig.state" "$work/again.state" \
  && ok "the state file is byte-identical between runs" \
  || bad "the state file differs between runs"

# A run from a state saves that state again, byte for byte.
"$exe" run "$rig" "${shake[@]}" "${sets[@]}" --quiet --output "$work/resave" \
  --initial-state "$work/rig.state" --save-state "$work/resaved.state" \
  > /dev/null 2>&1
cmp -s "$work/rig.state" "$work/resaved.state" \
  && ok "a loaded state saved again is the same file" \
  || bad "a loaded state saved again differs"

# refused WHY ARGS...: exit 2, the message names --initial-state and WHY,
# and the output folder is not made.
refused() {
  local why=$1
  shift
  local out="$work/refused"
  rm -rf "$out"
  "$exe" run "$@" --quiet --output "$out" > /dev/null 2> "$work/refused.err"
  local rc=$?
  if [[ $rc -eq 2 && ! -e "$out" ]] &&
     grep -q -- "--initial-state" "$work/refused.err" &&
     grep -q -- "$why" "$work/refused.err"; then
    ok "refused ($why): $(head -c 160 "$work/refused.err")"
  else
    bad "not refused as '$why': rc $rc, $(cat "$work/refused.err")"
  fi
}

state="$work/rig.state"
# Another model: the same file with one more comment line.
cp "$rig" "$work/other.urdf"
echo "<!-- another model -->" >> "$work/other.urdf"
refused "another model" "$work/other.urdf" "${shake[@]}" "${sets[@]}" \
  --initial-state "$state"
refused "other overrides" "$rig" "${shake[@]}" \
  --set mount_engine.z.k=2.5e5 --set link:block.mass=120 \
  --initial-state "$state"
refused "other overrides" "$rig" "${shake[@]}" --initial-state "$state"
refused "dt = " "$rig" "${shake[@]}" "${sets[@]}" --dt 5e-5 \
  --initial-state "$state"
refused "erp = " "$rig" "${shake[@]}" "${sets[@]}" --erp 0.5 \
  --initial-state "$state"
refused "quickstep" "$rig" "${shake[@]}" "${sets[@]}" --stepper quickstep \
  --initial-state "$state"
refused "ground" "$rig" "${shake[@]}" "${sets[@]}" --ground \
  --initial-state "$state"
# The powertrain's state for another start (the starter already on).
sed '/starter:/s/\[\[0, 0\]/[[0, 1]/' "$veh/engine_start.yaml" \
  > "$work/starter_on.yaml"
if ! cmp -s "$veh/engine_start.yaml" "$work/starter_on.yaml"; then
  refused "input" "$veh/powertrain.urdf" --scenario "$work/starter_on.yaml" \
    --duration 0.5 --initial-state "$work/powertrain.state"
fi
refused "exclude" "$rig" "${shake[@]}" "${sets[@]}" --no-settle \
  --initial-state "$state"
refused "cannot read" "$rig" "${shake[@]}" "${sets[@]}" \
  --initial-state "$work/no_such.state"

# Broken files: truncated at several lengths, random bytes, a wrong magic,
# one byte flipped at several places, empty.
size=$(stat -c %s "$state")
for n in 0 5 8 12 40 $((size / 2)) $((size - 9)) $((size - 1)); do
  head -c "$n" "$state" > "$work/cut.state"
  refused "truncated" "$rig" "${shake[@]}" "${sets[@]}" \
    --initial-state "$work/cut.state"
done
python3 - "$state" "$work" <<'PY'
import random, sys
data = open(sys.argv[1], "rb").read()
rnd = random.Random(13)
open(sys.argv[2] + "/random.state", "wb").write(
    bytes(rnd.randrange(256) for _ in range(len(data))))
open(sys.argv[2] + "/magic.state", "wb").write(b"X" + data[1:])
for k in range(6):
    b = bytearray(data)
    i = rnd.randrange(len(b))
    b[i] ^= 1 << rnd.randrange(8)
    open(sys.argv[2] + "/flip%d.state" % k, "wb").write(bytes(b))
PY
refused "not a sidcar state" "$rig" "${shake[@]}" "${sets[@]}" \
  --initial-state "$work/random.state"
refused "not a sidcar state" "$rig" "${shake[@]}" "${sets[@]}" \
  --initial-state "$work/magic.state"
for k in 0 1 2 3 4 5; do
  refused "corrupt" "$rig" "${shake[@]}" "${sets[@]}" \
    --initial-state "$work/flip$k.state"
done

# --save-state where no file can go: exit 2 before the settle, no folder.
rm -rf "$work/refused"
"$exe" run "$rig" "${shake[@]}" --output "$work/refused" \
  --save-state "$work" > /dev/null 2> "$work/save.err"
rc=$?
[[ $rc -eq 2 && ! -e "$work/refused" ]] && grep -q -- "--save-state" "$work/save.err" \
  && ok "--save-state onto a directory: exit 2 naming the option" \
  || bad "--save-state onto a directory: rc $rc $(cat "$work/save.err")"

sc_done
