# A diagonal move with a hold: raise 20 ft, move 600 ft forward and 600 ft right together
# in 80 s (along the bar axis: psi3 = -45 deg), hold 20 s, come back 300 ft each way in
# 60 s, lower, hold. Moving along the bar, helicopter 1 leads; the load-sharing
# difference abs(T1 - T2) peaks near 700 lb (asserted in tests/test_mission.py), below the
# paper's mission's 880 lb: this move is slower.
mission:
  end_time_s: 320
  segments:
    - {channel: height, start_s: 0, duration_s: 6, target_ft: 20}
    - {channel: xbar, start_s: 6, duration_s: 80, target_ft: 600}
    - {channel: ybar, start_s: 6, duration_s: 80, target_ft: 600}
    - {channel: xbar, start_s: 106, duration_s: 60, target_ft: 300}
    - {channel: ybar, start_s: 106, duration_s: 60, target_ft: 300}
    - {channel: height, start_s: 170, duration_s: 6, target_ft: 0}
output:
  folder: results/diagonal_hold
