what: 'a UTF-8 BOM before the header: read as pandas reads it, valid'
item: ok
argv: []
setup: []
exit: 0
message: null
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
