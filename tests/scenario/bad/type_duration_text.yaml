# bad: duration is a word
# line: 4
# expect: duration: 'two' is not a number
duration: two
