what: data.limits.max_yaml_nodes=10 on a valid recording
item: 1
argv:
- data.limits.max_yaml_nodes=10
setup: []
exit: 2
message: expands to more than 10 nodes
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
