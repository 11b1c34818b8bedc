# Pick-up, carry and set-down (issue 31): the load starts resting on the ground under the two
# helicopters in hover, its bridle cables slack by 1 ft; the formation climbs 12 ft (the cables
# take up, the tension builds, the load lifts off), carries it 1,500 ft and sets it down again:
# the formation descends to its starting height, the load touches down and the cables go slack
# while the helicopters hold. summary.json lists lift_off and touchdown (events) and the snatch
# ratio (metrics: the pick-up's peak bridle tension over the static one). The load swing is damped
# (mission.swing_damping) and settles for 23 s before the set-down: on the ground the law holds
# xbar at its command and x4 - xbar at the trim's, which agree only where the load was meant
# to land (docs/mission.md "Pick-up and set-down").
# Cables as examples/elastic_cables.yaml (steel-wire-like, k = 200,000 lb/ft, c = 2,000 lb s/ft);
# the ground and its contact: system.ground (twinlift/aero/data/ground.yaml); the law's ground
# phases: docs/mission.md "Pick-up and set-down". Heights are the helicopters' hooks' (relative
# to the trim): the load rises by the climb less the slack and the cables' stretch.
# kind robust flies it too (--set mission.controller.kind=robust; its ground phases:
# docs/controllers.md "The ground phases"); kind lqr is refused with trim.load_on_ground.
system:
  cables: elastic
  ground: {height_ft: 0}
  parameters:
    k1: 200000
    k2: 200000
    k3: 200000
    k4: 200000
    c1: 2000
    c2: 2000
    c3: 2000
    c4: 2000
trim:
  load_on_ground: true
  cable_slack_ft: 1.0
mission:
  end_time_s: 125
  time_step_s: 0.0025
  integrator: rk4
  segments:
    - {channel: height, start_s: 1, duration_s: 10, target_ft: 12}
    - {channel: xbar, start_s: 12, duration_s: 60, target_ft: 1500}
    - {channel: height, start_s: 95, duration_s: 12, target_ft: 0}
  swing_damping: {enabled: true}
output:
  folder: results/pickup_setdown
