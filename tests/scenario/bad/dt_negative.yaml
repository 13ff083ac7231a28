# bad: a negative dt
# line: 4
# expect: dt must be > 0
dt: -1.0e-4
