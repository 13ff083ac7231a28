# One point of vehicles/mount_rig.urdf shaken for 20000 s: far longer than
# a one-minute Slurm time limit (tests/sweep: the timeout case).
model: ../../vehicles/mount_rig.urdf
run:
  shake-freq: 12
  shake-amp: 5e-4
  duration: 20000
  record-every: 1000
parameters:
  k_engine:
    set: mount_engine.z.k
    values: [2e5]
metrics:
  engine_z_rms:
    channel: mount_engine.z_force[N]
    stat: rms
