what: 'a sensor named caméra-前 and a unicode recording name: valid'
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
