what: recording.yaml a symlink out of the directory
item: 12
argv: []
setup:
- write:
  - secret.yaml
  - 'TOP-SECRET-FIRST-LINE: 1

    '
- symlink:
  - input/recording.yaml
  - ../secret.yaml
exit: 2
message: outside the recording directory
absent:
- TOP-SECRET-FIRST-LINE
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
