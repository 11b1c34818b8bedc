# The paper's 2,250-ft move at minimum time (twinlift-optimize; docs/optimize.md):
#   twinlift-optimize examples/optimize_move.yaml --out results/optimize_move
#   twinlift-sim results/optimize_move/mission.yaml --out results/optimize_flight
# The paper commands it as a quintic of 100 s (Eq. 62); here the duration and the command's
# shape are free, within the paper's control limits (Table 2) less a margin, helicopter
# attitudes within 10 deg, and the load within 1 ft of its target and at rest from the
# move's end on. Units are in the key names; heights are up; angles in degrees.
mission: paper_mission.yaml        # the base mission (relative to this file): the paper's system,
                                   # trim (Eq. 59 hover), controller and time step; its segments are not flown
move:
  forward_ft: 2250                 # the load's displacement (the formation's xbar channel)
  up_ft: 0                         # height change (0: the move at the trim's height)
end:                               # at rest at the target, from the move's end T on
  position_tolerance_ft: 1.0       # the load within 1 ft of its target ...
  speed_tolerance_fps: 0.5         # ... and slower than 0.5 ft/s (its swing), ...
  hold_s: 10                       # ... for 10 s (mission.yaml flies the hold too)
objective:
  minimize: time                   # time | time_effort_swing (with the two weights below)
  effort_weight_s_per_deg2s: 0
  swing_weight_s_per_ft2s: 0
constraints:
  blade_angle_margin_deg: 0.5      # inside paper Table 2's limits (system.limits_deg of the base mission)
  max_roll_deg: 10                 # |phi1|, |phi2|
  max_pitch_deg: 10                # |theta1|, |theta2|
  min_tension_lb: 1000             # every cable taut (the paper's model)
                                   # rotor power: not constrained (no engine model yet; summary.json reports it)
grid:
  intervals: 40                    # pieces of the command (jerk constant on each)
  sample_s: 0.1                    # where the flight is linearized and the constraints checked
initial_guess:
  kind: linear_model               # stage 1: minimum time on the trim's linear model, from the quintic
  duration_s: 100                  # the paper's quintic
  attitude_margin_deg: 3           # stage 1's attitudes within 7 deg (the flown loop pitches more at speed)
solver:
  max_iterations: 1000             # IPOPT, per NLP
  tolerance: 1.0e-8                # IPOPT's tol
  closed_loop_iterations: 8        # flights of stage 2 at most (each 1-3 min on a shared 2-core machine;
                                   # 30 shorten the move by about 2 s more: docs/optimize.md)
  time_tolerance_s: 0.05
  max_wall_s: 3600                 # refused before solving if the estimate is longer
