# bad: nothing but comments
# line: 1
# expect: empty scenario: no duration, dt, slope or inputs
