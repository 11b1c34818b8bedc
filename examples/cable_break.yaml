# A cable breaks in hover: the elastic cables of examples/elastic_cables.yaml (k = 200,000
# lb/ft, c = 2,000 lb s/ft, RK4 at 0.0025 s), the loaded formation holding its hover, and
# cable 1 (helicopter 1 to the spreader bar's end 3) breaking at t = 5 s (mission.events,
# docs/mission.md). From then on cable 1 carries no tension: the bar's end 3 and the load
# hang from helicopter 2 alone, and the paper's law, whose design model still has four
# rigid cables, flies on without knowing. Cables 2 to 4 go slack within 0.025 s (the bar and
# the load drop together on the elastic cables): with the default failure.min_tension_lb
# (0 lb) the run stops there [slack]. Here the slack check is off (-1 lb: the elastic model's
# T = max(0, ...) handles slack cables) so the run flies on as the physics goes: the load
# swings under helicopter 2, whose collective saturates, and it rolls past
# failure.max_attitude_deg (45 deg) at t = 6.24 s [attitude]. Either way the stop names its
# kind and the break (summary.json: stopped, events), and the written series holds only
# finite states.
system:
  cables: elastic
  parameters:
    k1: 200000
    k2: 200000
    k3: 200000
    k4: 200000
    c1: 2000
    c2: 2000
    c3: 2000
    c4: 2000
mission:
  end_time_s: 20
  time_step_s: 0.0025
  integrator: rk4
  failure: {min_tension_lb: -1}
  events:
    - {kind: cable_break, time_s: 5, cable: 1}
output:
  folder: results/cable_break
