what: hydra.run.dir under a file
item: 10
argv:
- hydra.run.dir={tmp}/blocker/out
setup:
- write:
  - blocker
  - x
exit: 2
message: blocker
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
