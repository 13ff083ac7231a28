# bad: a UTF-8 byte-order mark before the first comment
# line: 1
# expect: the file starts with a UTF-8 byte-order mark: save the file without it
duration: 1
