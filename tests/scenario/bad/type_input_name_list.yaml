# bad: an input name that is a list
# line: 5
# expect: an input name must be text
inputs:
  ? [fuel]
  : [[0, 1]]
