what: hydra.run.dir without write permission
item: 10
argv: []
setup:
- mkdir: out
- chmod:
  - out
  - 365
exit: 2
message: Permission denied
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: true
