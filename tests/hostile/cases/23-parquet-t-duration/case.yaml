what: frames t stored as duration[us]
item: 3
argv: []
setup: []
exit: 2
message: stored as a duration
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
