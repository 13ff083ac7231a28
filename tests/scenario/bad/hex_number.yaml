# bad: a YAML 1.1 hex integer
# line: 4
# expect: duration: '0x10' is not a number
duration: 0x10
