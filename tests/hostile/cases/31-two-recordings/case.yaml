what: 'two recordings with distinct names: valid'
item: 4
argv: []
setup: []
exit: 0
message: null
absent: []
stdout: 2 run(s)
stdout_absent: null
interrupt: null
root_skips: false
