# @package _global_
# Ablation "frame": trackfw-run experiment=frame   (a multirun; local parallel jobs with
# joblib; on a SLURM cluster add hydra/launcher=submitit_slurm). Collect the results with
# trackfw-collect multirun/ablations/frame
defaults:
  - override /hydra/launcher: joblib

figures: false
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/ablations/frame       # fixed: re-running the same command resumes it
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      scenario: highway,bend
      frame: over_ground,relative_rate
