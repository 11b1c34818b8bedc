# The flight envelope of the paper's mission (112 s, examples/paper_mission.yaml, the paper's
# controller and gains): load mass x steady headwind, a full-factorial sweep (docs/campaigns.md).
#
#   twinlift-campaign examples/campaign_envelope.yaml --out results/campaign_envelope
#
# 9 load masses (600 ... 1000 slug; the paper's load is 734.59 slug, 23,630 lb) x 7 headwinds
# (0 ... 30 kt at 20 ft, from 0 deg: against the move along +x) = 63 samples. Cost: each sample
# is one trim in the steady wind (0.1 s calm, 0.3-0.4 s in wind) and at most 112 s of flight
# (0.35 s); about 0.8 s a sample, 30 s for the campaign on 2 cores with a warm compile cache
# (the first run also compiles the step once, about 20 s). Figures: fig_envelope.png (where
# the mission completes, the failure kind and the time it stopped elsewhere), fig_vs_m4.png,
# fig_vs_atmosphere_wind_speed_kt.png, fig_histograms.png.
mission: paper_mission.yaml
grid:
  - {name: m4, values: [600, 650, 700, 750, 800, 850, 900, 950, 1000]}
  - {name: atmosphere.wind.speed_kt, values: [0, 5, 10, 15, 20, 25, 30]}
set:
  atmosphere.wind.from_deg: 0
metrics: [attitude_peak_deg, control_margin_min_deg, overshoot_ft, cross_track_peak_ft, load_swing_peak_ft,
          power_peak_hp_1]
