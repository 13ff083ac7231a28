# bad: duration with no value
# line: 4
# expect: duration has no value
duration:
dt: 1.0e-4
