# bad: an input mapping without points
# line: 5
# expect: input needs points
inputs:
  fuel: {interp: step}
