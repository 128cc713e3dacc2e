what: NUL bytes in detections.csv
item: ok
argv: []
setup: []
exit: 2
message: detections.csv
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
