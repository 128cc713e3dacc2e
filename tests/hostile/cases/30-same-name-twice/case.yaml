what: two recordings named alike in one directory
item: 4
argv: []
setup: []
exit: 2
message: need distinct names
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
