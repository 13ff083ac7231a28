# bad: a misspelt top-level key
# line: 5
# expect: unknown key 'inptus' (expected duration, dt, erp, slope, initial_speed, inputs)
duration: 1
inptus:
  fuel: [[0, 1]]
