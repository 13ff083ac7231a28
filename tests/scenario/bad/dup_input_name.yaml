# bad: an input given twice
# line: 7
# expect: key 'fuel' is given twice (first at line 5)
inputs:
  fuel: [[0, 1]]
  throttle: [[0, 0]]
  fuel: [[0, 0]]
