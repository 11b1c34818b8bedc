"""kind robust: the paper's feedback linearization on the controller's nominal model, with
integral action on the load's position and the headings and a disturbance observer on the
outputs' accelerations (docs/controllers.md, "kind robust").

The law (every symbol a 14-vector over the outputs of Eq. 50 unless said):

    v      = yc'' + K_P (yc - y) + K_D (yc' - y') + K_I xi          (Eq. 58, mission.gains; but
                                                                   K_I of xbar, ybar: zero)
             + k_L (I_x, I_y)                                      on xbar'', ybar''
             + K_P,psi (psi_c - psi) + K_I,psi xi_psi              on psi1'', psi2'' (default 0)
    u_out  = argmin | W (D u_out - (v - f* - g d^)) |                (Eq. 57)
    u      = clip(u_sas + u_out)

- I_x, I_y (ft s, the law's states ``load_integral_x``, ``_y``) integrate the load's own
  position error, (xbar_c + (x4 - xbar)_c) - x4, and y likewise: the integral drives the
  load, not the pair's midpoint, onto its target (in a steady wind the load hangs downwind
  of the bar, and the pair's position and the load's offset cannot both be held). It
  replaces Table 3's integral of the pair's position (two integrators on one channel would
  fight). Conditional integration (anti-windup): only while the commanded speed of the pair
  is below ``load_integral_below_fps``.
- d^ estimates the outputs' acceleration that the nominal model does not predict (wind and
  turbulence it does not know, a load heavier than its model, the plant's rotor dynamics):
  d = y'' - (f* + D (u - u_sas)). It is the classic nonlinear disturbance observer in its
  velocity form, which needs no differentiation of the measurement:

      d^ = z + L (y' - yc'),   z' = -L z - L (L (y' - yc') + f* + D (u - u_sas) - yc'')

  (d^' = L (d - d^): a first-order filter of the true disturbance with bandwidth L rad/s;
  written on the rate errors so that d^ = 0 at the trim with z = 0, in forward flight too),
  advanced by explicit Euler over each step, with u the clipped control the law commands (so
  a saturated control does not wind the observer up). z (14) is the law's own state
  (``dob_z_<output>``).
- The paper's headings are only damped (Table 3: K_P = K_I = 0 on psi1, psi2): turbulence
  and a crosswind turn them away until the heading check stops the run. The observer
  cancels the yaw disturbance the tail rotors can reach, so the headings are held without
  a heading stiffness (measured: one made it worse, PARAMETERS).

The ground phases (system.ground, trim.load_on_ground; docs/controllers.md "The ground
phases"). D and f* are already the paper's ground design model (control.ground_phases: the
load's mass scaled by the carried fraction sigma, the vertical output on the hooks), and
sigma is the law's phase signal (``c.carried``: 0 with the load resting on slack cables, 1
hanging; intermediate while the tension builds). On top of it the law

- freezes the load's position integrals on the ground: they integrate gate sigma e_load (no
  helicopter motion moves a resting load: integrated, its error winds them up; measured
  without: over a 96-s ground hold after a set-down 5.8 ft short of the target the pair
  crept 3.6 ft forward, the bridle was taut for 53 s (up to 587 lb) and the heading
  wandered 11 deg);
  frozen, not reset, so the pair does not jump at touchdown;
- refers the pair's position commands to the resting load (``ground_hold_over_load``):
  yc_xbar -> w yc_xbar + (1 - w) (x4 - yc_(x4 - xbar)), its rates by w, w = sigma (y alike):
  on the ground the pair holds over the load where it lies, and the pair's output and the
  load's offset no longer disagree (at the pick-up, the load at its command, both are the
  trim's);
- keeps the observer running (its estimate is a first-order filter of a bounded mismatch,
  no integrator to wind up; ``ground_reset_offset_observer`` restarts the offsets' estimate
  on slack cables instead: measured worse, PARAMETERS).

Sources: the disturbance observer: W.-H. Chen, D. J. Ballance, P. J. Gawthrop and J. O'Reilly,
"A nonlinear disturbance observer for robotic manipulators", IEEE Trans. Industrial
Electronics 47(4), 2000 (the velocity form above); W.-H. Chen, J. Yang, L. Guo and S. Li,
"Disturbance-observer-based control and related methods - an overview", IEEE TIE 63(2), 2016
(DOB on top of feedback linearization: the estimate enters the inversion). Integral action
on the load, the position the operator cares about: Cicolani and Kanning, NASA TP-3280 (1992)
control the load's position in multi-lift. The numbers: PARAMETERS (engineering choices,
with the reason there).
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca

from .. import signals
from ..errors import ConfigError
from . import feedback, interface

#: the law's numbers (mission.controller.parameters by these names), with units and why
PARAMETERS = {
    # the observer's bandwidth L (rad/s): faster than the position loops it serves (Table 3:
    # 0.25 - 1 rad/s), so a steady or slow disturbance is cancelled before the loops feel it,
    # and far below the step's rate (80 Hz) and the rotor's dynamics, which it would otherwise
    # try to cancel with a delayed estimate. Engineering choice; measured (docs/controllers.md):
    # 1 and 4 rad/s fly the must-show cases tried too.
    "dob_bandwidth_rad_s": 2.0,
    # how much of the estimate the inversion cancels (0: none, the paper's law with the
    # integrals below; 1: all). Engineering choice: all.
    "dob_gain": 1.0,
    # the load's position integral k_L (1/s^3) on the pair's x and y: s^3 + K_D s^2 + K_P s + k_L
    # with Table 3's K_P, K_D (x: 0.0625, 0.5; y: 0.25, 0.71) is stable for k_L < K_P K_D (0.031
    # along x). Engineering choice, measured on paper_mission_hold.yaml in a steady 20-kt
    # headwind (with the integral on the step's xi, before the anti-windup below): 0.01 left a
    # slow load oscillation (7.8 ft from the target after the hold), 0.003 ended 0.2 ft from
    # it (the paper's law 3.1 ft); with the anti-windup 0.5 ft.
    "load_ki": 0.003,
    # the load's integral integrates only while the commanded speed of the pair is below this
    # (ft/s): conditional integration, the classic anti-windup (K. J. Astrom and T. Hagglund,
    # Advanced PID Control, ISA 2006, section 3.5), so the tracking lag of a long move is not
    # integrated. Engineering choice: 1 ft/s, well below the paper's move (up to 35 ft/s) and
    # above a hover's zero. Measured: integrating always (the step's xi) ended the 15 %-heavier
    # load 20.4 ft from its target at 112 s; with no load integral 2.8 ft.
    "load_integral_below_fps": 1.0,
    # the headings' stiffness and integral (1/s^2, 1/s^3), added to Table 3's (zero). Default
    # zero, measured (on the development version: k_L 0.01 on the step's xi): with 0.25 (or 1
    # and 0.1) five of the eight cases of scripts/robust_table.py stopped on the heading
    # check at 11-19 s (on the current law too: 18.6 s, docs/controllers.md); the observer
    # alone holds the headings (it cancels the yaw disturbance the tail rotor can reach).
    "heading_kp": 0.0,
    "heading_ki": 0.0,
    # load-swing damping (feedback.outer_loop's swing option, docs/controller.md section 8):
    # the load's velocity relative to the pair fed back to xbar'', ybar'' along and across
    # the bar (1/s). Default off: measured (docs/controllers.md) it did not help here.
    "swing_along_per_s": 0.0,
    "swing_across_per_s": 0.0,
    # the ground phases (system.ground; module docstring "The ground phases"), 1 on, 0 off.
    # On the ground, refer the pair's position commands to the load where it rests. Engineering
    # choice: on. Measured (examples/pickup_setdown.yaml flown to 200 s, the load set down 5.8 ft
    # short of its target): off, the pair's xbar and the load's offset disagree on the ground
    # and the pair stands 0.81 ft off its hold over the load at the end (0.18 ft with it on)
    "ground_hold_over_load": 1.0,
    # restart the load offsets' observer from a zero estimate while the bridle is slack.
    # Default off, measured (same run): on, the pair shifted up to 1.84 ft sideways off the load
    # after touchdown (0.28 ft with it off): the estimate is bounded on the ground
    # (a filter, not an integrator) and it cancels the design model's wrong pendulum
    # prediction for the resting load
    "ground_reset_offset_observer": 0.0,
}

_I = signals.OUTPUTS.index


def law(c: interface.Inputs) -> dict:
    """The robust law of the module docstring, on the controller interface's signals."""
    p = {n: c.parameter(n, v) for n, v in PARAMETERS.items()}
    KP, KD, KI = ([c.gains[k][n] for n in signals.OUTPUTS] for k in ("K_P", "K_D", "K_I"))
    KI[_I("xbar")] = KI[_I("ybar")] = 0.0     # the pair's integrals: replaced by the load's (below)
    KP, KD, KI = (ca.vertcat(*g) for g in (KP, KD, KI))
    y, yd = c.y.vector, c.ydot.vector
    sigma = c.carried                  # the ground phases' signal: 0 on the ground, 1 hanging
    # on the ground (1 - sigma) the pair's position command is over the load where it rests
    w_air = 1 - p["ground_hold_over_load"] * (1 - sigma)
    yc, ycd, ycdd = (list(ca.vertsplit(n.vector)) for n in (c.yc, c.ycd, c.ycdd))
    for pair, off, x4 in (("xbar", "x4_minus_xbar", "x4"), ("ybar", "y4_minus_ybar", "y4")):
        k = _I(pair)
        yc[k] = w_air * yc[k] + (1 - w_air) * (c.x[x4] - c.yc[off])
        ycd[k], ycdd[k] = w_air * ycd[k], w_air * ycdd[k]
    yc, ycd, ycdd = ca.vertcat(*yc), ca.vertcat(*ycd), ca.vertcat(*ycdd)
    v = feedback.outer_loop(y, yd, c.xi.vector, yc, ycd, ycdd, KP, KD, KI,
                            ca.vertcat(p["swing_along_per_s"], p["swing_across_per_s"]), c.x["psi3"])
    extra = [0.0] * signals.NY
    speed = ca.sqrt(c.ycd["xbar"] ** 2 + c.ycd["ybar"] ** 2)
    gate = ca.if_else(speed < p["load_integral_below_fps"], 1.0, 0.0) * sigma
    for axis, pair, off in (("x", "xbar", "x4_minus_xbar"), ("y", "ybar", "y4_minus_ybar")):
        e_load = c.yc[pair] + c.yc[off] - c.y[pair] - c.y[off]        # the load's own error (ft)
        li = c.state(f"load_integral_{axis}")                          # ft s
        c.update(f"load_integral_{axis}", li + c.dt * gate * e_load)
        extra[_I(pair)] = p["load_ki"] * li
    for n in ("psi1", "psi2"):
        extra[_I(n)] = p["heading_kp"] * (c.yc[n] - c.y[n]) + p["heading_ki"] * c.xi[n]
    v = v + ca.vertcat(*extra)
    # the observer's state z and its estimate
    z = ca.vertcat(*[c.state(f"dob_z_{n}") for n in signals.OUTPUTS])
    L = p["dob_bandwidth_rad_s"]
    rate_err = yd - c.ycd.vector
    d_hat = z + L * rate_err
    # ground_reset_offset_observer (default off, PARAMETERS): on the ground the load's offset
    # channels' estimate enters by sigma
    on_load = [1.0] * signals.NY
    for k in signals.LOAD_OFFSETS:
        on_load[k] = 1 - p["ground_reset_offset_observer"] * (1 - sigma)
    on_load = ca.vertcat(*on_load)
    d_used = on_load * d_hat
    u_out = feedback.least_squares(c.D, v - c.fstar - p["dob_gain"] * d_used, c.weights.vector)
    u = ca.fmin(ca.fmax(c.u_sas.vector + u_out, c.u_min.vector), c.u_max.vector)
    a_pred = c.fstar + ca.mtimes(c.D, u - c.u_sas.vector)      # the nominal model's y''
    z_next = z + c.dt * (-L * z - L * (L * rate_err + a_pred - c.ycdd.vector))
    # ... and their observer restarts from a zero estimate while the bridle is slack
    # (z = -L (y' - yc'): d^ = 0), blended by sigma so it runs as before once the load hangs
    # (off: on_load = 1, the observer as without a ground)
    z_next = on_load * z_next + (1 - on_load) * (-L * rate_err)
    for k, n in enumerate(signals.OUTPUTS):
        c.update(f"dob_z_{n}", z_next[k])
    return {"u": u, "v": v - p["dob_gain"] * d_used}


def controller(parameters: dict | None = None) -> interface.Controller:
    """kind robust as a Controller; parameters: PARAMETERS by name (mission.controller.parameters)."""
    parameters = dict(parameters or {})
    for n, val in parameters.items():
        if n in PARAMETERS and not val >= 0:
            raise ConfigError(f"mission.controller.parameters.{n}: expected a number >= 0, got {val!r}")
    return interface.Controller(law, kind="robust", name="robust", parameters=parameters,
                                source=Path(__file__).read_bytes(), origin="twinlift.control.robust")
