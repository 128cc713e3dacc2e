what: ego_rtk t stored as date32
item: 3
argv: []
setup: []
exit: 2
message: stored as a date
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
