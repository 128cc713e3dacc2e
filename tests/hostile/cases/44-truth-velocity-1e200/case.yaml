what: a ground-truth v_north of 1e200
item: 5
argv: []
setup: []
exit: 2
message: beyond the physical limit |v_north|
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
