# bad: interp given twice in one input
# line: 8
# expect: key 'interp' is given twice (first at line 6)
inputs:
  fuel:
    interp: step
    points: [[0, 1]]
    interp: linear
