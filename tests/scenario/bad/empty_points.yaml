# bad: an input with no points
# line: 5
# expect: an input needs at least one point
inputs:
  fuel: []
