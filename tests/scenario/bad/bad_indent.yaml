# bad: an input indented less than its siblings
# line: 6
# expect: YAML: 
inputs:
  fuel: [[0, 1]]
 throttle: [[0, 0]]
