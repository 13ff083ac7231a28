# 8 points of vehicles/mount_rig.urdf shaken at 12 Hz for 1 s: the engine
# mount's vertical stiffness and the loss of both top mounts' vertical
# channels, full factorial 4 x 2 (tests/sweep).
model: ../../vehicles/mount_rig.urdf
run:
  shake-freq: 12
  shake-amp: 5e-4
  shake-ramp: 0.2
  duration: 1
parameters:
  k_engine:
    set: mount_engine.z.k
    range: {from: 1.5e5, to: 3e5, steps: 4}
  loss:
    set: [mount_engine.z.loss, mount_gearbox.z.loss]
    values: [0.1, 0.3]
metrics:
  engine_z_rms:
    channel: mount_engine.z_force[N]
    stat: rms
    window: [0.5, 1.0]
  engine_z_std:
    channel: mount_engine.z_force[N]
    stat: std
    window: [0.5, 1.0]
  engine_z_peak:
    channel: mount_engine.z_force[N]
    stat: peak
  block_z_p2p:
    channel: block.com_z[m]
    stat: p2p
    window: [0.5, 1.0]
  settle_s:
    summary: settle.simulated_s
