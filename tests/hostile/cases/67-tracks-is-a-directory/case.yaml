what: out/tracks.parquet is a directory
item: 10
argv: []
setup:
- mkdir: out/tracks.parquet
exit: 2
message: not a regular file
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
