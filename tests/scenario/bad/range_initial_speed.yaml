# bad: an initial speed beyond 100 m/s
# line: 4
# expect: initial_speed must be within -100..100 m/s
initial_speed: 150
