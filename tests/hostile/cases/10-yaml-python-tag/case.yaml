what: a Python tag (nothing is run)
item: 12
argv: []
setup: []
exit: 2
message: could not determine a constructor
absent:
- pwned
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
