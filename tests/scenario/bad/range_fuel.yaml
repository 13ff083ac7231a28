# bad: fuel above its range 0..1
# line: 5
# expect: input 'fuel': 1.5 - (at t = 0.1 s) is outside its range 0 to 1
inputs:
  fuel: [[0, 0], [0.1, 1.5]]
