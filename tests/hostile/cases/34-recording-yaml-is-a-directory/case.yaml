what: a drive whose recording.yaml is a directory
item: 11
argv: []
setup: []
exit: 0
message: without a usable recording.yaml
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
