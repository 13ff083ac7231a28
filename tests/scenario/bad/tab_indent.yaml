# bad: a tab in the indentation
# line: 5
# expect: YAML: a tab: YAML indents with spaces, never tabs
inputs:
	fuel: [[0, 1]]
