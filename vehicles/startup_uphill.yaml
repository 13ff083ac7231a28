# startup_uphill: vehicles/global_car.urdf on a 15 % climb (8.53 deg): a
# hill start in 1st. Engine start and idle as in startup_flat.yaml, held
# on the brakes; clutch down, 1st, throttle 0.2; the pedal comes up to the
# bite (0.20-0.26 of 228 N m = 46-59 N m: the climb needs
#   m g sin(a) r / (i1 i_f) = 1267 9.81 0.1483 0.30 / 14.03 = 39 N m
# plus rolling resistance) and the brakes come off once the clutch holds
# the car (2.95-3.05 s). The idle governor keeps 800 rpm all the way: the
# car creeps up the hill at idle speed in 1st (1.7 m/s), a quasi-static
# phase in which the mounts carry the engine torque times 14.03.
duration: 8.0
dt: 1.0e-4
slope: 15
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  throttle: [[0, 0], [2.4, 0], [2.6, 0.2]]
  clutch.clutch: [[0, 1], [1.8, 1], [2.0, 0], [2.6, 0], [2.9, 0.20],
                  [4.0, 0.26], [4.6, 1]]
  gear: {interp: step, points: [[0, 0], [2.2, 1]]}
  brake: [[0, 1], [2.95, 1], [3.05, 0]]
