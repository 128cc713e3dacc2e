what: random bytes as odometry.csv
item: ok
argv: []
setup: []
exit: 2
message: odometry.csv
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
