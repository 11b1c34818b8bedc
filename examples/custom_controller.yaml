# The paper's lift and move flown by a custom law (examples/custom_law.py), from the mission file.
# twinlift-sim examples/custom_controller.yaml --out results/custom_controller
mission:
  end_time_s: 60
  segments:
    - {channel: height, start_s: 0, duration_s: 6, target_ft: 25}
    - {channel: xbar, start_s: 6, duration_s: 40, target_ft: 500}
  controller:
    kind: custom
    law: custom_law.py:build
    parameters: {xbar_wn_rad_s: 0.35, xbar_zeta: 0.8}
output:
  folder: results/custom_controller
