# bad: a merge key <<: *base
# line: 7
# expect: YAML aliases (*name) are not supported
base: &b {interp: step}
inputs:
  fuel:
    <<: *b
    points: [[0, 1]]
