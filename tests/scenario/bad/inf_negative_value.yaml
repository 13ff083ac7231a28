# bad: a value -.Inf
# line: 5
# expect: value: '-.Inf' is not a finite number
inputs:
  throttle: [[0, -.Inf]]
