what: a 1.5 MB recording.yaml (padded with a comment at run time)
item: 1
argv: []
setup:
- pad:
  - input/recording.yaml
  - 1500000
exit: 2
message: larger than 1000000 bytes
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
