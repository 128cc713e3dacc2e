# A starting point for position-only lidar object lists with many objects (one lidar
# measuring [x, y], e.g. KITTI converted by trackfw-convert kitti): constant velocity
# over ground with the exact ego motion, gate-first GNN on the innovation covariance
# with a wide gate, tracks confirmed at their first detection and coasting 0.15 s.
# Tuned on the KITTI training half with simulated lidar detections (no clutter) by a
# seeded Optuna study: experiments/kitti/RESULTS.md. On a detector with false
# detections, confirm later (manager.confirm_hits=2 confirm_window=3) and re-tune.
# It states its stages itself, like tracker=best.
#   trackfw-convert kitti KITTI/label_02/0001.txt /tmp/k1 --poses KITTI/poses/0001.txt --simulate lidar
#   trackfw-run data.path=/tmp/k1 tracker=lidar_mot
_target_: trackfw.Tracker
velocity: over_ground
cost:
  _target_: trackfw.association.MahalanobisCost
  covariance: innovation
gate:
  _target_: trackfw.gating.ChiSquareGate
  probability: 0.999993867
  covariance: innovation
associator:
  _target_: trackfw.association.GlobalNearestNeighbour
  gate: before
manager:
  _target_: trackfw.management.MOfNManagement
  confirm_hits: 1
  confirm_window: 1
  max_misses: 1000                # deletion by max_coast_s
  max_coast_s: 0.1474
ego:
  _target_: trackfw.ego.ExactEgoCompensation
motion:
  _target_: trackfw.motion.ConstantVelocity
  process_noise: continuous_white_noise
  accel_noise_psd: 4.0            # (m/s^2)^2/Hz per axis
sensors:
  lidar:
    _target_: trackfw.sensors.LinearSensor
    measurement_noise_var: [0.1507, 0.1507]   # m^2: (0.39 m)^2 on x and y
    unmeasured_var: 25.0                   # (m/s)^2: the velocity at birth
