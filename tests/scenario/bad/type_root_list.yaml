# bad: the file is a list, not a mapping
# line: 4
# expect: a scenario is a mapping
- duration: 1
- dt: 1.0e-4
