# Monte Carlo of the paper's mission (112 s, examples/paper_mission.yaml) in light Dryden
# turbulence over a steady wind of random speed and direction, with uncertain masses, cable
# lengths and load aerodynamics, flown with the paper's heading policy and with the blended one
# (docs/campaigns.md; docs/controller.md for the policies).
#
#   twinlift-campaign examples/campaign_monte_carlo.yaml --out results/campaign_monte_carlo
#
# 200 samples, Latin hypercube (every name covers its range evenly). Cost: each sample is one
# trim in its steady wind (0.3-0.4 s), the turbulence field of its seed (about the flight's
# own cost: docs/atmosphere.md section 7.4) and at most 112 s of flight (0.4 s); about 1.3 s a
# sample, 2-3 min on 2 cores with a warm compile cache (estimated from the parts; with the
# earlier 1-D record, model dryden_line, 0.9 s and 1.5-2 min were measured). Figures:
# fig_histograms.png, fig_vs_<name>.png for every drawn name (the policy as two categories).
mission: paper_mission.yaml
samples: 200
seed: 7
method: lhs
set:
  atmosphere.turbulence: {model: dryden, intensity: light}
vary:
  # the helicopters' and the load's masses (slug; Table 1: 509.73 and 734.59)
  - {name: m1, distribution: normal, mean: 509.7283, std_pct: 3}
  - {name: m2, distribution: normal, mean: 509.7283, std_pct: 3}
  - {name: m4, distribution: normal, mean: 734.59, std_pct: 5, high: 900}
  # the helicopters' cables (ft; Table 1: 50)
  - {name: l1, distribution: uniform, low: 45, high: 55}
  - {name: l2, distribution: uniform, low: 45, high: 55}
  # the container's drag coefficients, end-on and broadside, over the plausible ranges of
  # twinlift/aero/data/load.yaml (docs/load_aero.md)
  - {name: system.aero.load.C_x, distribution: uniform, low: 0.8, high: 1.1}
  - {name: system.aero.load.C_y, distribution: uniform, low: 1.0, high: 1.5}
  # the steady wind at 20 ft (kt; from deg: 0 = against the move along +x)
  - {name: atmosphere.wind.speed_kt, distribution: uniform, low: 0, high: 20}
  - {name: atmosphere.wind.from_deg, distribution: uniform, low: 0, high: 360}
  # the turbulence's seed: one realisation per sample
  - {name: atmosphere.turbulence.seed, distribution: sequence}
  # the heading policy: the paper's (Eq. 60, headings only damped) or the blended one
  - {name: mission.heading.policy, distribution: choice, values: [paper, blended]}
metrics: [overshoot_ft, cross_track_peak_ft, attitude_peak_deg, control_margin_min_deg, load_swing_peak_ft,
          final_position_error_ft, power_peak_hp_1, rms_error_xbar_ft]
