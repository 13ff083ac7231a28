# bad: dt = 0
# line: 5
# expect: dt must be > 0
duration: 1
dt: 0
