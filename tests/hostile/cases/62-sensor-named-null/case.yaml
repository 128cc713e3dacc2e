what: 'a sensor named ''null'' in CSV: a name, valid'
item: 9
argv: []
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
