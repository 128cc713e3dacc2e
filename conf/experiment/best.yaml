# @package _global_
# The reference against the winner (and tracker=best_white, its base with white sensor noise, and
# best_errors, with the lidar's error state too): trackfw-run experiment=best   (a multirun; local parallel jobs with
# joblib; on a SLURM cluster add hydra/launcher=submitit_slurm). Collect the results with
# trackfw-collect multirun/ablations/best
defaults:
  - override /hydra/launcher: joblib

figures: false
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/ablations/best       # fixed: re-running the same command resumes it
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      scenario: highway,bend
      tracker: paper,best_white,best,best_errors
