# bad: a quoted number with a space
# line: 4
# expect: dt: ' 1.0e-4' is not a number
dt: " 1.0e-4"
