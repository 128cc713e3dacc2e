what: odometry.csv a symlink to a file outside the recording
item: 12
argv: []
setup:
- write:
  - secret.txt
  - 'TOP-SECRET-FIRST-LINE

    1,2,3

    '
- symlink:
  - input/odometry.csv
  - ../secret.txt
exit: 2
message: outside the recording directory
absent:
- TOP-SECRET-FIRST-LINE
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
