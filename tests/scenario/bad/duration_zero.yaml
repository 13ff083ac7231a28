# bad: a zero duration
# line: 4
# expect: duration must be > 0
duration: 0
