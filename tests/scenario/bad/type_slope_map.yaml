# bad: slope is a mapping
# line: 4
# expect: slope must be a number, not a mapping
slope: {grade: 5}
