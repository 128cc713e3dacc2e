what: 500 nested [ (a RecursionError before)
item: 7
argv: []
setup: []
exit: 2
message: nested deeper than 32 levels
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
