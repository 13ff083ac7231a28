# bad: duration .nan
# line: 4
# expect: duration: '.nan' is not a finite number
duration: .nan
