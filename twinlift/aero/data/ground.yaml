# Ground contact of the load (model: twinlift/model/contact.py; docs/mission.md "Ground contact").
# Used only with system.ground (off by default: the paper's missions have no ground).
# Four contact points at the bottom corners of the 8 x 8 x 20 ft container, each a
# spring-damper normal to a flat, level ground plane with regularized Coulomb friction.
# Units: ft, lb, s. Load body axes: x along the 20 ft length, y along the width, z down.
# Each entry: value, unit, source. The keys are the names that contact.ground_params() returns.

height:
  value: 0.0
  unit: ft
  source: "the ground plane's height (up), set by system.ground.height_ft"
half_length:
  value: 10.0
  unit: ft
  source: "geometry: the container is 20 ft long (load.yaml, docs/load_aero.md)"
half_width:
  value: 4.0
  unit: ft
  source: "geometry: the container is 8 ft wide"
bottom:
  value: 4.0
  unit: ft
  source: "geometry: the bottom face 4 ft below the c.g. (8 ft high, c.g. at the centroid as load.yaml's d = 0)"
stiffness:
  value: 660000.0
  unit: lb/ft
  source: >-
    engineering choice, per corner: the load's heave on the ground at omega_n = sqrt(4 k / m4) = 60 rad/s
    (9.5 Hz) for m4 = 734.59 slug, a static set of 0.009 ft (0.1 in): a container on firm ground or
    timber dunnage, stiff enough not to be seen, soft enough for the step (contact.resting_modes: the
    heave, roll and pitch modes at |lambda| = 42 ... 175 1/s, |lambda| dt below 0.45 at dt = 0.0025 s
    against RK4's limit of 2.8)
damping:
  value: 15400.0
  unit: lb s/ft
  source: >-
    engineering choice, per corner: damping ratio 0.7 on the heave (c = 2 zeta omega_n m4 / 4): no
    visible bounce at touchdown; the normal force never pulls (max(0, k d + c d'))
friction:
  value: 0.5
  unit: "-"
  source: >-
    engineering choice: Coulomb coefficient of a steel container on concrete, gravel or timber
    (handbook values 0.3-0.6, e.g. Marks' Standard Handbook, table of static friction, steel on wood 0.2-0.6)
slip_speed:
  value: 0.2
  unit: ft/s
  source: >-
    engineering choice: the friction's regularization F_t = -mu N v / sqrt(v^2 + v_s^2); at rest it
    acts as a damper mu N / v_s on each corner, whose fastest mode (the load sliding and rolling
    together on the 4-ft arm below its c.g.) is lambda = -635 1/s: |lambda| dt = 1.6 at dt = 0.0025 s,
    inside RK4's real-axis limit of 2.79 (contact.resting_modes; with v_s = 0.05 ft/s it was -1,770
    1/s, beyond it: a limit cycle). A side force F below mu N makes the load creep at v_s F / (mu N)
