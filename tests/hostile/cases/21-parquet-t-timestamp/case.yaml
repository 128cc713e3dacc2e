what: odometry t stored as timestamp[ns]
item: 3
argv: []
setup: []
exit: 2
message: stored as a timestamp
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
