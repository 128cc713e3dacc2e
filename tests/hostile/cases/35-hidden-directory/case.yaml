what: 'a hidden .cache directory beside the drives: silent'
item: 11
argv: []
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
