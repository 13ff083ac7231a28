# bad: an initial speed with its unit written in
# line: 4
# expect: initial_speed: '10 m/s' is not a number
initial_speed: 10 m/s
