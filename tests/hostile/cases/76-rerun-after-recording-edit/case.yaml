what: a recording edited in place after a run
item: 2
argv: []
setup:
- run: []
- edit-cell:
  - input/detections.csv
  - 1
  - x
  - '31.5'
exit: 0
message: null
absent: []
stdout: null
stdout_absent: already done
interrupt: null
root_skips: false
