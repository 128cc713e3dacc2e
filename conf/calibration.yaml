# trackfw-calibrate: estimate the noise matrices P_S and N_S of each sensor from drives
# with ground truth, and write a tracker config that trackfw-run accepts
# (docs/calibration.md).
#
#   trackfw-calibrate                                   # the simulated calibration drive, seed 0
#   trackfw-calibrate data.path=drives/ out=calib/tracker/mycar.yaml inflation=2
#   trackfw-run --config-dir=calib tracker=mycar        # track with the estimated noises
#
# With data.path null, the drive is simulated from `scenario` (conf/scenario/NAME.yaml)
# with `seed`; the scenario defaults come from the code (trackfw.simulate.ScenarioConfig,
# registered by the app as `scenario_defaults`).
defaults:
  - scenario_defaults
  - scenario: calibration
  - _self_
  - override hydra/job_logging: disabled
  - override hydra/hydra_logging: disabled

seed: 0                # simulator seed (ignored when data.path is set)
data:
  path: null           # a recording directory, or a directory of recordings; null = simulate `scenario`
out: calibration/tracker/calibrated.yaml   # DIR/tracker/NAME.yaml: then trackfw-run --config-dir=DIR tracker=NAME
base: paper            # the tracker config the estimates complete (conf/tracker/BASE.yaml)
inflation: 1.5         # every raw variance is multiplied by this (>= 1)
sensors: null          # sensors to calibrate (list); null = every sensor measuring x, y, vx, vy
evaluation:            # the target-selection rule used to find the target in each frame
  gate_m: 4.0
  static_speed_mps: 1.5
overwrite: true        # replace an existing out file

hydra:
  run:
    dir: .
  output_subdir: null
  help:
    app_name: trackfw-calibrate
    template: |-
      trackfw-calibrate (trackfw ${trackfw_version:}): estimate each sensor's noise matrices
      P_S and N_S from drives with ground truth and write a tracker config for trackfw-run.

      Usage: trackfw-calibrate [KEY=VALUE ...]
             trackfw-calibrate --cfg job [OVERRIDES]   print the composed config, write nothing
             trackfw-calibrate --version

      Config group:
        scenario     ${trackfw_options:scenario}   (chosen: ${hydra.runtime.choices.scenario}; used when data.path is null)

      Overrides:
        data.path=DIR           drives with ground truth (default null: simulate the scenario)
        seed=N                  the simulator's seed (default 0)
        out=DIR/tracker/NAME.yaml   then: trackfw-run --config-dir=DIR tracker=NAME
        base=paper              the tracker config the estimates complete
        inflation=F             every raw variance times F (>= 1, default 1.5)
        sensors=[lidar,radar]   the sensors to calibrate (default every x, y, vx, vy sensor)

      Docs: docs/calibration.md.
