what: a detection 10,000 km away
item: 5
argv: []
setup: []
exit: 2
message: beyond the physical limit |x|
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
