# brake_stop: vehicles/global_car.urdf from 50 km/h to a stop, without the
# drive-up: the run starts rolling (initial_speed, sc_sim_roll: wheels
# rolling, the driveline and the crank turning in 2nd at the matching
# 3700 rpm).
#   Parked while it settles (brakes on), the brakes released at the first
#     step; fuel on with the idle governor: the engine fires at once and
#     the car coasts on the overrun, throttle closed.
#   0.5-0.8 s the brake pedal to half its travel (0.5 of each brake's
#     torque_max: 2200 N m in all, about 6 m/s^2).
#   1.0-1.2 s the clutch pedal down, neutral at 1.2 s: the engine falls to
#     idle while the car brakes to a stop near 2.9 s and pitches back on
#     its suspension.
initial_speed: 13.9
duration: 4.0
dt: 1.0e-4
inputs:
  fuel: {interp: step, points: [[0, 1]]}
  throttle: [[0, 0]]
  gear: {interp: step, points: [[0, 2], [1.2, 0]]}
  clutch.clutch: [[0, 1], [1.0, 1], [1.2, 0]]
  brake: [[0, 1], [1.0e-4, 0], [0.5, 0], [0.8, 0.5]]
