# trackfw-run: the main job. With no arguments: the reference tracker (tracker=paper) on
# the simulated highway scenario, seed 0, scored as the paper scores it.
defaults:
  - motion: cv            # the stages, each a group: `association=pda`, `ego=exact`, ...
  - ego: paper
  - velocity: over_ground # after ego: velocity=relative_rate also sets the ego compensation
  - gating: chi2
  - association: gnn      # association=pda, jpda bring the gate they need (not gating)
  - management: paper
  - tracker: paper        # the tracker node and its sensor models (noise matrices); last of the
                          # stages so that an option like tracker=best can override them
  - scenario_defaults    # every scenario field, from the code (trackfw.simulate.ScenarioConfig)
  - scenario: highway
  - _self_
  - experiment: null      # conf/experiment/NAME.yaml: an ablation sweep, `experiment=association`
  - tune: null            # conf/tune/NAME.yaml: a search-based tuning sweep (Optuna), `tune=noise`

seed: 0                 # simulator seed (ignored when data.path is set)
data:
  path: null            # a recording directory, or a directory of recordings; null = simulate `scenario`
  on_invalid_rows: error  # error: stop at the first invalid row; drop: drop invalid rows, with a warning
  sensors: null         # the sensors the tracker uses, e.g. [lidar]; null = all
  min_score: null       # drop detections whose `score` column is below this (a detector's
                        # confidence threshold, e.g. KITTI detector files); null = keep all
  oosm:                 # frames reaching the tracker out of time order (trackfw.sequencing.sequence_frames);
                        # exact duplicates (same sensor, frame, t) are always dropped, with a count
    policy: drop        # drop: skip a frame older than the last one processed, with a count;
                        # reorder: buffer latency_s, release in time order, drop what comes later
    latency_s: 0.1      # reorder window, s (the output lags the newest frame by this much)
  strict: false         # true: every warning of the loader policy (a skipped drive, no detections,
                        # ground truth outside the frames, frames the tracker dropped) is an error
  limits:               # the loader's bounds; null = the default of trackfw.recording.LoaderLimits,
                        # sized for a 10-hour drive (docs/reliability.md)
    max_table_rows: null  # rows of one table (30,000,000)
    max_table_bytes: null # bytes of one table's file (4 GiB)
    max_expansion: null   # Parquet: rows x columns x 8 bytes over the file's size (1000)
    max_yaml_bytes: null  # recording.yaml: bytes (1,000,000), nesting depth (32) and nodes with
    max_yaml_depth: null  # every alias expanded (100,000)
    max_yaml_nodes: null
evaluation:
  gate_m: 4.0           # the target is the nearest non-static object within this distance of the truth
  static_speed_mps: 1.5 # objects slower than this over ground are static
  mot:                  # multi-object metrics (mot_metrics.csv, consistency.csv): docs/evaluation.md
    max_distance_m: 2.0   # a track matches an object at most this far (centre distance, ego plane)
    max_gt_gap_s: 1.0     # an object is scored only where its RTK track has no longer gap
    moving_only: false    # score only objects moving at >= static_speed_mps over ground
    static_speed_mps: 1.5
    gospa_c_m: 2.0        # GOSPA cut-off c (p = gospa_p, alpha = 2)
    gospa_p: 2.0
    reentry_s: 1.0        # an identity switch after >= this long unscored (out of coverage) is a re-entry
viz: null               # rerun: also write scene.rrd, the first run's scene for the rerun viewer
                        # (docs/viewer.md; the viz extra)
figures: true           # write the paper's figures for the first run
progress: null          # tqdm progress bar per run; null: on when stderr is a terminal
tuning:                 # what the run returns, the number a sweeper minimises (docs/tuning.md)
  objective: mse_ratio  # mse_ratio (fused MSE / better sensor's), idf1 (1 - IDF1),
                        # nees_band (|ln(mean NEES / dof)|), weighted (sum of weights x terms)
  mse_reduce: mean      # mse_ratio: mean or max of the four per-component ratios
  weights: {mse_ratio: 1.0, idf1: 0.0, nees_band: 0.0}   # of the weighted objective
  scale: {}             # NAME: {paths: [tracker.FIELD, ...], index: [i, ...], factor: F},
                        # multiplies those tracker fields by F (a sweeper searches F)
skip_done: true         # a job whose output dir already holds its complete outputs for this config, input and trackfw code is skipped
                        # (re-running a killed multirun resumes it)

hydra:
  callbacks:
    sweep_summary:        # one table of every job at the end of a -m sweep (trackfw-collect's)
      _target_: trackfw.cli.callbacks.SweepSummary
  help:
    app_name: trackfw-run
    header: "trackfw-run (trackfw ${trackfw_version:}): track recordings, or a simulated
      scenario, and score them against ground truth as Hajri & Rahal do."
    footer: "Docs: docs/usage.md (the outputs, every group), docs/tuning.md (sweeps with
      Optuna), docs/evaluation.md (the metrics); the site: mkdocs serve (README).
      Hydra's own flags: trackfw-run --hydra-help."
    template: |-
      ${hydra.help.header}

      Usage: trackfw-run [GROUP=OPTION ...] [KEY=VALUE ...]
             trackfw-run -m GROUP=A,B KEY=1,2       a sweep: one job per combination
             trackfw-run --cfg job [OVERRIDES]      print the composed config, run nothing
             trackfw-run --version

      Config groups (GROUP=OPTION; conf/GROUP/OPTION.yaml):
        tracker      ${trackfw_options:tracker}
        motion       ${trackfw_options:motion}
        ego          ${trackfw_options:ego}
        velocity     ${trackfw_options:velocity}
        gating       ${trackfw_options:gating}
        association  ${trackfw_options:association}
        management   ${trackfw_options:management}
        scenario     ${trackfw_options:scenario}
        faults       ${trackfw_options:faults}   (+faults=NAME, '+faults=[A,B]')
        experiment   ${trackfw_options:experiment}   (ablation sweeps)
        tune         ${trackfw_options:tune}   (search-based tuning, Optuna; the tune extra)
      Chosen now: tracker=${hydra.runtime.choices.tracker} motion=${hydra.runtime.choices.motion} ego=${hydra.runtime.choices.ego} velocity=${hydra.runtime.choices.velocity} gating=${hydra.runtime.choices.gating}
      association=${hydra.runtime.choices.association} management=${hydra.runtime.choices.management} scenario=${hydra.runtime.choices.scenario}

      Common overrides:
        data.path=DIR                 track a recording (or a directory of them), not a simulation
        seed=N                        the simulator's seed (default 0)
        scenario.repetitions=N scenario.duration_s=S
        data.sensors=[lidar]          the sensors the tracker uses
        tracker.FIELD=VALUE           any tracker field: tracker.gate.probability=0.99
        hydra.run.dir=DIR             where the outputs go (default outputs/DATE/TIME)
        figures=false                 no figures
        progress=true|false           the progress bar (default: on when stderr is a terminal)
        tuning.objective=NAME         what the run returns to a sweeper: mse_ratio, idf1,
                                      nees_band, weighted

      ${hydra.help.footer}
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
