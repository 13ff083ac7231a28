# bad: a time of 1e999
# line: 5
# expect: t: '1e999' is not a finite number
inputs:
  fuel: [[0, 0], [1e999, 1]]
