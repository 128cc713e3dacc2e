what: a NUL byte in recording.yaml (found by tests/test_fuzz_loaders.py)
item: 12
argv: []
setup: []
exit: 2
message: not valid YAML
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
