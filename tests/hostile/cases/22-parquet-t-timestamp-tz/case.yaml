what: detections t stored as timestamp[us, tz=UTC]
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
