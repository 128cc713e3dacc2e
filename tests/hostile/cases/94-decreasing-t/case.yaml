what: odometry t going back
item: ok
argv: []
setup: []
exit: 2
message: t decreases
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
