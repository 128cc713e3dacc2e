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
  - override hydra/job_logging: quiet     # conf/hydra/job_logging/quiet.yaml
  - override hydra/hydra_logging: quiet   # conf/hydra/hydra_logging/quiet.yaml

seed: 0                # simulator seed (ignored when data.path is set)
data:
  path: null           # a recording directory, or a directory of recordings; null = simulate `scenario`
out: calibration/tracker/calibrated.yaml   # DIR/tracker/NAME.yaml: then trackfw-run --config-dir=DIR tracker=NAME
base: paper            # the tracker config the estimates complete (conf/tracker/BASE.yaml)
inflation: 1.5         # every raw variance is multiplied by this (>= 1)
process_steps: sensor  # P_S over the steps between the sensor's own frames (sensor), or
                       # over a fusing tracker's steps, from the frame before of any
                       # sensor (fused: what the tracker adds P_S at)
process_horizon: step  # P_S: the mean square of single steps (step), or the variance per
                       # step of the white noise that moves the state as far over the
                       # filter's memory (memory: smooth manoeuvres count in full, the
                       # ground truth's own white error cancels)
sensors: null          # sensors to calibrate (list); null = every sensor measuring x, y, vx, vy
errors: false          # also fit each component's Gauss-Markov error (autocovariance) and
                       # write it as the sensor's error (trackfw.sensors.GaussMarkovError)
max_lag_s: 3.0         # errors: the longest lag of the autocovariance fit, s
min_correlated_fraction: 0.1   # errors: a component gets an error state when its
                               # correlated part is at least this share of its variance
min_time_constant_periods: 5   # ... and its time constant at least this many frame periods
min_increment_shape: 0.5       # ... and its one-frame steps near Gaussian: median |step| /
                               # RMS step (0.70 Gaussian; a held-and-redrawn value, such as
                               # a lidar's velocity, is near 0)
equivalent_white: false   # errors: a correlated component without an error state gets the
                       # white variance of the same low-frequency power, not its mean square
error_objects: target  # errors: fit on the target's residuals, or every reported object with
                       # a ground truth: moving (the non-static ones) or all
error_frame: sensor    # errors: sensor (x, y, vx, vy as measured) or line_of_sight (x, vx
                       # along and y, vy across the line of sight to the object)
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
        process_steps=fused     P_S over a fusing tracker's steps (default sensor: its own frames)
        process_horizon=memory  P_S per step over the filter's memory (default step: single steps)
        sensors=[lidar,radar]   the sensors to calibrate (default every x, y, vx, vy sensor)
        errors=true             also fit correlated (Gauss-Markov) errors: white N_S + error states

      Docs: docs/calibration.md.
