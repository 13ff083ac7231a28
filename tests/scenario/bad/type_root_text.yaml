# bad: the file is one line of text
# line: 4
# expect: a scenario is a mapping
just some text
