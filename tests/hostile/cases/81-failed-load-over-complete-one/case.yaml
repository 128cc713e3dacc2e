what: a broken recording rerun in a complete directory
item: 2
argv: []
setup:
- run: []
- edit-cell:
  - input/odometry.csv
  - 2
  - speed
  - abc
exit: 2
message: non-numeric value
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
