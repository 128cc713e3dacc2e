# @package tracker
# The state's velocity is dr/dt of the ego frame (the recording's relative_rate): the CV
# assumption is made for the relative motion, and there is nothing to compensate.
velocity: relative_rate
ego:
  _target_: trackfw.ego.NoEgoCompensation
