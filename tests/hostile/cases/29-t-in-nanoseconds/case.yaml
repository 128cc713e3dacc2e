what: every t in ns since the epoch, as floats (1.7e18)
item: 3
argv: []
setup: []
exit: 2
message: beyond the physical limit |t| <= 1e+11 s
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
