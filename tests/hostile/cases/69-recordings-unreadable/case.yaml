what: a directory of recordings that cannot be listed
item: 10
argv: []
setup:
- chmod:
  - input
  - 201
exit: 2
message: Permission denied
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: true
