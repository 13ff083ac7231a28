# The flywheel at 100 rad/s, the clutch released until 0.05 s, then fully
# engaged at once: it locks 0.08 s later at 80 rad/s (docs/clutch.md).
duration: 0.2
dt: 1.0e-4
inputs:
  spin.crank: [[0, 100]]
  clutch.clutch: {interp: step, points: [[0, 0], [0.05, 1]]}
