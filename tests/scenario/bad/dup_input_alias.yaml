# bad: the same input by two names (starter, engine.starter)
# line: 6
# expect: input 'engine.starter' is input 'starter' again (line 5): give it once
inputs:
  starter: [[0, 1]]
  engine.starter: [[0, 0]]
