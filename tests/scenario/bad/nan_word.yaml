# bad: a value nan (C spelling)
# line: 5
# expect: value: 'nan' is not a finite number
inputs:
  fuel: [[0, nan]]
