# A starting point for position-only lidar object lists with many objects (one lidar
# measuring [x, y], e.g. KITTI converted by trackfw-convert kitti): constant velocity
# over ground with the exact ego motion, gate-first GNN on the innovation covariance,
# M-of-N confirmation and coasting. Tuned on the KITTI training half
# (experiments/kitti/RESULTS.md). It states its stages itself, like tracker=best.
#   trackfw-convert kitti KITTI/label_02/0001.txt /tmp/k1 --poses KITTI/poses/0001.txt --simulate lidar
#   trackfw-run data.path=/tmp/k1 tracker=lidar_mot
_target_: trackfw.Tracker
velocity: over_ground
cost:
  _target_: trackfw.association.MahalanobisCost
  covariance: innovation
gate:
  _target_: trackfw.gating.ChiSquareGate
  probability: 0.99
  covariance: innovation
associator:
  _target_: trackfw.association.GlobalNearestNeighbour
  gate: before
manager:
  _target_: trackfw.management.MOfNManagement
  confirm_hits: 3
  confirm_window: 5
  max_misses: 5
  max_coast_s: 1.0
ego:
  _target_: trackfw.ego.ExactEgoCompensation
motion:
  _target_: trackfw.motion.ConstantVelocity
  process_noise: continuous_white_noise
  accel_noise_psd: 2.0            # (m/s^2)^2/Hz per axis
sensors:
  lidar:
    _target_: trackfw.sensors.LinearSensor
    measurement_noise_var: [0.25, 0.25]    # m^2: (0.5 m)^2 on x and y
    unmeasured_var: 25.0                   # (m/s)^2: the velocity at birth
