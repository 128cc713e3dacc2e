what: detections.csv with a header only
item: 11
argv: []
setup: []
exit: 0
message: has no detections
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
