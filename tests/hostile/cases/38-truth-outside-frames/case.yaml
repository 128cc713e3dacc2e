what: ground truth 1000 s after the frames
item: 11
argv: []
setup: []
exit: 0
message: does not overlap the frames
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
