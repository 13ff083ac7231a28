# bad: an input name with a control character
# line: 5
# expect: input name 'fu?el' has a control character
inputs:
  "fu\u0001el": [[0, 1]]
