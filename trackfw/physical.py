"""The physical limits of the numerical guards (docs/reliability.md, "Numerical guards").

A value beyond these is not a measurement but a bug or an attack: squared in a
covariance it overflows (``1e155 ** 2`` is infinite) and the linear algebra fails far
from the cause. The recording loader refuses such rows naming the file, column and row
(:mod:`trackfw.recording.validation`), and the components refuse such noise at build
time naming the field. Each limit is orders of magnitude above anything a road
vehicle, its sensors or a sane filter produce, and far below where float64 misbehaves.
"""

from __future__ import annotations

MAX_TIME_S = 1e11
"""``|t|``, s: 3,000 years (Unix time is 1.7e9 s; a time in ms, us or ns is beyond)."""
MAX_POSITION_M = 1e8
"""``|east|, |north|`` of an RTK table, m (the Earth's circumference is 4e7 m)."""
MAX_RANGE_M = 1e5
"""``|x|, |y|, range`` of a detection, m (no vehicle sensor sees 100 km)."""
MAX_SPEED_MPS = 1e3
"""Any velocity component or speed, m/s (Mach 3)."""
MAX_YAW_RATE_RPS = 10.0
"""Ego yaw rate, rad/s (a car turns at most about 1 rad/s)."""
MAX_VARIANCE = 1e10
"""A configured noise variance or spectral density (standard deviation 1e5 m or m/s)."""
