what: detections x stored as lists
item: 3
argv: []
setup: []
exit: 2
message: stored as a list
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
