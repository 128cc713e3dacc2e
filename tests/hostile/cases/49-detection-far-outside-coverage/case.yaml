what: 'a detection at 300 m, behind: odd, valid'
item: 5
argv: []
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
