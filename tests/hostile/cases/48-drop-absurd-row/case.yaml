what: 'data.on_invalid_rows=drop with one absurd speed: dropped'
item: 5
argv:
- data.on_invalid_rows=drop
setup: []
exit: 0
message: 'dropped 1 invalid row(s): value beyond the physical limit'
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
