# @package _global_
# Ablation "gating": trackfw-run experiment=gating   (a multirun; local parallel jobs with
# joblib; on a SLURM cluster add hydra/launcher=submitit_slurm). Collect the results with
# trackfw-collect multirun/ablations/gating
defaults:
  - override /hydra/launcher: joblib

figures: false
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/ablations/gating       # fixed: re-running the same command resumes it
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      scenario: highway,bend
      gating: chi2,chi2_innovation
