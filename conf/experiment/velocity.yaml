# @package _global_
# Ablation "velocity": trackfw-run experiment=velocity   (a multirun; local parallel jobs with
# joblib; on a SLURM cluster add hydra/launcher=submitit_slurm). Collect the results with
# trackfw-collect multirun/ablations/velocity
defaults:
  - override /hydra/launcher: joblib

figures: false
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/ablations/velocity       # fixed: re-running the same command resumes it
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      scenario: highway,bend
      velocity: over_ground,relative_rate
