# The side gear spun to 20 rad/s against the braked wheel: the shaft winds
# up and rings down; `brake` applies every brake, brake.brake_x releases
# the side gear's own (the named input overrides).
duration: 0.1
dt: 1.0e-4
inputs:
  spin.diff_l: [[0, 20]]
  brake: [[0, 1]]
  brake.brake_x: [[0, 0]]
