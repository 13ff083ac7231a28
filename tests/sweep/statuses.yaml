# Three points of tests/sim/diverge.urdf, each ending its own way: the
# rotational stiffness holds the torque (ok), is too soft (the run
# diverges) or too stiff for the step (the run refuses to start: failed).
model: ../sim/diverge.urdf
run:
  no-settle: true
  dt: 1e-3
  duration: 1
  torque-link: mass
  torque-mean: 1e3
parameters:
  k_rot:
    set: too_stiff.rx+ry+rz.k
    values: [10, 0.01, 1e12]
metrics:
  z_peak:
    channel: mass.com_z[m]
    stat: peak
