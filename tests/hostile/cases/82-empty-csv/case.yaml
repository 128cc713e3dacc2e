what: a 0-byte odometry.csv
item: ok
argv: []
setup: []
exit: 2
message: the file is empty
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
