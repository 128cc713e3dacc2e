what: a misspelt limit
item: 6
argv:
- data.limits.max_rows=10
setup: []
exit: 2
message: data.limits.max_rows
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
