# bad: dt .inf
# line: 4
# expect: dt: '.inf' is not a finite number
dt: .inf
