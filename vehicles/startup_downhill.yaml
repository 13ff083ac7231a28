# startup_downhill: vehicles/global_car.urdf on a 20 % descent (11.3 deg),
# the kind of steep start the paper's driveline study used. Engine start
# and idle on the brakes as in startup_flat.yaml; clutch down, 1st; the
# brakes come off (2.5-2.7 s) and the car rolls while the clutch comes up
# (2.6-3.6 s): the car now drives the engine (overrun; the idle governor
# cuts the fuel above 800 rpm), so the torque reaction in the mounts turns
# round against startup_flat; then a tip-in (governor off, throttle 0.3 at
# 4.5 s) pulls down the hill in 1st.
duration: 6.0
dt: 1.0e-4
slope: -20
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  governor: {interp: step, points: [[0, 1], [4.5, 0]]}
  fuel_cmd: [[0, 1]]
  throttle: [[0, 0], [4.5, 0], [4.8, 0.3]]
  clutch.clutch: [[0, 1], [1.8, 1], [2.0, 0], [2.6, 0], [3.6, 1]]
  gear: {interp: step, points: [[0, 0], [2.2, 1]]}
  brake: [[0, 1], [2.5, 1], [2.7, 0]]
