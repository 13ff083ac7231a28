#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs
# the main job into out/: the whole-car startup of the global car model
# (crank, fire, idle, pull away in 1st, change to 2nd) with animation
# frames and plots; then the engine start of the powertrain alone on its
# SID mounts, the mount rig through a drive-torque step, and the virtual
# test rig on the paper's appendix example (20, 40 and 60 Hz).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh
cmake -S . -B build
cmake --build build -j"$(nproc)"
mkdir -p out
echo "== car startup on a flat road: out/startup_flat/ (frames in out/startup_flat/frames)"
./build/sidcar run vehicles/global_car.urdf --scenario vehicles/startup_flat.yaml \
  --record-every 20 --output out/startup_flat --frames out/startup_flat/frames \
  --follow body --arrows
bash tools/plot_car.sh out/startup_flat
echo "== engine start on the mounts: out/engine_start/"
./build/sidcar run vehicles/powertrain.urdf --scenario vehicles/engine_start.yaml \
  --output out/engine_start
bash tools/plot_engine.sh out/engine_start
# The appendix's element: k1 = (2 pi 2 Hz)^2 * 400 kg, tg(phi) = 0.4,
# omega_1 = 0.2 1/s, omega_2 = 1e-4 1/s, stop 2e6 (x - 0.03)^2 N.
for hz in 20 40 60; do
  echo "== rig at $hz Hz: out/rig_${hz}hz.csv, out/rig_${hz}hz.png"
  ./build/sidcar rig --freq "$hz" --amp 0.1 --ramp 0.5 --duration 1 \
    --rate 4096 --k 63165.468166971892 --loss 0.4 --omega1 0.2 \
    --omega2 1e-4 --stop-gap 0.03 --stop-coef 2e6 --scheme paper \
    --output "out/rig_${hz}hz.csv" --plot "out/rig_${hz}hz.png" --summary
done

echo "== mount rig, drive-torque step: out/mount_rig/"
./build/sidcar run vehicles/mount_rig.urdf \
  --scenario vehicles/mount_rig_torque_step.yaml --output out/mount_rig
