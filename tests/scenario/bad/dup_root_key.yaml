# bad: duration given twice
# line: 6
# expect: key 'duration' is given twice (first at line 4)
duration: 1
dt: 1.0e-4
duration: 2
