what: 'an extra column of timestamps: kept, valid'
item: 3
argv: []
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
