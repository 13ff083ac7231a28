# bad: prose with colons
# line: 4
# expect: YAML: mapping values are not allowed
this is not: a: scenario
