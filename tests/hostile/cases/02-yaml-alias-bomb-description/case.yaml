what: 'description: *l6 (one 35 MB line if shown)'
item: 1
argv: []
setup: []
exit: 2
message: expands to more than 100000 nodes
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
