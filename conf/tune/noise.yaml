# @package _global_
# Search-based tuning of the tracker's sensor noise (N_S) and process noise (P_S) with
# Optuna (TPE, seeded) through Hydra's Optuna sweeper; docs/tuning.md. Needs the tune extra
# (pip install -e '.[tune]').
#   trackfw-run tune=noise                                  # the current tracker, seed-1 drives
#   trackfw-run tune=noise tracker=best hydra.sweeper.n_trials=60
#   trackfw-run tune=noise data.path=calib/ tuning.objective=weighted tuning.weights.idf1=1
# Calibration drives: seed 1 (simulated) or data.path=DIR of calibration recordings; score
# the chosen values on other drives (seed 0, the results' drives). Each trial writes its
# scaled tracker as tuned_tracker.yaml; the sweep dir's optimization_results.yaml names the
# best trial's factors.
defaults:
  - override /hydra/sweeper: optuna

seed: 1                 # the calibration drives (the results are scored on seed 0)
figures: false
tuning:
  scale:                # each factor multiplies the diagonal it names (all four entries)
    radar_N: {paths: [tracker.sensors.radar.measurement_noise_var], factor: 1.0}
    lidar_N: {paths: [tracker.sensors.lidar.measurement_noise_var], factor: 1.0}
    radar_P: {paths: [tracker.sensors.radar.process_noise_var], factor: 1.0}
    lidar_P: {paths: [tracker.sensors.lidar.process_noise_var], factor: 1.0}
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/tune/noise/${tuning.objective}   # fixed: re-running resumes (skip_done)
    subdir: ${hydra.job.num}
  sweeper:
    direction: minimize
    study_name: noise
    n_trials: 40
    n_jobs: 1
    sampler:
      seed: 0
    params:
      tuning.scale.radar_N.factor: tag(log, interval(0.25, 4.0))
      tuning.scale.lidar_N.factor: tag(log, interval(0.25, 4.0))
      tuning.scale.radar_P.factor: tag(log, interval(0.1, 10.0))
      tuning.scale.lidar_P.factor: tag(log, interval(0.1, 10.0))
