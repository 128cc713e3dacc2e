what: a Parquet file cut in half
item: ok
argv: []
setup: []
exit: 2
message: cannot read the Parquet file
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
