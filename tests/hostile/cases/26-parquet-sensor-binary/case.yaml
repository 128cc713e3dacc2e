what: frames sensor stored as binary
item: 3
argv: []
setup: []
exit: 2
message: stored as binary
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
