# bad: inputs is text
# line: 4
# expect: inputs must be a mapping of input names to tables, not text
inputs: fuel
