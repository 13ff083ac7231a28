# bad: a point of three numbers
# line: 5
# expect: a point must be [t, value]
inputs:
  fuel: [[0, 1, 2]]
