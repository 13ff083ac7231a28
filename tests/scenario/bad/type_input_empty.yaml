# bad: an input with no value (a truncated line)
# line: 5
# expect: input 'fuel': an input is a list of [t, value] points or a mapping {interp, points}, not nothing
inputs:
  fuel:
  throttle: [[0, 0]]
