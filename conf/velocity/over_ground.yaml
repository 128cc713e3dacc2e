# @package tracker
# The reference: the state's velocity is the target's over-ground velocity in the ego
# frame (the CV assumption holds for the target); detections are converted to it.
velocity: over_ground
