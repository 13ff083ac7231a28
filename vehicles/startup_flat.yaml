# startup_flat: vehicles/global_car.urdf on a flat road: start the engine,
# idle, pull away in 1st, change to 2nd.
#   0.1 s starter in, 0.3 s fuel and ignition; the idle governor runs the
#     engine up to 800 rpm, the starter is out at 0.8 s. Parked: in
#     neutral, clutch pedal up, brakes on.
#   1.8-2.0 s clutch pedal down; the disc spins down on the gearbox drag;
#     2.6 s 1st gear (the synchronizer matches the input shaft to the
#     standing output); 2.8 s a little throttle (0.15), brakes off at
#     2.9-3.1 s.
#   3.0-4.2 s the pedal comes up slowly to the bite (engagement 0.12-0.20
#     of the 228 N m capacity: 27-46 N m, what the engine gives at 800 rpm
#     and this throttle); the car gathers speed while the clutch slips,
#     it locks up near idle speed, then the pedal is fully up by 4.7 s.
#   5.0 s the driver takes over from the idle governor (fuel on, throttle
#     0.3 by 5.4 s): a tip-in that rings the shuffle; the car runs up in
#     1st.
#   7.4 s change to 2nd: throttle closed and pedal down (7.4-7.5 s, fuel
#     back to the governor, which cuts it above idle), neutral at 7.55 s,
#     2nd at 7.75 s, pedal up 7.8-8.3 s, throttle 0.3 again from 8.3 s.
#   10.5-11.0 s a steer to the left: the rack 10 mm to the right (the
#     steering spring's offset; the steering arms are 0.13 m behind the
#     kingpins, so the wheels turn about 4.4 deg), throttle down to 0.12
#     to hold the speed, held to 12.5 s: a steady turn of about 35 m.
duration: 12.5
dt: 1.0e-4
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  governor: {interp: step, points: [[0, 1], [5.0, 0], [7.4, 1], [8.3, 0]]}
  fuel_cmd: [[0, 1]]
  throttle: [[0, 0], [2.8, 0], [3.0, 0.15], [5.0, 0.15], [5.4, 0.3],
             [7.4, 0.3], [7.45, 0], [8.3, 0], [8.6, 0.3], [10.5, 0.3],
             [11.0, 0.12]]
  clutch.clutch: [[0, 1], [1.8, 1], [2.0, 0], [3.0, 0], [3.3, 0.12],
                  [4.2, 0.20], [4.7, 1], [7.4, 1], [7.5, 0], [7.8, 0],
                  [8.3, 1]]
  gear: {interp: step, points: [[0, 0], [2.6, 1], [7.55, 0], [7.75, 2]]}
  brake: [[0, 1], [2.9, 1], [3.1, 0]]
  offset.steering: [[0, 0], [10.5, 0], [11.0, -0.010]]
