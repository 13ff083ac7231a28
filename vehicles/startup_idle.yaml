# startup_idle: vehicles/global_car.urdf parked (neutral, clutch pedal up,
# brakes on): the engine started as in startup_flat.yaml (0.1 s starter,
# 0.3 s fuel and ignition, the idle governor to 800 rpm, the starter out
# at 0.8 s), then 12.5 s of idle. tests/sim/global_car_test.py's idle golden
# (mount forces over 80 whole cycles of crank angle from 1 s: 12 s at 800 rpm).
duration: 13.5
dt: 1.0e-4
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  governor: [[0, 1]]
  fuel_cmd: [[0, 1]]
  throttle: [[0, 0]]
  clutch.clutch: [[0, 1]]
  gear: {interp: step, points: [[0, 0]]}
  brake: [[0, 1]]
