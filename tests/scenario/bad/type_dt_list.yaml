# bad: dt is a list
# line: 4
# expect: dt must be a number, not a list
dt: [1.0e-4]
