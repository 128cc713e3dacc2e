what: a run whose tracks.parquet was altered afterwards
item: 2
argv: []
setup:
- run: []
- write:
  - out/tracks.parquet
  - garbage
exit: 0
message: null
absent: []
stdout: null
stdout_absent: already done
interrupt: null
root_skips: false
