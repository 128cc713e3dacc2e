what: detections with a second x, the bogus one first
item: 8
argv: []
setup: []
exit: 2
message: appears twice
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
