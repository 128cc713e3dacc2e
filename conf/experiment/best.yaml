# @package _global_
# The reference against the winner (and tracker=best_reid, best_errors, its variants with error
# states and re-identification): trackfw-run experiment=best   (a multirun; local parallel jobs with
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
      tracker: paper,best,best_reid,best_errors
