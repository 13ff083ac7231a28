# bad: time points going back
# line: 5
# expect: input 'fuel': t = 0.2 is not after 0.5
inputs:
  fuel: [[0, 0], [0.5, 1], [0.2, 0]]
