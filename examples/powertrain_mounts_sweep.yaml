# A mount design study (docs/sweep.md): the powertrain's engine start and
# idle (vehicles/engine_start.yaml: cranking from 0.1 s, firing from 0.3 s,
# idle at 800 rpm to 2.5 s) over 27 points: three levels each of the
# engine-side mount's and the gearbox-side mount's vertical stiffness
# (+-25 % about the file's 2e5 and 1.8e5 N/m) and of the loss factor
# tg(phi) of every channel of all four mounts (file: 0.15).
#
#   sidcar sweep examples/powertrain_mounts_sweep.yaml --jobs 2
#   sidcar sweep examples/powertrain_mounts_sweep.yaml --slurm \
#       --sbatch-arg=--partition=short --sbatch-arg=--time=00:10:00
model: ../vehicles/powertrain.urdf
scenario: ../vehicles/engine_start.yaml
run:
  record-every: 10
parameters:
  k_engine:                    # [N/m]
    set: mount_engine.z.k
    values: [1.5e5, 2e5, 2.5e5]
  k_gearbox:                   # [N/m]
    set: mount_gearbox.z.k
    values: [1.35e5, 1.8e5, 2.25e5]
  loss:                        # tg(phi) [-], every channel of every mount
    set: "mount_*.loss"
    values: [0.1, 0.15, 0.25]
metrics:
  # the alternating part (RMS about the mean, without the static load) of
  # the two top mounts' vertical forces [N] at idle, and their peak-to-peak over
  # the start
  engine_idle_rms:
    channel: mount_engine.z_force[N]
    stat: std
    window: [1.5, 2.5]
  gearbox_idle_rms:
    channel: mount_gearbox.z_force[N]
    stat: std
    window: [1.5, 2.5]
  engine_start_p2p:
    channel: mount_engine.z_force[N]
    stat: p2p
    window: [0.1, 1.5]
  gearbox_start_p2p:
    channel: mount_gearbox.z_force[N]
    stat: p2p
    window: [0.1, 1.5]
  block_idle_acc_rms:          # [m/s^2], vertical, at idle
    channel: block.acc_z[m/s^2]
    stat: std
    window: [1.5, 2.5]
