# bad: interp is a number
# line: 5
# expect: interp must be linear or step
inputs:
  fuel: {interp: 1, points: [[0, 1]]}
