what: 3 M rows in a few KB (the expansion limit)
item: 6
argv: []
setup: []
exit: 2
message: more than data.limits.max_expansion=1000
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
