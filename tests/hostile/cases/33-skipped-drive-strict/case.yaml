what: the same with data.strict=true
item: 11
argv:
- data.strict=true
setup: []
exit: 2
message: skipped 1 of 3 subdirectories
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
