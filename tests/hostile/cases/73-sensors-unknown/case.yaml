what: data.sensors=nope
item: 14
argv:
- data.sensors=nope
setup: []
exit: 2
message: '[''nope'']'
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
