# 1st gear with 1 N m on the input shaft, neutral from 0.1 s, 2nd from
# 0.2 s (tests/sim/gearbox_rig.urdf; docs/scenarios.md).
duration: 0.3
dt: 1.0e-4
inputs:
  gear: {interp: step, points: [[0, 1], [0.1, 0], [0.2, 2]]}
  torque.in.z: [[0, 1]]
