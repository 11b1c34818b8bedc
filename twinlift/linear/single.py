"""Linearization of one UH-60A about a trim, and the SAS loop of paper Eq. 44 closed on it.

One helicopter as a 6-DOF rigid body (flat earth, inertial z down, no wind) with the quasi-steady
aerodynamics of :mod:`twinlift.aero.uh60` (``wrench(vb, om, u, rotor_state(vb, om, u))``), gravity,
and optionally a constant external force fixed in *inertial* axes applied at a point fixed in the
body (the twin-lift cable load: 12,300 lb straight down at ``h = 3.6`` ft below the c.g.).

State ``x = (u, v, w, p, q, r, phi, theta, psi)``: body-axis c.g. velocity (ft/s; x forward,
y right, z down), body rates (rad/s), z-y-x Euler angles (rad). Inputs either the blade angles
``u = (theta0, A1s, B1s, theta0TR)`` (rad, paper Eq. 36) or the cockpit sticks
``delta = (delta_c, delta_e, delta_a, delta_p)`` (in, TM-85890 senses: collective + up,
longitudinal + aft, lateral + right, pedal + right) through ``u = L delta + b`` (paper Eq. 45,
:func:`twinlift.aero.uh60.mixing`, without the rate cross-feeds and the pitch bias actuator, as in
:mod:`twinlift.control.sas`).

Equations (``J`` the inertia tensor with the product of inertia ``Ixz = int x z dm`` of TM-85890,
tensor element ``-Ixz``)::

    m (du/dt + q w - r v) = X_a - W sin(theta)              + X_ext
    m (dv/dt + r u - p w) = Y_a + W cos(theta) sin(phi)     + Y_ext
    m (dw/dt + p v - q u) = Z_a + W cos(theta) cos(phi)     + Z_ext
    J domega/dt + omega x (J omega) = M_a + r_ext x F_ext,b
    dphi/dt = p + (q sin(phi) + r cos(phi)) tan(theta)
    dtheta/dt = q cos(phi) - r sin(phi)
    dpsi/dt = (q sin(phi) + r cos(phi)) / cos(theta)

Jacobians are CasADi's (exact for the model). Everything is in rad, rad/s, ft/s, ft, lb, slug.

The package offers it as ``twinlift.linear.linearize_helicopter`` (a
:class:`HelicopterLinearization`, with ``ss()``); its modes are ``twinlift.linear.modes(lin)``
(one :class:`~twinlift.linear.modal.Mode` class for this model and the twin-lift system).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .. import vocabulary
from ..aero import frames as fr

from ..control import sas as sas_law
from ..aero import uh60
from ..control.sas import GAIN_NAMES
from ..flight.trim_single import TrimResult, trim_wrench
from . import modal
from .modal import GROUPS, Mode  # noqa: F401  (the old names twinlift.linearize.GROUPS, .Mode)

STATE_NAMES = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi")
"""State order of the linear model (ft/s, rad/s, rad)."""
ROTOR_MODELS = vocabulary.ROTOR_MODELS
"""``quasi_steady``: the rotor of :func:`twinlift.aero.uh60.rotor_state`; ``dynamic``: the main
rotor's Pitt-Peters inflow and tip-path-plane flapping as states
(:func:`twinlift.aero.uh60.main_rotor_dynamics`); the words of twinlift.vocabulary."""
DYNAMIC_STATE_NAMES = STATE_NAMES + uh60.ROTOR_DYNAMIC_STATES
"""State order with the dynamic rotor: then (lambda0, lambda1s, lambda1c) (-, + down) and (a1, b1) (rad)."""
STATE_UNITS = ("ft/s", "ft/s", "ft/s", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad")
BLADE_INPUT_NAMES = ("theta0", "A1s", "B1s", "theta0TR")
"""Blade-angle inputs (rad), paper Eq. 36."""
STICK_INPUT_NAMES = ("delta_c", "delta_e", "delta_a", "delta_p")
"""Cockpit inputs (in), paper Eq. 45 / TM-85890 senses."""

#: one unit of each state when mode shapes are compared (twinlift.linear.modal.unit: 1 ft/s of
#: velocity ~ 1 deg/s of rate ~ 1 deg of attitude; with the dynamic rotor an inflow ratio of
#: 0.01 and 1 deg of flapping)
MODE_SCALE = np.array([modal.unit(n) for n in STATE_NAMES])
DYNAMIC_MODE_SCALE = np.array([modal.unit(n) for n in DYNAMIC_STATE_NAMES])


def rigid_body_rhs(x, F, M, mass, Ixx, Iyy, Izz, Ixz):
    """6-DOF flat-earth rigid-body derivative ``dx/dt`` (CasADi column of 9).

    ``x`` state (:data:`STATE_NAMES`); ``F`` (lb) and ``M`` (ft lb, about the c.g.) the *total*
    body-axis force and moment (gravity included in ``F``); ``mass`` slug; inertias slug ft^2 with
    ``Ixz = int x z dm`` the product of inertia (tensor element ``-Ixz``).
    """
    u, v, w, p, q, r, phi, theta, _psi = (x[i] for i in range(9))
    du = F[0] / mass - q * w + r * v
    dv = F[1] / mass - r * u + p * w
    dw = F[2] / mass - p * v + q * u
    # J omega_dot = M - omega x (J omega), J = [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]]
    hx, hy, hz = Ixx * p - Ixz * r, Iyy * q, Izz * r - Ixz * p
    rx = M[0] - (q * hz - r * hy)
    ry = M[1] - (r * hx - p * hz)
    rz = M[2] - (p * hy - q * hx)
    det = Ixx * Izz - Ixz * Ixz
    dp = (Izz * rx + Ixz * rz) / det
    dq = ry / Iyy
    dr = (Ixz * rx + Ixx * rz) / det
    sf, cf, tt, ct = ca.sin(phi), ca.cos(phi), ca.tan(theta), ca.cos(theta)
    dphi = p + (q * sf + r * cf) * tt
    dtheta = q * cf - r * sf
    dpsi = (q * sf + r * cf) / ct
    return ca.vertcat(du, dv, dw, dp, dq, dr, dphi, dtheta, dpsi)


def helicopter_rhs(x, u, P, force_ned=(0.0, 0.0, 0.0), point_body=(0.0, 0.0, 0.0), rotor_model="quasi_steady"):
    """``dx/dt`` (CasADi) of one UH-60A for blade angles ``u`` (rad).

    Quasi-steady aerodynamics ``uh60.wrench(vb, om, u, uh60.rotor_state(vb, om, u))`` with ``vb``
    the body velocity (no wind), gravity ``P["weight"]`` (lb, mass ``weight / g``), inertias
    ``P["Ixx"], P["Iyy"], P["Izz"], P["Ixz"]`` (TM-85890 Table 1 in ``uh60.yaml``), plus the
    external force ``force_ned`` (lb, inertial axes, constant: it keeps its inertial direction
    when the body rotates) applied at ``point_body`` (ft from the c.g., body axes).
    ``rotor_model="dynamic"``: ``x`` has 14 entries (:data:`DYNAMIC_STATE_NAMES`), the last five
    the main rotor's states, whose derivatives follow the body's.
    """
    vocabulary.check("rotor_model", rotor_model, ROTOR_MODELS)
    rho = P["rho"]
    vb = [x[0], x[1], x[2]]
    om = [x[3], x[4], x[5]]
    if rotor_model == "dynamic":
        rs = x[9:14]
        r_dot, z = uh60.main_rotor_dynamics(vb, om, u, rs, P, rho)
        Fa, Ma = uh60.wrench(vb, om, u, z, P, rho, harmonics=(rs[1], rs[2]))
    else:
        z = uh60.rotor_state(vb, om, u, P, rho)
        Fa, Ma = uh60.wrench(vb, om, u, z, P, rho)
    C = fr.dcm_body_from_ned(x[6], x[7], x[8])
    W = P["weight"]
    f_ext = [sum(C[i][j] * force_ned[j] for j in range(3)) for i in range(3)]
    rx, ry, rz = point_body
    m_ext = [ry * f_ext[2] - rz * f_ext[1], rz * f_ext[0] - rx * f_ext[2], rx * f_ext[1] - ry * f_ext[0]]
    F = [Fa[i] + C[i][2] * W + f_ext[i] for i in range(3)]
    M = [Ma[i] + m_ext[i] for i in range(3)]
    body = rigid_body_rhs(x, F, M, P["weight"] / P["g"], P["Ixx"], P["Iyy"], P["Izz"], P["Ixz"])
    return ca.vertcat(body, r_dot) if rotor_model == "dynamic" else body


def _freeze(P):
    return tuple(sorted((k, float(v)) for k, v in P.items()))


@functools.lru_cache(maxsize=16)
def _functions(frozen_P, force_ned, point_body, rotor_model="quasi_steady"):
    """CasADi ``f(x, u)`` and its Jacobians ``(A(x, u), B(x, u))`` for one parameter set and load."""
    P = dict(frozen_P)
    x = ca.SX.sym("x", len(DYNAMIC_STATE_NAMES) if rotor_model == "dynamic" else len(STATE_NAMES))
    u = ca.SX.sym("u", 4)
    f = helicopter_rhs(x, [u[i] for i in range(4)], P, force_ned, point_body, rotor_model)
    fun = ca.Function("heli_rhs", [x, u], [f])
    jac = ca.Function("heli_jac", [x, u], [ca.jacobian(f, x), ca.jacobian(f, u)])
    return fun, jac


def rhs_function(P=None, force_ned=(0.0, 0.0, 0.0), point_body=(0.0, 0.0, 0.0)) -> ca.Function:
    """CasADi ``f(x (9), u (4, rad)) -> dx/dt`` of :func:`helicopter_rhs` (cached)."""
    P = uh60.load_params() if P is None else P
    return _functions(_freeze(P), tuple(map(float, force_ned)), tuple(map(float, point_body)))[0]


@dataclass
class HelicopterLinearization:
    """``dx/dt = A dx + B du`` about the trim ``(x0, u0)``; the outputs are the states
    (``C = I``, ``D = 0``: :meth:`ss`).

    ``A`` (9x9), ``B`` (9x4) numpy; ``inputs`` ``"blade"`` (``B`` per rad of blade angle) or
    ``"stick"`` (per inch); ``B_blade`` always per rad and ``B_stick = B_blade L`` per inch;
    ``x0`` trim state, ``u0`` trim blade angles (rad); ``L`` mixing (rad/in); ``trim`` the
    :class:`~twinlift.flight.trim_single.TrimResult`; ``f0`` = ``f(x0, u0)`` (should be ~0); ``P`` the
    UH-60 parameters used; ``force_ned`` (lb), ``point_body`` (ft) the external force.
    """

    A: np.ndarray
    B: np.ndarray
    state_names: tuple
    input_names: tuple
    inputs: str
    B_blade: np.ndarray
    B_stick: np.ndarray
    L: np.ndarray
    x0: np.ndarray
    u0: np.ndarray
    f0: np.ndarray
    trim: TrimResult
    P: dict
    force_ned: tuple = (0.0, 0.0, 0.0)
    point_body: tuple = (0.0, 0.0, 0.0)

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def C(self) -> np.ndarray:
        """The outputs are the states: the identity (n x n)."""
        return np.eye(self.n_states)

    @property
    def D(self) -> np.ndarray:
        return np.zeros((self.n_states, self.B.shape[1]))

    @property
    def output_names(self) -> tuple:
        return tuple(self.state_names)

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    def ss(self, name: str | None = None):
        """A control.StateSpace (python-control, continuous) with named states, inputs and
        outputs (the outputs are the states)."""
        import control
        return control.ss(self.A, self.B, self.C, self.D, states=list(self.state_names),
                          inputs=list(self.input_names), outputs=list(self.output_names),
                          name=name or f"uh60_{self.inputs}")


#: the old name (twinlift.linearize.Linearization)
Linearization = HelicopterLinearization


def trim_state(trim: TrimResult) -> tuple[np.ndarray, np.ndarray]:
    """``(x0 (9), u0 (4, rad))`` of a trim from :func:`twinlift.flight.trim_single.trim_wrench`.

    Flight along the inertial x axis: ``psi = 0`` (bank mode) or ``-beta`` (sideslip mode),
    body velocity ``C_bn (V, 0, 0)``, rates zero.
    """
    phi, theta = math.radians(trim.phi_deg), math.radians(trim.theta_deg)
    psi = 0.0 if trim.mode == "bank" else -math.radians(trim.beta_deg)
    V = trim.airspeed_kt * 1852.0 / (0.3048 * 3600.0)
    C = np.array(ca.DM(ca.vertcat(*[ca.horzcat(*row) for row in fr.dcm_body_from_ned(phi, theta, psi)])))
    vb = C[:, 0] * V
    x0 = np.array([vb[0], vb[1], vb[2], 0.0, 0.0, 0.0, phi, theta, psi])
    u0 = np.radians([trim.theta0_deg, trim.A1s_deg, trim.B1s_deg, trim.theta0TR_deg])
    return x0, u0


def linearize_helicopter(P=None, airspeed_kt=0.0, force_ned=(0.0, 0.0, 0.0), point_body=(0.0, 0.0, 0.0),
                         inputs="blade", trim: TrimResult | None = None, mode="bank",
                         rotor_model="quasi_steady") -> HelicopterLinearization:
    """Linearize one helicopter about its trim (hover by default).

    Parameters
    ----------
    P : dict, optional
        UH-60 parameters (:func:`twinlift.aero.uh60.load_params`).
    airspeed_kt : float
        Trim airspeed along the inertial x axis, kt.
    force_ned, point_body : 3 floats
        Constant external force (lb, inertial NED axes) and its body-fixed point of application
        (ft from the c.g., body axes), e.g. ``(0, 0, 12300)`` at ``(0, 0, 3.6)`` for the twin-lift
        cable load of paper Table 2 (a force that stays vertical).
    inputs : {"blade", "stick"}
        Whether ``B`` is per rad of ``(theta0, A1s, B1s, theta0TR)`` or per inch of
        ``(delta_c, delta_e, delta_a, delta_p)``.
    trim : TrimResult, optional
        A trim to use instead of computing one with
        :func:`~twinlift.flight.trim_single.trim_wrench` (same ``P``, force and point).
    mode : {"bank", "sideslip", "auto"}
        Trim mode passed to ``trim_wrench``.
    rotor_model : {"quasi_steady", "dynamic"}
        :data:`ROTOR_MODELS`. The dynamic rotor's trim is the quasi-steady trim with its steady
        state (the steady inflow gradient with the moment forcing,
        :func:`twinlift.aero.uh60.dynamic_steady_params`), with the rotor states of
        :func:`twinlift.aero.uh60.rotor_dynamic_state`; the state is then
        :data:`DYNAMIC_STATE_NAMES` (``twinlift.linear.modes(lin)`` names its modes).
    """
    if inputs not in ("blade", "stick"):
        raise ValueError(f"inputs must be 'blade' or 'stick', got {inputs!r}")
    vocabulary.check("rotor_model", rotor_model, ROTOR_MODELS)
    P = uh60.load_params() if P is None else P
    force_ned = tuple(map(float, force_ned))
    point_body = tuple(map(float, point_body))
    P_trim = uh60.dynamic_steady_params(P) if rotor_model == "dynamic" else P
    if trim is None:
        trim = trim_wrench(P_trim, airspeed_kt=airspeed_kt, force_ned=force_ned, point_body=point_body, mode=mode)
    x0, u0 = trim_state(trim)
    names = STATE_NAMES
    if rotor_model == "dynamic":
        r0 = uh60.rotor_dynamic_state(list(x0[:3]), list(x0[3:6]), list(u0), P, P["rho"])
        x0 = np.concatenate([x0, np.array(ca.DM(r0)).ravel()])
        names = DYNAMIC_STATE_NAMES
    fun, jac = _functions(_freeze(P), force_ned, point_body, rotor_model)
    A, Bb = (np.array(m) for m in jac(x0, u0))
    f0 = np.array(fun(x0, u0)).ravel()
    L, _ = uh60.mixing(P)
    Bs = Bb @ L
    B, in_names = (Bb, BLADE_INPUT_NAMES) if inputs == "blade" else (Bs, STICK_INPUT_NAMES)
    return HelicopterLinearization(A=A, B=B, state_names=names, input_names=in_names, inputs=inputs,
                                   B_blade=Bb, B_stick=Bs, L=L, x0=x0, u0=u0, f0=f0, trim=trim, P=P,
                                   force_ned=force_ned, point_body=point_body)


#: the old name (twinlift.linearize.linearize); twinlift.linear.linearize is the twin-lift system's
linearize = linearize_helicopter


# ------------------------------------------------------------------------------------ SAS loop

def sas_gain_matrix(gains) -> np.ndarray:
    """``K`` (4x9) with ``d_delta = K dx`` (in per state unit): paper Eq. 44 without the clip.

    ``gains`` in the order :data:`twinlift.control.sas.GAIN_NAMES` = ``(K_w, K_q, K_theta, K_p, K_phi, K_r)``
    (in/(ft/s), in/(rad/s), in/rad, in/(rad/s), in/rad, in/(rad/s)). Same law as
    :func:`twinlift.control.sas.stick_perturbation`: ``d_delta_c = -K_w dw``, ``d_delta_e = -K_q dq -
    K_theta dtheta``, ``d_delta_a = -K_p dp - K_phi dphi``, ``d_delta_p = -K_r dr``.
    """
    g = dict(zip(GAIN_NAMES, np.asarray(gains, dtype=float).ravel()))
    if len(g) != 6:
        raise ValueError(f"need 6 gains {GAIN_NAMES}, got {len(g)}")
    ix = {n: i for i, n in enumerate(STATE_NAMES)}
    K = np.zeros((4, 9))
    K[0, ix["w"]] = -g["K_w"]
    K[1, ix["q"]] = -g["K_q"]
    K[1, ix["theta"]] = -g["K_theta"]
    K[2, ix["p"]] = -g["K_p"]
    K[2, ix["phi"]] = -g["K_phi"]
    K[3, ix["r"]] = -g["K_r"]
    return K


def close_sas(lin: HelicopterLinearization, gains) -> np.ndarray:
    """``A_cl = A + B_stick K`` (9x9): the SAS loop closed on the linear model (no authority clip)."""
    return lin.A + lin.B_stick @ sas_gain_matrix(gains)


# ------------------------------------------------------------------------------------ modes
# The mode analysis is twinlift.linear.modal (one Mode class for this model and the twin-lift
# system). The names below are this module's old ones (twinlift.linearize.modes, ...), kept for
# the documents and scripts that used them.

def modes(A, state_names=None, scale=None, ignore=None) -> list[Mode]:
    """twinlift.linear.modes (the function) of one helicopter: ``A`` a :class:`HelicopterLinearization` or its
    state matrix (e.g. :func:`close_sas`), whose state names are by default
    :data:`STATE_NAMES` (9 states) or :data:`DYNAMIC_STATE_NAMES` (14)."""
    if state_names is None and not hasattr(A, "state_names"):
        state_names = {len(STATE_NAMES): STATE_NAMES, len(DYNAMIC_STATE_NAMES): DYNAMIC_STATE_NAMES}.get(np.shape(A)[0])
    return modal.modes(A, state_names, scale, ignore)


def mode_table(mode_list, title=None) -> str:
    """twinlift.linear.table with one helicopter's columns (eigenvalue, mode, dominant state,
    zeta, omega_n, tau, period; eigenvalues to 3 digits), as docs/sas.md quotes them."""
    return modal.table(mode_list, title, modal.HELICOPTER_COLUMNS, 3)


def axis_shares(mode: Mode) -> dict:
    """The share of each of the model's groups in a mode (``mode.shares``)."""
    return dict(mode.shares)


primary_mode = modal.primary_mode
find_mode = modal.find


# ------------------------------------------------------------------------------------ sign check

#: perturbation of each SAS input used by :func:`sas_sign_check` (ft/s, rad/s, rad): small
#: enough to stay linear, large enough to be far above rounding
SIGN_CHECK_STEP = {"w": 1.0, "q": 0.02, "theta": 0.02, "p": 0.02, "phi": 0.02, "r": 0.02}
#: the acceleration each SAS term must oppose: heave w -> dw/dt, pitch q, theta -> dq/dt, ...
SIGN_CHECK_RESPONSE = {"w": "w", "q": "q", "theta": "q", "p": "p", "phi": "p", "r": "r"}


def sas_sign_check(lin: HelicopterLinearization, gains, P=None) -> dict:
    """Does each SAS term oppose its disturbance? Nonlinear check through :mod:`twinlift.control.sas`.

    For each SAS input ``s`` in ``w, q, theta, p, phi, r``: perturb the trim state by
    ``+SIGN_CHECK_STEP[s]``, compute the SAS stick with :func:`twinlift.control.sas.stick_perturbation`
    (only that gain non-zero, authority not reached), apply it as ``u0 + L d_delta`` and take the
    change of the nonlinear ``dx/dt`` (:func:`helicopter_rhs`) that the SAS input causes, in the
    component it must oppose (``dw/dt`` for ``w``, ``dq/dt`` for ``q`` and ``theta``, ``dp/dt`` for
    ``p`` and ``phi``, ``dr/dt`` for ``r``). Returns ``{s: (step, d_delta (4, in), response
    (ft/s^2 or rad/s^2), restoring (bool))}``; restoring means the response has the opposite sign
    to the step.
    """
    P = lin.P if P is None else P
    fun = rhs_function(P, lin.force_ned, lin.point_body)
    ix = {n: i for i, n in enumerate(STATE_NAMES)}
    gmap = {"w": "K_w", "q": "K_q", "theta": "K_theta", "p": "K_p", "phi": "K_phi", "r": "K_r"}
    g_all = dict(zip(GAIN_NAMES, np.asarray(gains, float)))
    out = {}
    for s, step in SIGN_CHECK_STEP.items():
        x = lin.x0.copy()
        x[ix[s]] += step
        only = [g_all[n] if n == gmap[s] else 0.0 for n in GAIN_NAMES]
        pick = [ix[n] for n in ("phi", "theta", "w", "p", "q", "r")]  # sas.stick_perturbation order
        dd = np.array(ca.DM(sas_law.stick_perturbation(x[pick], lin.x0[pick], only, ca.DM([1e3] * 4)))).ravel()
        k = ix[SIGN_CHECK_RESPONSE[s]]
        resp = float(np.array(fun(x, lin.u0 + lin.L @ dd)).ravel()[k] - np.array(fun(x, lin.u0)).ravel()[k])
        out[s] = (step, dd, resp, bool(resp * step < 0))
    return out
