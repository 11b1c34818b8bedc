# The paper's mission (examples/paper_mission.yaml) flown with the UH-60A model options that
# bring one helicopter's level-flight trim within issue 17's targets of TM-85890 Table 4 at
# 20-60 kt (lateral stick 0.5 in, roll and pitch 0.5 deg; docs/uh60.md 11.9):
#   mr_inflow_gradient: 1   the steady Pitt-Peters first harmonic of the main-rotor inflow (11.6)
#   hs_surface_tables: 1    GenHel's stabilator lift and drag tables instead of TM-84281 App. E
#   hs_k_mr: 2.0            main-rotor downwash at the stabilator 2 v_i (the fully developed wake
#                           of momentum theory; GenHel's k_zt is 1.84-2.14 over 20-70 deg of
#                           skew) instead of TM-85890's 1.8
# The defaults stay the paper's (uniform inflow, App. E, 1.8) so that the reproduction's figures
# are the paper model's. One helicopter: twinlift-trim --single --airspeed-kt 40
# --set mr_inflow_gradient=1 --set hs_surface_tables=1 --set hs_k_mr=2.0
system:
  aero:
    uh60: {mr_inflow_gradient: 1, hs_surface_tables: 1, hs_k_mr: 2.0}
mission:
  end_time_s: 112
  segments:
    - {channel: height, start_s: 0, duration_s: 6, target_ft: 25}
    - {channel: xbar, start_s: 6, duration_s: 100, target_ft: 2250}
    - {channel: height, start_s: 106, duration_s: 6, target_ft: 0}
output:
  folder: results/paper_mission_table4_model
