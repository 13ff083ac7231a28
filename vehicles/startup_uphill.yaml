# startup_uphill: vehicles/global_car.urdf on a 15 % climb (8.53 deg): a
# hill start in 1st. Engine start and idle as in startup_flat.yaml, held
# on the brakes; clutch down, 1st at 2.6 s, throttle 0.4 (with the idle
# governor on, the engine gives up to about 70 N m at 800 rpm); the pedal
# comes up to the bite (0.20-0.28 of 228 N m = 46-64 N m: the climb needs
#   m g sin(a) rho / (i1 i_f) = 1266 9.81 0.1483 0.282 / 14.03 = 37 N m
# plus rolling resistance) and the brakes come off once the clutch holds
# the car (3.35-3.45 s). The idle governor keeps 800 rpm all the way: the
# car creeps up the hill at idle speed in 1st (about 1.7 m/s) after the
# lock-up, a quasi-static phase (5.5-7.5 s) in which the mounts carry the
# engine torque times i1 i_f = 14.03.
duration: 8.0
dt: 1.0e-4
slope: 15
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  throttle: [[0, 0], [2.8, 0], [3.0, 0.4]]
  clutch.clutch: [[0, 1], [1.8, 1], [2.0, 0], [3.0, 0], [3.3, 0.20],
                  [4.3, 0.28], [4.8, 0.28], [5.2, 1]]
  gear: {interp: step, points: [[0, 0], [2.6, 1]]}
  brake: [[0, 1], [3.35, 1], [3.45, 0]]
