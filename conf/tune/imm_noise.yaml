# @package _global_
# Search-based tuning of an IMM tracker's noise (tracker=best: coordinated turn + stationary) with
# Optuna (TPE, seeded) through Hydra's Optuna sweeper; docs/tuning.md. The tune extra.
#   trackfw-run tune=imm_noise tracker=best                    # seed-1 calibration drives
#   trackfw-run tune=imm_noise tracker=best data.path=calib/ hydra.sweeper.n_trials=80
# Factors on the sensors' N_S (all of it, and the lidar's velocity variances again), on both
# models' noise PSD (the turn model's acceleration, the stationary model's random walk) and
# on the turn model's turn-rate PSD; the tracker must have tracker.motion.models.0 (a turn
# model) and .1 with those fields (a one-line error otherwise).
defaults:
  - override /hydra/sweeper: optuna

seed: 1                 # the calibration drives (the results are scored on seed 0)
figures: false
tuning:
  scale:
    radar_N: {paths: [tracker.sensors.radar.measurement_noise_var], factor: 1.0}
    lidar_N: {paths: [tracker.sensors.lidar.measurement_noise_var], factor: 1.0}
    lidar_v: {paths: [tracker.sensors.lidar.measurement_noise_var], index: [2, 3], factor: 1.0}
    accel_psd:
      paths: [tracker.motion.models.0.accel_noise_psd, tracker.motion.models.1.accel_noise_psd]
      factor: 1.0
    turn_psd: {paths: [tracker.motion.models.0.turn_rate_noise_psd], factor: 1.0}
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/tune/imm_noise/${hydra.runtime.choices.tracker}/${tuning.objective}
    subdir: ${hydra.job.num}
  sweeper:
    direction: minimize
    study_name: imm_noise
    n_trials: 40
    n_jobs: 1
    sampler:
      seed: 0
    params:
      tuning.scale.radar_N.factor: tag(log, interval(0.25, 4.0))
      tuning.scale.lidar_N.factor: tag(log, interval(0.25, 4.0))
      tuning.scale.lidar_v.factor: tag(log, interval(0.3, 10.0))
      tuning.scale.accel_psd.factor: tag(log, interval(0.1, 10.0))
      tuning.scale.turn_psd.factor: tag(log, interval(0.1, 10.0))
