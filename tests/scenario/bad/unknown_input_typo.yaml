# bad: a misspelt input
# line: 5
# expect: input 'thrttle' does not match this model
inputs:
  thrttle: [[0, 0.2]]
