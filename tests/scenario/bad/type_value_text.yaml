# bad: a point value is a word
# line: 5
# expect: value: 'on' is not a number
inputs:
  fuel: [[0, on]]
