# bad: inputs has no value
# line: 5
# expect: inputs must be a mapping of input names to tables, not nothing
duration: 1
inputs:
