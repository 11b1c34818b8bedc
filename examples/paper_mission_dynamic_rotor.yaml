# The paper's mission (examples/paper_mission.yaml) against a plant whose main rotors have
# three-state Pitt-Peters inflow (thrust and moment forcing) and tip-path-plane flapping as
# states (system.rotor_model: dynamic; docs/uh60.md 11.7), with the one change of the paper's
# controller that makes it fly: a faster pitch-rate loop, K_D of theta1 and theta2 20 /s
# instead of Table 3's 4 /s. With Table 3's gains the loop is unstable against this rotor
# (+0.55 /s at 2.82 rad/s, the helicopters' pitch with the rotor flapping) and the run stops at
# 11 s; the pair turns stable between 18 and 19 /s (at 20 /s it is at -0.03 /s; 20 to 30 /s at
# hover: no root of the closed loop above 0 but the neutral ones). The controller keeps its
# quasi-steady design model: the plant's quasi-steady limit (the steady inflow gradient with
# the moment forcing), which is also its trim.
system:
  rotor_model: dynamic
mission:
  end_time_s: 112
  gains:       # Table 3 but K_D of theta1, theta2 (Eq. 50's outputs 10 and 13)
    K_D: [0.5, 0.71, 1.42, 0.5, 0.71, 1.42, 1.0, 1.0, 5.0, 20.0, 4.5, 5.0, 20.0, 4.5]
  segments:
    - {channel: height, start_s: 0, duration_s: 6, target_ft: 25}
    - {channel: xbar, start_s: 6, duration_s: 100, target_ft: 2250}
    - {channel: height, start_s: 106, duration_s: 6, target_ft: 0}
output:
  folder: results/paper_mission_dynamic_rotor
