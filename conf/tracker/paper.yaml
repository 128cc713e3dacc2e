# The reference configuration: Hajri & Rahal, section III (docs/algorithm.md).
# In trackfw-run the stages come from the groups motion, ego, association (the associator
# and its cost), gating and management (conf/config.yaml: cv, paper, gnn, chi2, paper), so
# that association=gnn_nll's cost is not overridden here. Built from this file alone
# (library use), the missing stages take the code defaults, which are the same paper
# components.
_target_: trackfw.Tracker
sensors:
  lidar:
    _target_: trackfw.sensors.LinearSensor
    process_noise_var: [0.001191, 0.002681, 0.01058, 0.01653]  # P_S: m^2, m^2, (m/s)^2, (m/s)^2
    measurement_noise_var: [0.8277, 0.2111, 0.4467, 0.4314]    # N_S
  radar:
    _target_: trackfw.sensors.LinearSensor
    process_noise_var: [0.001587, 0.003629, 0.01419, 0.0212]
    measurement_noise_var: [0.5469, 0.7761, 0.3204, 0.5129]
