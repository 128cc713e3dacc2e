what: one odometry yaw rate of 1e6 rad/s
item: 5
argv: []
setup: []
exit: 2
message: beyond the physical limit |yaw_rate|
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
