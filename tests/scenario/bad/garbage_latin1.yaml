# bad: a Latin-1 byte in a comment
# line: 5
# expect: YAML: incomplete UTF-8 octet sequence
duration: 1
# café
