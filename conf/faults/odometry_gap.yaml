# @package faults.odometry_gap
# No CAN speed / yaw rate for 2 s, 20 s after the first frame (the last sample is held).
_target_: trackfw.faults.OdometryGap
start_s: 20.0
duration_s: 2.0
