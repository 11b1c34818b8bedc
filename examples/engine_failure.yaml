# One engine out: the paper's mission (Section 5: lift 25 ft in 6 s, 2,250 ft in 100 s, set
# down) with the rotor speed a state (system.engines, docs/engines.md) and a lighter load,
# m4 = 450 slug (14,490 lb), and engine 1 of helicopter 1 failing at t = 40 s, in the
# middle of the move (mission.events, docs/mission.md).
# What it shows: helicopter 1's power available drops at once (1,560 of 2,828 shp), its
# rotor speed falls (the engine left at its limit cannot hold the rotors' load, and the
# paper's law, which knows nothing of the rotor speed, asks for more collective), and the
# run stops with kind rotor_speed when the rotor passes 90 % of nominal
# (mission.failure.min_rotor_speed_fraction), the event named in the cause and listed in
# summary.json's events: at t = 41.21 s, 24.3 rad/s. The run's figures include
# rotor_speed_power (rotor speeds, power available and rotor power per helicopter, the
# event marked). The 25-ft lift in 6 s with this load already needs up to 3,160 hp, above
# the 2,828 available: both rotors droop to 24.6 rad/s at 3.5 s and recover by 29 s.
system:
  engines: {model: t700}
  parameters:
    m4: 450
mission:
  end_time_s: 112
  time_step_s: 0.0125
  segments:
    - {channel: height, start_s: 0, duration_s: 6, target_ft: 25}
    - {channel: xbar, start_s: 6, duration_s: 100, target_ft: 2250}
    - {channel: height, start_s: 106, duration_s: 6, target_ft: 0}
  events:
    - {kind: engine_failure, time_s: 40, helicopter: 1, engine: 1}
output:
  folder: results/engine_failure
