what: an ego east of 1e300 m
item: 5
argv: []
setup: []
exit: 2
message: beyond the physical limit |east|
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
