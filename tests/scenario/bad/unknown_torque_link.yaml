# bad: torque on a link the model lacks
# line: 5
# expect: input 'torque.no_such_link.y' does not match this model
inputs:
  torque.no_such_link.y: [[0, 10]]
