#!/usr/bin/env bash
# The scenario input offset.<sidcar:sid> through `sidcar run`: the mass of
# sid_offset.urdf ends at offset - m g / k, and the damper's columns are
# recorded. Usage: offset_cli.sh SIDCAR_EXE SOURCE_DIR WORKDIR
set -u
exe=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$exe" run "$src/tests/sim/sid_offset.urdf" \
  --scenario "$src/tests/sim/sid_offset.yaml" --output "$work/a" \
  > "$work/out" 2> "$work/err" || { cat "$work/err"; exit 1; }
python3 - "$work/a/channels.csv" <<'PY' || exit 1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
z = float(rows[-1]["mass.com_z[m]"])
want = 0.01 - 9.81 / 1e4
print(f"end z {z:.7f} m, offset - m g / k {want:.7f} m")
assert abs(z - want) < 2e-6, "the mass does not follow the offset"
assert "shock.rate[m/s]" in rows[0] and "shock.force[N]" in rows[0]
for r in rows:  # a damper only dissipates
    assert float(r["shock.force[N]"]) * float(r["shock.rate[m/s]"]) >= 0
PY
printf 'inputs:\n  offset.nope: [[0, 0]]\n' > "$work/bad.yaml"
"$exe" run "$src/tests/sim/sid_offset.urdf" --scenario "$work/bad.yaml" \
  --output "$work/b" > /dev/null 2> "$work/err2"
rc=$?
[[ $rc -eq 2 ]] && grep -q "bad.yaml:2: input .offset.nope. does not match this model (it takes offset.column," "$work/err2" \
  || { echo "unknown offset input: exit $rc: $(cat "$work/err2")"; exit 1; }
echo "ok"
