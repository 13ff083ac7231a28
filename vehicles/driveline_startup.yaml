# driveline_startup: the SID paper's setting for this model (section 1:
# omega_1 = 0.01, omega_2 = 8 1/s in vehicles/driveline.urdf), a steep
# downhill start with quickly rising rpm. 1st gear, the clutch closed (it
# is not modelled) with the car rolling at 2.3 m/s and the engine at
# 1000 rpm; onto a 12% slope and the driver tips in to 80 N m, both
# within 0.1 s (inputs are 0 at t = 0: the static equilibrium is found
# without them).
# The engine runs up to about 4000 rpm in 2.5 s (about 1200 rpm/s), and
# the tip-in rings the shuffle mode (SHR, the wheels' longitudinal mode).
#   slope torque on each vehicle flywheel = m g sin(atan 0.12) r_dyn / 2
#     = 1300 * 9.81 * 0.11915 * 0.30 / 2 = 227.9 N m
#   sidcar run vehicles/driveline.urdf --scenario vehicles/driveline_startup.yaml
duration: 2.5
dt: 1.0e-4
# ODE's error reduction: the pendulum pivots turn with the flywheel, and
# ODE's step leaves each R (W dt)^2 / 2 off its arc (0.1 mm at 4000 rpm);
# at ODE's 0.2 the correction detunes the pendulums by -0.38% at 4000 rpm
# and drains the run (docs/driveline.md); at 0.8 -0.10%.
erp: 0.8
inputs:
  spin.crank_bearing: [[0, 104.719755]]    # 1000 rpm [rad/s]
  crank_torque.engine: [[0, 0], [0.1, 80]]
  torque.vehicle_l.z: [[0, 0], [0.1, 227.9]]
  torque.vehicle_r.z: [[0, 0], [0.1, 227.9]]
