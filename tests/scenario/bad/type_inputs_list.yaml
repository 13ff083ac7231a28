# bad: inputs is a list, not a mapping
# line: 5
# expect: inputs must be a mapping of input names to tables, not a list
inputs:
  - fuel: [[0, 1]]
