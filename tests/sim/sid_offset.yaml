# The spring's zero position rises by 10 mm over 1 s and holds: the mass
# follows to offset - m g / k (tests/sim/offset_cli.sh).
duration: 2.0
dt: 1.0e-4
inputs:
  offset.column: [[0, 0], [1, 0.01]]
