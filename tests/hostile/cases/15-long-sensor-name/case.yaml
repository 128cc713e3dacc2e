what: a 50,000-character sensor name in frames.csv
item: 12
argv: []
setup: []
exit: 2
message: is not declared in recording.yaml
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
