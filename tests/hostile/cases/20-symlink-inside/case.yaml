what: 'a table symlinked to a file inside the recording: valid'
item: 12
argv: []
setup:
- move:
  - input/odometry.csv
  - input/raw/odometry.csv
- symlink:
  - input/odometry.csv
  - raw/odometry.csv
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
