# bad: the scenario's dt gives more than 1e9 steps
# line: 4
# expect: dt = 1e-12 s gives more than 1e9 steps
dt: 1.0e-12
inputs:
  fuel: [[0, 1]]
