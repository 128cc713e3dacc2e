# Car following on a highway at 90-100 km/h (Hajri & Rahal, section IV-A): seven
# repetitions of about 55 s on the same road. Every other value is the code default
# (trackfw/simulate/: config.py, road.py, sensors/), which describes this scenario.
name: highway
description: car following on a highway, 90-100 km/h
