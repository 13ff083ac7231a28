# bad: a decimal comma
# line: 4
# expect: dt: '1,5e-4' is not a number
dt: 1,5e-4
