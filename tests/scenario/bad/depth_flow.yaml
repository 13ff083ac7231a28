# bad: a point nested 17 deep
# line: 5
# expect: YAML nested deeper than 16 levels
inputs:
  fuel: [[[[[[[[[[[[[[[]]]]]]]]]]]]]]]
