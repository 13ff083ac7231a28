# idle_load: vehicles/powertrain.urdf started as in engine_start.yaml, then
# a dynamometer on the flywheel takes 20 N m from 1.2 s (ramped over
# 0.2 s); the idle governor holds 800 rpm with more fuel, and the mounts
# carry the mean torque reaction (about 20 N m about the crank axis).
duration: 3.0
dt: 1.0e-4
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  throttle: [[0, 0]]
  dyno: [[0, 0], [1.2, 0], [1.4, 20]]
