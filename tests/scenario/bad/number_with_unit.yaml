# bad: a number with its unit
# line: 4
# expect: duration: '2s' is not a number
duration: 2s
