# bad: two points at the same time (block list)
# line: 10
# expect: input 'fuel': t = 0.1 is not after 0.1
inputs:
  fuel:
    interp: step
    points:
      - [0, 0]
      - [0.1, 1]
      - [0.1, 0]
