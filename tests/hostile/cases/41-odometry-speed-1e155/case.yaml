what: an odometry speed of 1e155
item: 5
argv: []
setup: []
exit: 2
message: beyond the physical limit |speed|
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
