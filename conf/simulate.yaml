# trackfw-simulate: simulate a scenario into recording directories, one per repetition.
#
#   trackfw-simulate scenario=highway seed=0 out=drives/
#   trackfw-simulate scenario=bend scenario.repetitions=1 scenario.duration_s=20 out=drives/
#
# The scenario defaults come from the code (trackfw.simulate.ScenarioConfig, registered
# by the app as `scenario_defaults`); conf/scenario/NAME.yaml states what differs.
defaults:
  - scenario_defaults
  - scenario: highway
  - _self_
  - override hydra/job_logging: quiet     # conf/hydra/job_logging/quiet.yaml
  - override hydra/hydra_logging: quiet   # conf/hydra/hydra_logging/quiet.yaml

seed: 0             # non-negative seed of every random draw
out: ???            # required: directory receiving NAME-00, NAME-01, ...
format: parquet     # parquet | csv
overwrite: false    # replace existing recording directories

hydra:
  run:
    dir: .
  output_subdir: null
  help:
    app_name: trackfw-simulate
    template: |-
      trackfw-simulate (trackfw ${trackfw_version:}): simulate a scenario into recording
      directories, one per repetition (out/NAME-00, out/NAME-01, ...).

      Usage: trackfw-simulate scenario=NAME out=DIR [KEY=VALUE ...]
             trackfw-simulate --cfg job [OVERRIDES]   print the composed config, write nothing
             trackfw-simulate --version

      Config group:
        scenario     ${trackfw_options:scenario}   (chosen: ${hydra.runtime.choices.scenario})

      Overrides:
        out=DIR                 required: the directory receiving the recordings
        seed=N                  the seed of every random draw (default 0)
        format=parquet|csv      the recordings' table format (default parquet)
        overwrite=true          replace existing recording directories
        scenario.FIELD=VALUE    any scenario field: scenario.repetitions=1 scenario.duration_s=20

      Docs: docs/simulator.md (every scenario field), docs/recording.md (the format).
