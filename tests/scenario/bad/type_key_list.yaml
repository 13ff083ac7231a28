# bad: a key that is a list
# line: 5
# expect: a key must be text, not a list or mapping
duration: 1
? [a, b]
: 1
