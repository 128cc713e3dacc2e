what: a 20,000-character column name instead of speed
item: 12
argv: []
setup: []
exit: 2
message: missing required column
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
