# bad: an input is a number, not a table
# line: 5
# expect: input 'fuel': an input is a list of [t, value] points or a mapping {interp, points}, not text
inputs:
  fuel: 1
