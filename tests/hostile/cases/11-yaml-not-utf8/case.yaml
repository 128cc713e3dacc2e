what: Latin-1 bytes in recording.yaml
item: 12
argv: []
setup: []
exit: 2
message: not UTF-8
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
