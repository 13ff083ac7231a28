# bad: an error reduction over 1
# line: 4
# expect: erp must be in (0, 1]
erp: 1.5
