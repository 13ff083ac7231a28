# mount_rig_torque_step: the powertrain's drive-torque reaction switched on
# and off, as when the clutch engages in first gear and the driver lifts.
# The torque about the crank axis (y) of the block is the driveshaft torque
# the gearbox reacts on the mounts: 120 N m of engine torque times a first
# gear and final drive of about 3.5 x 4 gives roughly 1.7 kN m at the
# wheels; 600 N m on the block is a moderate pull-away. The torque rod takes
# most of it: watch mount_torque_rod.x_force[N].
#
#   sidcar run vehicles/mount_rig.urdf --scenario vehicles/mount_rig_torque_step.yaml
duration: 2.0
dt: 1.0e-4
inputs:
  torque.block.y:
    points: [[0.0, 0.0], [0.2, 0.0], [0.25, 600.0], [1.2, 600.0], [1.25, 0.0]]
