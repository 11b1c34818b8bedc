# Snatch loads of the pick-up (issue 31): examples/pickup_setdown.yaml's lift from the ground,
# slack length x lift rate, a full-factorial sweep of 4 samples (docs/campaigns.md).
#
#   twinlift-campaign examples/campaign_pickup.yaml --out results/campaign_pickup
#
# 2 slacks of the bridle cables (0.5 and 2 ft) x 2 durations of the 12-ft climb (6 and 12 s:
# a quintic's peak rate 1.875 x 12 / T, 3.75 and 1.9 ft/s). Each sample flies the first 20 s
# (the pick-up and the load settling below the formation: the climb alone, `set` replaces the
# example's segments). The table's metrics: snatch_ratio (the pick-up's peak bridle tension T3 + T4 over
# the static one), peak_bridle_tension_lb, lift_off_s (twinlift.analysis.phases), and the
# peak power of helicopter 1. Cost: about 10 s a sample at dt = 0.0025 s.
mission: pickup_setdown.yaml
grid:
  - {name: trim.cable_slack_ft, values: [0.5, 2.0]}
  - {name: "mission.segments[0].duration_s", values: [6, 12]}
set:
  mission.end_time_s: 20
  mission.segments: [{channel: height, start_s: 1, duration_s: 10, target_ft: 12}]
metrics: [snatch_ratio, peak_bridle_tension_lb, lift_off_s, power_peak_hp_1]
