what: a complete run of another config in the directory
item: 2
argv: []
setup:
- run:
  - evaluation.gate_m=3
exit: 0
message: null
absent: []
stdout: null
stdout_absent: already done
interrupt: null
root_skips: false
