# bad: interp cubic
# line: 6
# expect: interp must be linear or step
inputs:
  fuel:
    interp: cubic
    points: [[0, 1]]
