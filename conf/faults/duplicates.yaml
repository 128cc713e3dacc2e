# @package faults.duplicates
# 10 % of the frames (any sensor) delivered twice; the sequencer drops the copies, counted
# in runtime.csv (oosm_duplicate).
_target_: trackfw.faults.DuplicateFrames
fraction: 0.1
sensor: null
