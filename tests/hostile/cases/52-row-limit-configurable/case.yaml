what: data.limits.max_table_rows=10
item: 6
argv:
- data.limits.max_table_rows=10
setup: []
exit: 2
message: more than 10 rows
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
