# @package tracker.manager
_target_: trackfw.management.MOfNManagement
confirm_hits: 3
confirm_window: 5
max_misses: 5
max_coast_s: 1.0
min_hit_probability: 0.0   # PDA/JPDA: a hit only when 1 - miss_weight reaches this (0: any update)
