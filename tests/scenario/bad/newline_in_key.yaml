# bad: a top-level key with a newline (quoted)
# line: 4
# expect: unknown key 'dur?ation'
"dur\nation": 1
