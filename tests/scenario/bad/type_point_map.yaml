# bad: a point as a mapping
# line: 6
# expect: a point must be [t, value]
inputs:
  fuel:
    - {t: 0, value: 1}
