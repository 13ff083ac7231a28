# driveline_runup: a steady run-up of engine speed for the order analysis
# of the centrifugal pendulum absorber (docs/driveline.md). 1st gear, part
# load, down a 12% slope (the Grossglockner road's steepest): the engine
# starts at 900 rpm with the car rolling at the matching 2.1 m/s; the mean
# torque rises to 40 N m and the slope's pull comes in over 0.5 s (slowly
# enough for the pendulums to follow without a start transient), and the
# car accelerates to about 4100 rpm in 4 s (about 850 rpm/s).
#   slope torque on each vehicle flywheel = m g sin(atan 0.12) r_dyn / 2
#     = 1300 * 9.81 * 0.11915 * 0.30 / 2 = 227.9 N m
#   sidcar run vehicles/driveline.urdf --scenario vehicles/driveline_runup.yaml
duration: 4.0
dt: 1.0e-4
# ODE's error reduction: the pendulum pivots turn with the flywheel, and
# ODE's step leaves each R (W dt)^2 / 2 off its arc (0.1 mm at 4000 rpm);
# at ODE's 0.2 the correction detunes the pendulums by -0.38% at 4000 rpm
# and drains the run (docs/driveline.md); at 0.8 -0.10%.
erp: 0.8
inputs:
  spin.crank_bearing: [[0, 94.2477796]]    # 900 rpm [rad/s]
  crank_torque.engine: [[0, 0], [0.5, 40]]
  torque.vehicle_l.z: [[0, 0], [0.5, 227.9]]
  torque.vehicle_r.z: [[0, 0], [0.5, 227.9]]
