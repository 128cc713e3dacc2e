what: a refused run in the directory of a complete one
item: 2
argv:
- data.on_invalid_rows=maybe
setup:
- run: []
exit: 2
message: data.on_invalid_rows
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
