# startup_flat: vehicles/global_car.urdf on a flat road: start the engine,
# idle, pull away in 1st, change to 2nd.
#   0.1 s starter in, 0.3 s fuel and ignition; the idle governor runs the
#     engine up to 800 rpm, the starter is out at 0.8 s. Parked: in
#     neutral, clutch pedal up, brakes on.
#   1.8-2.0 s clutch pedal down; 2.2 s 1st gear; 2.4 s a little throttle
#     (0.15), brakes off at 2.5-2.7 s.
#   2.6-3.8 s the pedal comes up slowly to the bite (engagement 0.12-0.20
#     of the 228 N m capacity: 27-46 N m, what the engine gives at 800 rpm
#     and this throttle); the car gathers speed while the clutch slips,
#     it locks up near idle speed, then the pedal is fully up by 4.3 s.
#   4.6 s the driver takes over from the idle governor (fuel on, throttle
#     0.3 by 5.0 s): a tip-in, the car runs up in 1st.
#   7.0 s change to 2nd: throttle closed and pedal down (7.0-7.1 s, fuel
#     back to the governor, which cuts it above idle), neutral at 7.15 s,
#     2nd at 7.35 s (the synchronizer matches the input shaft), pedal up
#     7.4-7.9 s, throttle 0.3 again from 7.9 s.
duration: 10.0
dt: 1.0e-4
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  governor: {interp: step, points: [[0, 1], [4.6, 0], [7.0, 1], [7.9, 0]]}
  fuel_cmd: [[0, 1]]
  throttle: [[0, 0], [2.4, 0], [2.6, 0.15], [4.6, 0.15], [5.0, 0.3],
             [7.0, 0.3], [7.05, 0], [7.9, 0], [8.2, 0.3]]
  clutch.clutch: [[0, 1], [1.8, 1], [2.0, 0], [2.6, 0], [2.9, 0.12],
                  [3.8, 0.20], [4.3, 1], [7.0, 1], [7.1, 0], [7.4, 0],
                  [7.9, 1]]
  gear: {interp: step, points: [[0, 0], [2.2, 1], [7.15, 0], [7.35, 2]]}
  brake: [[0, 1], [2.5, 1], [2.7, 0]]
