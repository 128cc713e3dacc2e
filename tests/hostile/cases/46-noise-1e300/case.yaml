what: a measurement noise variance of 1e300
item: 5
argv:
- tracker.sensors.lidar.measurement_noise_var=[1e300,0.5,0.5,0.5]
setup: []
exit: 2
message: at most 1e+10
absent: []
stdout: null
stdout_absent: null
interrupt: null
root_skips: false
