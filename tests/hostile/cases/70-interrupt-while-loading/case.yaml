what: SIGINT while the recording loads
item: 13
argv: []
setup: []
exit: 130
message: interrupted
absent: []
stdout: null
stdout_absent: null
interrupt: trackfw.pipeline.load_recordings
root_skips: false
