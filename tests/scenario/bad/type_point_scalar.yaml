# bad: the points without their brackets
# line: 5
# expect: a point must be [t, value]
inputs:
  fuel: [0, 1]
