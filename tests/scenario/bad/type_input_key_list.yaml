# bad: a key of an input that is a list (a regression the fuzzer found)
# line: 5
# expect: a key must be text, not a list or mapping
inputs:
  fuel: {? [interp]: step, points: [[0, 1]]}
