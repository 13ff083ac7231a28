# bad: a key without its colon
# line: 5
# expect: YAML: mapping values are not allowed in this context
duration 1
dt: 1.0e-4
