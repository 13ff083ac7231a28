# bad: a negative dyno load
# line: 5
# expect: input 'dyno': -5 N*m (at t = 0.005 s) is outside its range 0 to inf
inputs:
  dyno: [[0, 0], [0.005, -5]]
