# bad: a misspelt key of an input
# line: 5
# expect: input 'fuel': unknown key 'interpolation' (expected interp, points)
inputs:
  fuel: {points: [[0, 1]], interpolation: step}
