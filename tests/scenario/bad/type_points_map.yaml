# bad: points is a mapping where a list goes
# line: 5
# expect: points must be a list of [t, value] pairs
inputs:
  fuel: {points: {t: 0, v: 1}}
