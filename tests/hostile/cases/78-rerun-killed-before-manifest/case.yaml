what: a run whose manifest is missing (killed)
item: 2
argv: []
setup:
- run: []
- remove: out/manifest.json
exit: 0
message: null
absent: []
stdout: null
stdout_absent: already done
interrupt: null
root_skips: false
