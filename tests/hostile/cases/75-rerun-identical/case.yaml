what: 'the same command twice: the second is skipped'
item: 2
argv: []
setup:
- run: []
exit: 0
message: null
absent: []
stdout: already done
stdout_absent: null
interrupt: null
root_skips: false
