# engine_stop: vehicles/powertrain.urdf started as in engine_start.yaml,
# idling from about 1 s; at 1.5 s fuel and ignition are cut and the engine
# runs down through the mounts' rigid-body resonances (the run-down shake)
# to a stop against its compression and friction.
duration: 3.5
dt: 1.0e-4
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1], [1.5, 0]]}
  throttle: [[0, 0]]
