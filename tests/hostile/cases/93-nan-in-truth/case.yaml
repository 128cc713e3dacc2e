what: an empty cell in target_rtk
item: ok
argv: []
setup: []
exit: 2
message: empty (NaN) value
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
