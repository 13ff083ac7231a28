# bad: a point time is a word
# line: 5
# expect: t: 'zero' is not a number
inputs:
  fuel: [[zero, 1]]
