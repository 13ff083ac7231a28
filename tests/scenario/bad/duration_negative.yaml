# bad: a negative duration
# line: 4
# expect: duration must be > 0
duration: -1
