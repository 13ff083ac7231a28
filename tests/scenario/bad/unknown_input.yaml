# bad: an input the model does not take
# line: 6
# expect: input 'boost' does not match this model (it takes engine.starter
inputs:
  fuel: [[0, 1]]
  boost: [[0, 1]]
