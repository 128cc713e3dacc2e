# @package _global_
# Search-based tuning of tracker=best's base (tracker=best_white) for identity and MSE together (issue 11: "does not
# trade identity for MSE"), with Optuna (TPE, seeded) through Hydra's Optuna sweeper.
# Needs the tune extra (pip install -e '.[tune]'). The calibration drives are seed-1
# highway and bend recordings (never the seed-0 drives the results report):
#   python experiments/best/run.py          # simulates them, runs this sweep, reports
#   trackfw-run tune=best data.path=DIR     # the sweep alone, on recordings in DIR
# Objective (minimised): (1 - IDF1 over every scored object) + the mean over x, y, vx, vy
# of fused MSE / the better raw sensor's MSE, both pooled over every recording of DIR.
# Searched: the radar's range-dependent noise, and the M-of-N deletion and output rules.
defaults:
  - override /tracker: best_white
  - override /hydra/sweeper: optuna

figures: false
tuning:
  objective: weighted
  mse_reduce: mean
  weights: {mse_ratio: 1.0, idf1: 1.0, nees_band: 0.0}
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/tune/best     # fixed: re-running resumes (skip_done)
    subdir: ${hydra.job.num}
  sweeper:
    direction: minimize
    study_name: best
    n_trials: 20
    n_jobs: 1
    sampler:
      seed: 0
    params:
      tracker.sensors.radar.azimuth_noise_var: tag(log, interval(5.0e-5, 1.0e-3))
      tracker.sensors.radar.azimuth_rate_noise_var: tag(log, interval(1.0e-4, 1.0e-2))
      tracker.manager.max_misses: range(5, 40)
      tracker.manager.max_coast_s: interval(3.0, 15.0)
      tracker.manager.report_coast_s: interval(0.2, 2.0)
