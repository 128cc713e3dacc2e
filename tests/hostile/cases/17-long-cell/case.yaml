what: 100,000 characters of text in a numeric cell
item: 12
argv: []
setup: []
exit: 2
message: non-numeric value
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
