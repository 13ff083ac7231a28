# startup_shuffle: vehicles/global_car.urdf on a flat road, a quick clutch
# engagement that rings the driveline's shuffle (issue 14 item 3;
# tests/sim/global_car_test.py). Its inputs at t = 0 are startup_flat's, so
# it starts from that run's saved settle (--initial-state).
#   0.1-0.8 s starter, 0.3 s fuel: the engine starts and idles as in
#     startup_flat; 0.9-1.0 s clutch pedal down (the disc spins down on the
#     gearbox drag), 1st gear at 1.3 s.
#   1.2 s the driver takes over from the idle governor: throttle 0.35 by
#     1.3 s, the free engine runs up to about 2200 rpm by 1.6 s; brakes off
#     1.55-1.6 s.
#   1.6-1.65 s the pedal comes up to 0.35 of the clutch's 228 N m (80 N m:
#     the front tires pull 2.8 m/s^2 at 3.3 % slip, below their peak); the
#     car gathers speed while the engine is pulled down, and the clutch
#     locks near 1100 rpm (about 2.5 s). There the transmitted torque drops
#     from the clutch's 80 N m to what the engine gives the car: a step
#     that rings the shuffle, the engine and the car swinging against each
#     other on the driveline's springs, fixed throttle, no governor.
duration: 3.9
dt: 1.0e-4
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  governor: {interp: step, points: [[0, 1], [1.2, 0]]}
  fuel_cmd: [[0, 1]]
  throttle: [[0, 0], [1.2, 0], [1.3, 0.35]]
  clutch.clutch: [[0, 1], [0.9, 1], [1.0, 0], [1.6, 0], [1.65, 0.35]]
  gear: {interp: step, points: [[0, 0], [1.3, 1]]}
  brake: [[0, 1], [1.55, 1], [1.6, 0]]
