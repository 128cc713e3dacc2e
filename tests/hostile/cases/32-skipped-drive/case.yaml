what: a subdirectory without recording.yaml
item: 11
argv: []
setup: []
exit: 0
message: skipped 1 of 3 subdirectories
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
