what: a format value of 20,000 list items
item: 12
argv: []
setup: []
exit: 2
message: 'format: expected ''trackfw-recording'''
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
