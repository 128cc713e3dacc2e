what: 'data.sensors=lidar (a string, not a list): valid'
item: 14
argv:
- data.sensors=lidar
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
