what: '2,000 detections in one lidar frame: valid'
item: ok
argv: []
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
