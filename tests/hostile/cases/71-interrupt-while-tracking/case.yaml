what: SIGINT while tracking
item: 13
argv: []
setup: []
exit: 130
message: interrupted
absent: []
stdout: null
stdout_absent: null
interrupt: trackfw.pipeline._run_tracker
root_skips: false
