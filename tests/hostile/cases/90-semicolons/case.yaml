what: odometry.csv separated by ;
item: ok
argv: []
setup: []
exit: 2
message: missing required column
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
