what: a negative limit
item: 6
argv:
- data.limits.max_table_rows=-5
setup: []
exit: 2
message: data.limits.max_table_rows
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
