# bad: a BEL control character
# line: 5
# expect: YAML: control characters are not allowed
duration: 1
dt: 1
