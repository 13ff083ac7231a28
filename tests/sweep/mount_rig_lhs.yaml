# A Latin hypercube of 6 points over the mount rig's engine mount: its
# vertical stiffness (log-uniform) and the loss of the top mounts' vertical
# channels (a glob), 0.3 s each (tests/sweep).
model: ../../vehicles/mount_rig.urdf
run:
  shake-freq: 12
  shake-amp: 5e-4
  duration: 0.3
parameters:
  k_engine:
    set: mount_engine.z.k
    bounds: [1e5, 4e5]
    log: true
  loss:
    set: "mount_*.z.loss"
    bounds: [0.05, 0.35]
design:
  type: lhs
  points: 6
  seed: 3
metrics:
  engine_z_peak:
    channel: mount_engine.z_force[N]
    stat: peak
