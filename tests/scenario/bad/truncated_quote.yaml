# bad: cut inside a quoted string
# line: 4
# expect: YAML: found unexpected end of stream
duration: "1
