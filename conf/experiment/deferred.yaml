# @package _global_
# Deferred decisions against tracker=best, every object scored (issue 18): the track-oriented
# MHT (tracker=mht, and tracker=mht_best with tracker=best's models), the PMBM filter and the
# GM-PHD filter with their shipped parameters, beside the single-frame GNN of tracker=best. trackfw-run experiment=deferred   (a multirun; local
# parallel jobs with joblib). Collect the results with trackfw-collect multirun/ablations/deferred
defaults:
  - override /hydra/launcher: joblib

figures: false
hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/ablations/deferred   # fixed: re-running the same command resumes it
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      scenario: highway,bend
      tracker: best,mht,mht_best,pmbm,gmphd
