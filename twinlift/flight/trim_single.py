"""Trim of one UH-60A in steady level flight, optionally against an external force.

Unknowns: the four blade angles ``u = (theta0, A1s, B1s, theta0TR)`` and two attitude angles.
Equations: the six body-axis force and moment balances at the c.g. with gravity,

    F_aero(vb, 0, u, z(u)) + W (-sin th, cos th sin ph, cos th cos ph) + F_ext,b = 0,
    M_aero(vb, 0, u, z(u)) + r_ext x F_ext,b = 0,

with the quasi-steady rotor state ``z(u)`` (:func:`twinlift.aero.uh60.rotor_state`), zero body
rates and flight along the inertial x axis at airspeed ``V`` (no wind). Two attitude modes:

* ``"bank"``: unknowns pitch ``theta`` and roll ``phi``, heading along the flight path
  (``psi = 0``; body velocity ``V (cos th, sin th sin ph, sin th cos ph)``). Used for hover and
  low speed, where TM-85890 Table 4 lists non-zero roll.
* ``"sideslip"``: unknowns ``theta`` and sideslip ``beta`` with wings level (``phi = 0``, heading
  ``psi = -beta``; body velocity ``V (cos b cos th, sin b, cos b sin th)``). Table 4 lists
  ``phi = 0`` from 60 kt up, which suggests this kind of trim there.
* ``"auto"``: ``"bank"`` below 60 kt, ``"sideslip"`` from 60 kt up.

Solved with CasADi's Newton rootfinder on the exact Jacobian. A trim whose residual max-norm
exceeds 1e-8 (lb, ft lb), or (unless ``enforce_limits=False``) whose blade angles lie beyond the
paper's Table 2 limits, raises :class:`TrimError` naming each equation's residual and the
controls at or beyond the limits. (The linear-lift rotor has no stall, so an absurd weight
"trims" at absurd controls; the limits check turns that into a failure.)
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field

import casadi as ca
import numpy as np

from ..aero import controls, uh60
from ..errors import TrimError
from ..aero import frames as fr

EQUATIONS = ("X force", "Y force", "Z force", "L roll moment", "M pitch moment", "N yaw moment")
"""Names of the six trim equations (body axes at the c.g.; lb, lb, lb, ft lb, ft lb, ft lb)."""
UNKNOWN_CONTROLS = ("theta0", "A1s", "B1s", "theta0TR")
RESIDUAL_TOL = 1e-8
"""Largest acceptable residual of any trim equation (lb or ft lb)."""
AUTO_SIDESLIP_KT = 60.0
"""``mode="auto"`` trims wings level with free sideslip from this airspeed up (kt)."""


@dataclass
class TrimResult:
    """A converged trim. Angles in degrees, sticks in inches (TM senses: longitudinal + aft)."""

    airspeed_kt: float
    mode: str
    phi_deg: float
    theta_deg: float
    beta_deg: float
    theta0_deg: float
    A1s_deg: float
    B1s_deg: float
    theta0TR_deg: float
    delta_c_in: float
    delta_e_in: float
    delta_a_in: float
    delta_p_in: float
    delta_c_in_nopba: float
    delta_e_in_nopba: float
    delta_a_in_nopba: float
    delta_p_in_nopba: float
    pba_in: float
    a0_deg: float
    a1_deg: float
    b1_deg: float
    a1TR_deg: float
    b1TR_deg: float
    thrust_lb: float
    thrust_tr_lb: float
    power_hp_mr: float
    power_hp_tr: float
    power_hp_total: float
    mu: float
    lambda_mr: float
    vi_fps: float
    i_HS_deg: float
    residual_max: float
    residuals: dict = field(default_factory=dict)
    at_limits: list = field(default_factory=list)

    def as_dict(self):
        return asdict(self)


def _attitude(mode, x4, x5):
    """(phi, theta, psi) from the two attitude unknowns."""
    if mode == "bank":
        return x5, x4, 0.0
    return 0.0, x4, -x5


def _freeze(P):
    return tuple(sorted((k, float(v)) for k, v in P.items()))


@functools.lru_cache(maxsize=32)
def _functions(frozen_P, mode):
    """CasADi residual function ``g(x, p)`` and its rootfinder for one parameter set and mode.

    ``x = (theta0, A1s, B1s, theta0TR, theta, phi|beta)`` rad; ``p = (V ft/s, F_ext NED (3) lb,
    r_ext body (3) ft)``.
    """
    P = dict(frozen_P)
    rho = P["rho"]
    x = ca.SX.sym("x", 6)
    p = ca.SX.sym("p", 10)
    V, f_ned, r_ext, w_ned = p[0], [p[1], p[2], p[3]], [p[4], p[5], p[6]], [p[7], p[8], p[9]]
    u = [x[0], x[1], x[2], x[3]]
    phi, theta, psi = _attitude(mode, x[4], x[5])
    C = fr.dcm_body_from_ned(phi, theta, psi)
    # velocity relative to the air, body axes: ground velocity V along x minus the wind
    vb = [C[i][0] * V - sum(C[i][j] * w_ned[j] for j in range(3)) for i in range(3)]
    om = [0.0, 0.0, 0.0]
    z = uh60.rotor_state(vb, om, u, P, rho)
    F, M = uh60.wrench(vb, om, u, z, P, rho)
    W = P["weight"]
    grav = [C[i][2] * W for i in range(3)]
    f_ext = [sum(C[i][j] * f_ned[j] for j in range(3)) for i in range(3)]
    m_ext = fr.cross(r_ext, f_ext)
    res = ca.vertcat(*[F[i] + grav[i] + f_ext[i] for i in range(3)], *[M[i] + m_ext[i] for i in range(3)])
    g = ca.Function("trim_residual", [x, p], [res])
    diag = uh60.diagnostics(vb, om, u, z, P, rho)
    names = sorted(diag)
    dfun = ca.Function("trim_diagnostics", [x, p], [ca.vertcat(*[diag[k] for k in names]), ca.vertcat(*vb)])
    solver = ca.rootfinder("trim", "newton", g, {"abstol": 1e-10, "abstolStep": 1e-14, "max_iter": 60,
                                                 "show_eval_warnings": False,
                                                 "error_on_fail": False})
    return g, dfun, names, solver


def default_guess(airspeed_kt, mode):
    """Starting point (rad) for the Newton iteration, a rough UH-60 trim at 16,400 lb."""
    v = float(airspeed_kt)
    deg = math.pi / 180
    theta0 = 22.0 - 0.09 * v + 0.0007 * v * v
    return np.array([theta0, -1.0, 1.5 + 0.045 * v, 24.0 - 0.09 * v, 4.5 - 0.03 * v,
                     -2.0 if mode == "bank" else 2.0]) * deg


def _limits_report(u_rad, P):
    """``(at_or_beyond, beyond)``: messages for controls within 1e-9 rad of a limit or past it."""
    lo, hi = controls.control_limits(P)
    out, beyond = [], []
    for name, val, a, b in zip(UNKNOWN_CONTROLS, u_rad, lo, hi):
        if val <= a + 1e-9:
            out.append(f"{name} = {math.degrees(val):.2f} deg at/below limit {math.degrees(a):.1f}")
        elif val >= b - 1e-9:
            out.append(f"{name} = {math.degrees(val):.2f} deg at/above limit {math.degrees(b):.1f}")
        else:
            continue
        if val < a - 1e-9 or val > b + 1e-9:
            beyond.append(out[-1])
    return out, beyond


def _newton(solver, g, x0, pvec):
    """One Newton solve from ``x0``: ``(x, residual max-norm)`` (inf if it broke down)."""
    try:
        x = np.array(solver(x0, pvec)).ravel()
    except RuntimeError:
        x = np.asarray(x0, float)
    res = np.array(g(x, pvec)).ravel()
    ok = np.all(np.isfinite(res)) and np.all(np.isfinite(x))
    return x, (float(np.max(np.abs(res))) if ok else float("inf"))


def _pvec(airspeed_kt, force_ned, point_body, wind_ned):
    return np.concatenate([[airspeed_kt * fr.KT], np.asarray(force_ned, float), np.asarray(point_body, float),
                           np.asarray(wind_ned, float)])


def wind_vector(wind_kt: float, wind_from_deg: float) -> np.ndarray:
    """Inertial air velocity (ft/s) of a wind of wind_kt coming from wind_from_deg (from the
    flight direction x toward y; 0 = a headwind)."""
    chi = math.radians(wind_from_deg)
    return -wind_kt * fr.KT * np.array([math.cos(chi), math.sin(chi), 0.0])


def _starts(P, airspeed_kt, force_ned, point_body, mode, guess, wind_ned=(0.0, 0.0, 0.0)):
    """Starting points tried in turn: the given guess or the default one; for the sideslip mode
    then the blade angles and pitch of a bank-mode trim at the same condition with sideslip
    guesses of 2, 8, 15 and -5 deg (wings-level trims can need large sideslip)."""
    relative = float(np.linalg.norm(np.array([airspeed_kt * fr.KT, 0.0, 0.0]) - np.asarray(wind_ned, float))) / fr.KT
    yield default_guess(relative, mode) if guess is None else np.asarray(guess, float)
    if mode != "sideslip":
        return
    g, _, _, solver = _functions(_freeze(P), "bank")
    pvec = _pvec(airspeed_kt, force_ned, point_body, wind_ned)
    xb, rb = _newton(solver, g, default_guess(relative, "bank"), pvec)
    base = xb if rb <= RESIDUAL_TOL else default_guess(relative, mode)
    for beta_deg in (2.0, 8.0, 15.0, -5.0):
        yield np.concatenate([base[:5], [math.radians(beta_deg)]])


def trim_wrench(P=None, airspeed_kt=0.0, force_ned=(0.0, 0.0, 0.0), point_body=(0.0, 0.0, 0.0),
                mode="bank", guess=None, enforce_limits=True, wind_ned=(0.0, 0.0, 0.0)) -> TrimResult:
    """Trim one helicopter in level flight against an external force.

    Parameters
    ----------
    P : dict, optional
        UH-60 parameters (:func:`twinlift.aero.uh60.load_params`); ``P["rho"]`` slug/ft^3 and
        ``P["weight"]`` lb are used.
    airspeed_kt : float
        Airspeed along the inertial x axis, kt (no wind).
    force_ned : 3 floats
        External force on the helicopter in inertial axes (x north = flight direction, z down), lb;
        e.g. ``(0, 0, 12300)`` for a vertical cable pulling down with 12,300 lb.
    point_body : 3 floats
        Its point of application from the c.g., body axes, ft; e.g. ``(0, 0, h)`` for an
        attachment ``h`` below the c.g. (paper Table 1).
    mode : {"bank", "sideslip", "auto"}
        Attitude unknowns (module docstring).
    guess : 6 floats, optional
        Start ``(theta0, A1s, B1s, theta0TR, theta, phi|beta)`` in rad.
    enforce_limits : bool
        Treat a converged trim with blade angles beyond the paper's Table 2 limits as a failure.

    Returns
    -------
    TrimResult

    Raises
    ------
    TrimError
        If the residual max-norm after the Newton iteration exceeds :data:`RESIDUAL_TOL`, or
        (``enforce_limits``) a blade angle lies beyond its limit.
    """
    P = uh60.load_params() if P is None else P
    if mode == "auto":
        mode = "sideslip" if airspeed_kt >= AUTO_SIDESLIP_KT else "bank"
    if mode not in ("bank", "sideslip"):
        raise ValueError(f"mode must be 'bank', 'sideslip' or 'auto', got {mode!r}")
    g, dfun, names, solver = _functions(_freeze(P), mode)
    pvec = _pvec(airspeed_kt, force_ned, point_body, wind_ned)
    x, rmax = None, float("inf")
    for x0 in _starts(P, airspeed_kt, force_ned, point_body, mode, guess, wind_ned):
        x_try, r_try = _newton(solver, g, x0, pvec)
        if x is None or r_try < rmax:
            x, rmax = x_try, r_try
        if rmax <= RESIDUAL_TOL:
            break
    res = np.array(g(x, pvec)).ravel()
    residuals = {n: float(r) for n, r in zip(EQUATIONS, res)}
    controls_deg = {n: math.degrees(v) for n, v in zip(UNKNOWN_CONTROLS, x[:4])}
    at_limits, beyond = _limits_report(x[:4], P)
    converged = rmax <= RESIDUAL_TOL
    if not converged or (enforce_limits and beyond):
        if converged:
            head = (f"UH-60 trim at {airspeed_kt:g} kt ({mode} mode) converged (residual max-norm {rmax:.3g}) "
                    "but with controls beyond the limits (paper Table 2)")
        else:
            head = f"UH-60 trim failed at {airspeed_kt:g} kt ({mode} mode): residual max-norm {rmax:.3g} > {RESIDUAL_TOL:g}"
        raise TrimError(head, residuals, controls_deg, at_limits)
    dv, vb = dfun(x, pvec)
    d = dict(zip(names, np.array(dv).ravel()))
    theta, att = float(x[4]), float(x[5])
    phi = att if mode == "bank" else 0.0
    speed = math.sqrt(sum(float(v) ** 2 for v in np.array(vb).ravel()))
    beta = math.asin(float(vb[1]) / speed) if speed > 1e-6 else 0.0
    pba = float(controls.pba_steady(theta, 0.0, max(float(vb[0]), 0.0) / fr.KT, P))
    st = controls.blade_to_stick(x[:4], P, pba_in=pba)
    st0 = controls.blade_to_stick(x[:4], P)
    return TrimResult(
        airspeed_kt=float(airspeed_kt), mode=mode,
        phi_deg=math.degrees(phi), theta_deg=math.degrees(theta), beta_deg=math.degrees(beta),
        theta0_deg=math.degrees(x[0]), A1s_deg=math.degrees(x[1]), B1s_deg=math.degrees(x[2]),
        theta0TR_deg=math.degrees(x[3]),
        delta_c_in=st[0], delta_e_in=st[1], delta_a_in=st[2], delta_p_in=st[3],
        delta_c_in_nopba=st0[0], delta_e_in_nopba=st0[1], delta_a_in_nopba=st0[2], delta_p_in_nopba=st0[3],
        pba_in=pba,
        a0_deg=d["a0_deg"], a1_deg=d["a1_deg"], b1_deg=d["b1_deg"], a1TR_deg=d["a1TR_deg"], b1TR_deg=d["b1TR_deg"],
        thrust_lb=d["thrust_lb"], thrust_tr_lb=d["thrust_tr_lb"],
        power_hp_mr=d["power_hp_mr"], power_hp_tr=d["power_hp_tr"], power_hp_total=d["power_hp_total"],
        mu=d["mu"], lambda_mr=d["lambda"], vi_fps=d["vi_fps"], i_HS_deg=d["i_HS_deg"],
        residual_max=rmax, residuals=residuals, at_limits=at_limits,
    )


def trim_single(airspeed_kt, P=None, mode="auto", guess=None, enforce_limits=True, wind_kt: float = 0.0,
                wind_from_deg: float = 0.0) -> TrimResult:
    """Trim one UH-60A in steady level flight at ground speed ``airspeed_kt`` along x in a
    steady wind of ``wind_kt`` from ``wind_from_deg`` (0 = a headwind), no external force;
    see :func:`trim_wrench`. Only the velocity relative to the air matters: hovering in a 20 kt
    headwind is flying 20 kt in still air."""
    if mode == "auto":
        rel = np.array([airspeed_kt, 0.0, 0.0]) - wind_vector(wind_kt, wind_from_deg) / fr.KT
        mode = "sideslip" if float(np.linalg.norm(rel)) >= AUTO_SIDESLIP_KT else "bank"
    return trim_wrench(P, airspeed_kt=airspeed_kt, mode=mode, guess=guess, enforce_limits=enforce_limits,
                       wind_ned=wind_vector(wind_kt, wind_from_deg))
