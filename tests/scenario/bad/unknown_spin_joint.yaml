# bad: spin of a joint the model lacks
# line: 5
# expect: input 'spin.no_such_joint' does not match this model
inputs:
  spin.no_such_joint: [[0, 10]]
