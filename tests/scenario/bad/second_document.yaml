# bad: a second document
# line: 5
# expect: a second YAML document: a scenario is one document
duration: 1
---
dt: 1.0e-4
