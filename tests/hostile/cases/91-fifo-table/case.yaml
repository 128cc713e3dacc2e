what: odometry.csv is a FIFO (nothing may block on it)
item: ok
argv: []
setup:
- remove: input/odometry.csv
- fifo: input/odometry.csv
exit: 2
message: not a regular file
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
