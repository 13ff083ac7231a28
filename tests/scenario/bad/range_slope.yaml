# bad: a slope beyond 100 %
# line: 4
# expect: slope must be within -100..100 %
slope: 150
