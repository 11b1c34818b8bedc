"""kind lqr: a linear-quadratic regulator about the mission's trim, flown through the
controller interface (twinlift.control.interface).

Design (one design about the mission's initial trim, not re-designed or scheduled along the
mission: the example missions stay within a few knots of hover):

1. the twin-lift system linearized with the paper's SAS closed (twinlift.linear.linearize,
   loop "sas": minimal coordinates, the eight blade angles as inputs added to the SAS's), on
   the controller's model (the plant's parameters with mission.controller_model_parameters);
2. the two motions no control reaches at hover are left out (the bar's spin about its own
   axis, theta3/q3, and the load's yaw about its hook, psi4/r4: neutral, and no other state
   depends on them; checked), and the integrals of the xbar, ybar and z4 errors added;
3. control.lqr (python-control) with Bryson's rule: each weighted quantity divided by the
   largest excursion wanted (WEIGHTS, mission.controller.parameters by these names);
4. the law: u = u_sas(x) - K_x (x - x_ref) + K_xi xi, with u_sas the paper's SAS about the
   trim (Eqs. 43-45), x_ref the trim carried along the commands (positions moved by the
   xbar, ybar and load-height commands, velocities their rates; heading commands are not
   followed), xi the integrals of yc - y of xbar, ybar, z4 that the step carries, K_x the
   gain on the kept minimal coordinates mapped to the 48 states through the basis.

K_x (8 x 48) and K_xi (8 x 3) are the law's parameters: inputs of the compiled step, so a
re-design (other weights, another trim) recompiles nothing. Bryson's rule: A. E. Bryson and
Y.-C. Ho, Applied Optimal Control (1975), section 5.4; the weights are engineering choices
(below).
"""

from __future__ import annotations

import numpy as np

from .. import signals
from ..errors import ConfigError
from . import interface

#: Bryson's rule: the largest excursion wanted of each weighted quantity (engineering
#: choices: a 5-ft position error of the pair, half a foot of load height, a 2-ft change of
#: the helicopters' spacing, 3 ft of load swing, 5 deg of roll and pitch, 1 deg of heading,
#: 3 ft/s, 20 deg/s, a 1.5-deg blade-angle change; 20 ft s of integrated error). Measured on
#: examples/paper_mission_hold.yaml: with 5 deg of heading and 5 deg/s of rate (the weights of
#: the first LQR example) the heading wandered 7 deg in the move and a fast differential-
#: collective oscillation grew after the final descent until the collective saturated
#: (stopped at 130.5 s); 1 deg and 20 deg/s fly it to the end, the load 0.22 ft from its
#: target (0.23 and 0.26 ft with 10 ft/s or a 3-deg blade angle as well)
WEIGHTS = {"max_xbar_ft": 5.0, "max_ybar_ft": 5.0, "max_z4_ft": 0.5, "max_spacing_ft": 2.0,
           "max_swing_ft": 3.0, "max_attitude_deg": 5.0, "max_heading_deg": 1.0, "max_speed_fps": 3.0,
           "max_rate_dps": 20.0, "max_integral_ft_s": 20.0, "max_blade_deg": 1.5}
UNREACHED = ("theta3", "q3", "psi4", "r4")
INTEGRATED = ("xbar", "ybar", "z4")
#: the channels the reference follows: output -> the position component it moves
_CHANNEL_AXIS = {"xbar": 0, "ybar": 1, "z4": 2}


def law(c: interface.Inputs) -> dict:
    """u = u_sas - K_x (x - x_ref) + K_xi xi (module docstring)."""
    import casadi as ca
    from ..model import equations
    K_x = c.parameter("K_x", 0.0, (signals.NU, signals.NX))
    K_xi = c.parameter("K_xi", 0.0, (signals.NU, len(INTEGRATED)))
    y_trim = equations.fn("outputs")(c.x_trim.vector[:signals.NX1])
    shift = [c.yc[n] - y_trim[signals.OUTPUTS.index(n)] for n in INTEGRATED]
    rate = [c.ycd[n] for n in INTEGRATED]
    ref = []
    for k, name in enumerate(signals.STATE):
        r = c.x_trim[name]
        for body in (1, 2, 3, 4):
            for j in range(3):
                if k == signals.body_position(body).start + j:
                    r = r + shift[j]
                elif k == signals.body_velocity(body).start + j:
                    r = rate[j]
        ref.append(r)
    dx = c.x.vector - ca.vertcat(*ref)
    du = -ca.mtimes(K_x, dx) + ca.mtimes(K_xi, c.xi[list(INTEGRATED)])
    return {"u": c.u_sas.vector + du}


def controller(weights: dict | None = None) -> interface.Controller:
    """The LQR as a Controller (its gains designed when the mission is prepared, :func:`designed`).
    weights: Bryson's largest excursions by the names of WEIGHTS (mission.controller.parameters)."""
    weights = dict(weights or {})
    bad = [n for n in weights if n not in WEIGHTS]
    if bad:
        from ..errors import suggest
        hint = suggest(bad[0], list(WEIGHTS))
        raise ConfigError(f"mission.controller.parameters.{bad[0]}: not a weight of kind lqr ({', '.join(WEIGHTS)})"
                          + (f"; did you mean {hint!r}?" if hint else ""))
    for n, v in weights.items():
        if not v > 0:
            raise ConfigError(f"mission.controller.parameters.{n}: expected a positive excursion, got {v!r}")
    from pathlib import Path
    ctl = interface.Controller(law, kind="lqr", name="lqr", source=Path(__file__).read_bytes(),
                               origin="twinlift.control.lqr")
    ctl.weights = {**WEIGHTS, **weights}
    return ctl


def weighting(lin, weights: dict):
    """(A, B, Q, R, kept state indices, integrated output indices) of the design problem on a
    twinlift.linear TwinLinearization (loop "sas", blade inputs)."""
    DEG = np.pi / 180
    names = list(lin.state_names)
    missing = [n for n in UNREACHED if n not in names]
    if missing:
        raise ConfigError(f"kind lqr: the linear model has no {', '.join(missing)} (designed for the inelastic cables)")
    drop = [names.index(n) for n in UNREACHED]
    keep = [i for i in range(lin.n_states) if i not in drop]
    if np.abs(lin.B[drop]).max() > 1e-9 or np.abs(lin.A[np.ix_(keep, drop)]).max() > 1e-9:
        raise ConfigError("kind lqr: the bar's spin or the load's yaw is reached by the controls or felt by "
                          "other states here: leaving them out would not be exact")
    A, B, C = lin.A[np.ix_(keep, keep)], lin.B[keep], lin.C[:, keep]
    ii = [signals.OUTPUTS.index(n) for n in INTEGRATED]
    n, ni = len(keep), len(ii)
    Aa = np.block([[A, np.zeros((n, ni))], [-C[ii], np.zeros((ni, ni))]])   # xi' = yc - y
    Ba = np.vstack([B, np.zeros((ni, signals.NU))])
    w = weights
    per_output = {"xbar": w["max_xbar_ft"], "ybar": w["max_ybar_ft"], "z4": w["max_z4_ft"],
                  "dx": w["max_spacing_ft"], "dy": w["max_spacing_ft"], "dz": w["max_spacing_ft"],
                  "x4_minus_xbar": w["max_swing_ft"], "y4_minus_ybar": w["max_swing_ft"],
                  "psi1": w["max_heading_deg"] * DEG, "psi2": w["max_heading_deg"] * DEG}
    wy = np.array([1 / per_output[o] ** 2 if o in per_output else 1 / (w["max_attitude_deg"] * DEG) ** 2
                   for o in signals.OUTPUTS])
    Cy = C[:signals.NY]
    Q = np.zeros((n + ni, n + ni))
    Q[:n, :n] = Cy.T @ np.diag(wy) @ Cy
    for j, s in enumerate(names[i] for i in keep):
        if s.startswith(("xd", "yd", "zd")):
            Q[j, j] += 1 / w["max_speed_fps"] ** 2
        elif s[0] in "pqr" and s[1:].isdigit():
            Q[j, j] += 1 / (w["max_rate_dps"] * DEG) ** 2
    Q[n:, n:] = np.eye(ni) / w["max_integral_ft_s"] ** 2
    R = np.eye(signals.NU) / (w["max_blade_deg"] * DEG) ** 2
    return Aa, Ba, Q, R, keep, ii


def design(mission, weights: dict | None = None):
    """(K_x (8 x 48), K_xi (8 x 3), closed-loop eigenvalues, the problem (A, B, Q, R), lin):
    the LQR of the module docstring about the mission's trim, on the controller's model."""
    import control
    from .. import linear
    w = {**WEIGHTS, **(weights or {})}
    m = mission
    if m.config.system.rotor_model == "dynamic":
        raise ConfigError(f"{m.source}: mission.controller.kind lqr: designed on the quasi-steady rotor; the "
                          "law does not see the dynamic rotor's states (system.rotor_model: dynamic)")
    over = dict(m.config.mission.controller_model_parameters)
    design_mission = m.with_overrides(over) if over else m
    lin = linear.linearize(design_mission, "sas")
    A, B, Q, R, keep, ii = weighting(lin, w)
    K, _, E = control.lqr(A, B, Q, R)
    K = np.asarray(K)
    n = len(keep)
    rows = [i for i in keep if i < lin.basis.n]
    if len(rows) != n:
        raise ConfigError(f"{m.source}: kind lqr: the design states are not the basis's coordinates")
    K_x = K[:, :n] @ lin.basis.L[rows]
    K_xi = -K[:, n:]   # xi' = yc - y above; the law adds K_xi xi
    return K_x, K_xi, np.asarray(E), (A, B, Q, R), lin


def designed(ctl: interface.Controller, mission, trim=None) -> interface.Controller:
    """The LQR controller with its gains designed about the mission's trim (unless given)."""
    if "K_x" in ctl.values and "K_xi" in ctl.values:
        return ctl
    K_x, K_xi, *_ = design(mission, getattr(ctl, "weights", None))
    return ctl.with_parameters(K_x=K_x, K_xi=K_xi)
