what: hydra.run.dir is a file
item: 10
argv: []
setup:
- write:
  - out
  - x
exit: 2
message: out
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
