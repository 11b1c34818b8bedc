# A cable breaks in hover: the elastic cables of examples/elastic_cables.yaml (k = 200,000
# lb/ft, c = 2,000 lb s/ft, RK4 at 0.0025 s), the loaded formation holding its hover, and
# cable 1 (helicopter 1 to the spreader bar's end 3) breaking at t = 5 s (mission.events,
# docs/mission.md). From then on cable 1 carries no tension: the bar's end 3 and the load
# hang from helicopter 2 alone, and the paper's law, whose design model still has four
# rigid cables, flies on without knowing. The run flies on as the physics goes until a
# run-time check stops it; the stop names its kind and the break (summary.json: stopped,
# events), and the written series holds only finite states (the monitor stops at the
# first offending step).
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
  events:
    - {kind: cable_break, time_s: 5, cable: 1}
output:
  folder: results/cable_break
