what: 'figures=true: the figures are outputs in the manifest'
item: 14
argv:
- figures=true
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
