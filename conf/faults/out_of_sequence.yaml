# @package faults.out_of_sequence
# 20 % of the frames arrive up to 200 ms late: out-of-sequence measurements, handled by
# data.oosm.policy (drop, or reorder within data.oosm.latency_s), counted in runtime.csv.
_target_: trackfw.faults.ArrivalDelay
latency_s: 0.2
fraction: 0.2
sensor: null
