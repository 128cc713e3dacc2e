what: a node that contains itself
item: 1
argv: []
setup: []
exit: 2
message: recursive alias
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
