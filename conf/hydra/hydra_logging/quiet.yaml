# Hydra's `disabled` logging (errors only, no log file) without its
# `disable_existing_loggers: true`, which disables every logger the process already has:
# trackfw-simulate and trackfw-calibrate run in the process of a library user or a test,
# whose trackfw loggers then stay enabled.
version: 1
root:
  level: ERROR
disable_existing_loggers: false
