# bad: the scenario's dt longer than the run (--duration 0.01)
# line: 5
# expect: dt = 0.5 s is longer than the run's duration 0.01 s
duration: 1
dt: 0.5
