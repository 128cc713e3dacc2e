what: data.limits.max_table_bytes=1000
item: 6
argv:
- data.limits.max_table_bytes=1000
setup: []
exit: 2
message: more than the limit
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
