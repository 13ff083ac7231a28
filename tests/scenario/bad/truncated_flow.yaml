# bad: cut in the middle of a point list
# line: 5
# expect: YAML: 
inputs:
  fuel: [[0, 0], [0.1