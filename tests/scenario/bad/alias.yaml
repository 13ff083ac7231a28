# bad: an alias to reuse a table
# line: 6
# expect: YAML aliases (*name) are not supported
inputs:
  fuel: &on [[0, 1]]
  throttle: *on
