what: a small Parquet file of 31 M rows (the row limit)
item: 6
argv: []
setup: []
exit: 2
message: more than 30000000 rows
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
