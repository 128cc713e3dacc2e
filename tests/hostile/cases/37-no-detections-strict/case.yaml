what: the same with data.strict=true
item: 11
argv:
- data.strict=true
setup: []
exit: 2
message: has no detections
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
