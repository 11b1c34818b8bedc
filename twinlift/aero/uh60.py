"""UH-60A Black Hawk aerodynamics for the twin-lift model: the interface the rest of twinlift calls.

Model: NASA TM-84281 generic single-main-rotor helicopter with the UH-60A data and modifications of
NASA TM-85890, main-rotor flapping quasi-steady as in Prasad, Mittal & Schrage (Eqs. 36-41); see
``docs/uh60.md``. Components: main rotor (:mod:`.main_rotor`, :mod:`.rotor`), canted tail rotor
(:mod:`.tail_rotor`), fuselage (:mod:`.fuselage`), stabilator and fin (:mod:`.empennage`), cockpit
controls (:mod:`.controls`). Data with sources: ``data/uh60.yaml``.

Conventions. ``vb = (u, v, w)`` velocity of the c.g. relative to the air, body axes (x forward,
y right, z down), ft/s; ``om = (p, q, r)`` body rates, rad/s; ``u = (theta0, A1s, B1s, theta0TR)``
blade angles, rad (paper Eq. 36: root collective, lateral and longitudinal cyclic in shaft axes,
tail-rotor root collective); ``rho`` slug/ft^3. Forces lb, moments ft lb about the c.g., body axes,
gravity *not* included.

The lagged rotor state ``z`` (paper Eq. 41) holds everything computed from the lagged control
``u(t - dt)`` (see :data:`Z_NAMES`). For fixed ``z``, :func:`wrench` is affine in ``u`` (paper
Eq. 38); ``wrench(vb, om, u, rotor_state(vb, om, u, P, rho), P, rho)`` is the ordinary
quasi-steady model. All functions accept floats, numpy arrays and CasADi SX/MX (also for the
values of ``P``) and return CasADi expressions.

Options of issue 17 (``docs/uh60.md`` section 11; all off by default, and then the model is the
one above to the last bit, also with symbolic parameters): tip loss and induced-power factor
on both rotors (``mr_tip_loss``, ``tr_tip_loss``, ``mr_kappa``, ``tr_kappa``, ``kappa_in_inflow``),
GenHel's wake-skew interference factors at the stabilator and fin (``tail_wake_model``), GenHel's
stabilator lift and drag tables (``hs_surface_tables``, :func:`empennage.table_coefficients`), the
tail rotor's thrust-proportional coning and fin blockage (``tr_coning_deg_per_lb``,
``tr_blockage``, ``tr_blockage_kt``), and the steady inflow gradient (``mr_inflow_gradient``), with
the moment forcing of Pitt-Peters (``mr_inflow_moments``, issue 30: the dynamic rotor's steady
state, :func:`_full_steady_inflow`).
They are assembled here from the component modules' public functions (:func:`_lift_rotor`
explains how the tip loss reuses :mod:`.rotor`).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import casadi as ca

from .. import vocabulary
from ..io import tables
from ..errors import ConfigError

from . import controls, empennage, fuselage, main_rotor, rotor, tail_rotor
from . import frames as fr
from .controls import blade_to_stick, control_limits, mixing, pba_steady, stick_to_blade

UH60_YAML = Path(__file__).resolve().parent / "data" / "uh60.yaml"
RESOURCE = vocabulary.TABLES["uh60"]

#: entries of data/uh60.yaml that choose between equations (0 or 1), not numbers: those marked
#: ``option: true`` there (twinlift.vocabulary.model_options). A plant's values of these are part
#: of its structure (twinlift.model.structure.Plant.options), folded into its compiled code like
#: the cable model; changing one compiles once (docs/performance.md)
MODEL_OPTIONS = vocabulary.model_options()

#: the model options of the dynamic rotor's quasi-steady limit (its trim, its rest state, the
#: controller's design model against it): the steady state of Pitt-Peters with its skew and its
#: moment forcing (:func:`main_rotor_dynamics`, docs/uh60.md 11.7)
DYNAMIC_STEADY_OPTIONS = {"mr_inflow_gradient": 1.0, "mr_inflow_moments": 1.0}

Z_NAMES = [
    "a0",        # main-rotor coning, rad
    "a1",        # main-rotor longitudinal flapping, shaft axes, + aft tilt, rad
    "b1",        # main-rotor lateral flapping, shaft axes, + right tilt, rad
    "a1TR",      # tail-rotor flapping about its hub axes (x_T), rad
    "b1TR",      # tail-rotor flapping (y_T), rad
    "a0TR",      # tail-rotor coning (option P: the fixed precone), rad
    "lambda",    # main-rotor inflow ratio, + up through the disk
    "lambdaTR",  # tail-rotor inflow ratio
    "delta",     # main-rotor profile-drag coefficient (depends on C_T)
    "deltaTR",   # tail-rotor profile-drag coefficient
    "i_HS",      # stabilator incidence, rad (schedule uses the collective stick)
]
"""Entries of the lagged rotor state ``z`` returned by :func:`rotor_state`."""

A_SLICE = slice(0, 5)
"""``z[A_SLICE]`` = paper Eq. 40 flapping of one helicopter: (a0, a1, b1, a1TR, b1TR)."""

__all__ = [
    "UH60_YAML", "Z_NAMES", "A_SLICE", "load_params", "describe_params", "flapping", "rotor_state",
    "wrench", "wrench_and_power", "diagnostics", "AIR_POINTS", "mixing", "stick_to_blade", "blade_to_stick", "pba_steady", "control_limits",
]


def describe_params() -> dict:
    """``{name: {"value", "unit", "source"}}`` of every entry of ``data/uh60.yaml`` (a copy)."""
    return tables.read(RESOURCE)


def load_params(overrides: dict | None = None) -> dict:
    """UH-60A parameters ``name -> float`` from ``data/uh60.yaml``, with ``overrides`` applied.

    Override values are kept as given (floats or CasADi symbols). An unknown name raises
    ``twinlift.errors.UnknownNameError`` (a KeyError) with the closest known name suggested; a
    model option (:data:`MODEL_OPTIONS`) given as a number other than 0 or 1 a ConfigError.
    """
    P = tables.values(RESOURCE, overrides, what="UH-60 parameter")
    for name in MODEL_OPTIONS:
        v = P[name]
        if isinstance(v, (int, float)) and float(v) not in (0.0, 1.0):
            raise ConfigError(f"{name}: expected 0 or 1 (a model option: it chooses between equations; "
                              f"twinlift/aero/data/uh60.yaml), got {v:g}")
    _check_moments_option(P)
    return P


def _check_moments_option(P) -> None:
    """ConfigError when ``mr_inflow_moments`` is 1 and ``mr_inflow_gradient`` 0 (plain numbers):
    the moment forcing is part of the Pitt-Peters steady state that the gradient option switches on,
    and alone it would be ignored."""
    m, g = P["mr_inflow_moments"], P["mr_inflow_gradient"]
    if _is_number(m, 1.0) and _is_number(g, 0.0):
        raise ConfigError("mr_inflow_moments: 1 needs mr_inflow_gradient: 1 (the moment forcing is part "
                          "of the steady Pitt-Peters inflow that mr_inflow_gradient switches on; docs/uh60.md 11.7)")


def flapping(z):
    """Paper Eq. 40 entries of one helicopter, ``(a0, a1, b1, a1TR, b1TR)`` rad, from ``z``."""
    return z[A_SLICE]


def _forward_airspeed_kt(vb):
    """Forward airspeed sensed by the stabilator and PBA schedules (kt): ``max(u, 0)``."""
    return ca.fmax(vb[0], 0.0) / fr.KT


#: the points where a helicopter meets the air, in the order of ``wind`` arguments: main-rotor
#: hub, tail-rotor hub, fuselage reference point, stabilator, fin (twinlift.signals.HELI_AIR_POINTS)
AIR_POINTS = ("mr", "tr", "fus", "hs", "vf")


def _local(vb, wind):
    """Velocity relative to the local air of each component: ``vb - wind[k]`` (body axes).

    ``wind``: None (still air) or five body-axis air velocities (ft/s), one per
    :data:`AIR_POINTS`. Each component adds its own ``omega x r`` to its entry."""
    if wind is None:
        return {k: vb for k in AIR_POINTS}
    wind = list(wind)
    if len(wind) != len(AIR_POINTS):
        raise ValueError(f"wind must give {len(AIR_POINTS)} air velocities ({', '.join(AIR_POINTS)}), "
                         f"got {len(wind)}")
    return {k: fr.sub(vb, fr.components(w, f"wind[{k}]")) for k, w in zip(AIR_POINTS, wind)}


# ------------------------------------------------------------------------ options of issue 17
#
# Every option is written so that its default value reproduces the former arithmetic exactly:
# factors that are 1 multiply, terms that are 0 add, and model switches select the former
# expression with ``if_else``. x * 1.0 == x and x + 0.0 == x in IEEE arithmetic, so the defaults
# give the same bits as before also when the parameters are CasADi symbols (the twin-lift
# system's compiled functions take them as inputs). Where a parameter is a plain number at its
# default, the extra terms are not built at all.

def _is_number(x, value):
    """True if ``x`` is a plain number equal to ``value`` (not a CasADi expression)."""
    return isinstance(x, (int, float)) and float(x) == value


def _is_off(x):
    """True if the option ``x`` is zero as a plain number or as a constant CasADi scalar (a plant's
    folded option, system.Plant.aero): the branch it switches is then not built at all, where
    CasADi's folding of ``x * 0`` would not undo its Newton steps to the last bit."""
    if _is_number(x, 0.0):
        return True
    if isinstance(x, (ca.SX, ca.MX)) and x.is_scalar() and x.is_constant():
        return float(ca.evalf(x)) == 0.0
    return False


def _lift_rotor(kin, rd, B, twist_deg):
    """Kinematics and data of the *equivalent rotor* whose hinge-to-tip lift integrals are the
    tip-lossed ones of ``rd``: radius ``B R``, hinge offset ratio ``eps/B``, twist ``B theta_t``
    (per unit ``x' = r/(B R)``), Lock number ``B^4 gamma``, in-plane and normal advance ratios
    divided by ``B``, hub rates per ``Omega`` unchanged.

    Proof: with ``x = B x'`` the section velocities scale as ``u_T = B u_T'``, ``u_P = B u_P'``
    (``u_P'`` built from ``lambda/B``, ``mu/B``), so the lift per unit span ``1/2 rho a c
    (Omega R)^2 l = 1/2 rho a c (Omega B R)^2 l'`` is the same, and ``(gamma/2) int_eps^B (x - eps)
    l dx = (B^4 gamma/2) int_{eps/B}^1 (x' - eps') l' dx'``. The thrust, in-plane forces, torque and
    hub moments of :func:`rotor.loads` are dimensional and come out directly; only the profile
    drag, which also acts outboard of ``B R``, needs :func:`_outboard_profile`. For ``B = 1`` every
    scaling is an exact no-op. The twist is rebuilt from ``twist_deg`` (the rotor's ``*_twist_deg``)
    as ``(twist_deg B) DEG`` rather than ``rd.twist B``: CasADi folds the constant of ``DEG
    twist_deg`` into the quadrature node when that node is a plain number (tail rotor, hinge offset
    0), and a symbolic ``B`` between them would change the rounding.
    """
    kin_e = rotor.Kinematics(mux=kin.mux / B, muy=kin.muy / B, muz=kin.muz / B, pb=kin.pb, qb=kin.qb)
    eps = rd.eps if _is_number(rd.eps, 0.0) else rd.eps / B  # keep a plain zero plain (same graph)
    rd_e = rd._replace(radius=rd.radius * B, eps=eps, twist=(twist_deg * B) * fr.DEG, lock=rd.lock * B**4)
    return kin_e, rd_e


def _outboard_profile(kin, delta, rd, B, rho):
    """Profile-drag in-plane force (x_H, y_H) and torque of the span outboard of ``B R`` (the
    tip-loss region carries drag but no lift): the terms ``f_t = -(delta/a) u_T^2`` of
    :func:`rotor.loads` integrated over ``[B, 1]`` and averaged over azimuth in closed form,

        F_x = -K_T (delta/a) mu_x (1 - B^2)/2,   F_y = -K_T (delta/a) mu_y (1 - B^2)/2,
        Q = K_T R (delta/a) [(1 - B^4)/4 + (mu_x^2 + mu_y^2)(1 - B^2)/4]."""
    kd = rd.k_t(rho) * delta / rd.lift_slope
    b2 = 1.0 - B * B
    fx = -kd * kin.mux * b2 / 2
    fy = -kd * kin.muy * b2 / 2
    q = kd * rd.radius * ((1.0 - B**4) / 4 + (kin.mux * kin.mux + kin.muy * kin.muy) * b2 / 4)
    return fx, fy, q


def _ct_affine(fs, a_c, a_l, rd_e, B):
    """Thrust coefficient of the real disk, ``C_T = ct0 + ct1 lambda``, from the equivalent rotor's
    flapping system (whose ``C_T`` is referred to ``B R`` and affine in ``lambda/B``)."""
    c0, c1 = rotor.thrust_coefficient_affine(fs, a_c, a_l, rd_e)
    return B**4 * c0, B**3 * c1


def _solve_inflow_kappa(ct0, ct1, kin, P, prefix, extra=None):
    """Inflow ratio with the induced velocity ``kappa`` times Glauert's for the same thrust.

    ``kappa_in_inflow = 1``: ``lambda = mu_z - kappa lambda_i'`` where ``lambda_i'`` solves Glauert's
    law ``lambda_i' = C_T/(2 sqrt(mu^2 + (mu_z - lambda_i')^2))`` with the thrust
    ``C_T = ct0 + ct1 lambda`` of the actual inflow (so ``v_i = kappa sqrt(T/(2 rho A))`` in hover and
    ``kappa C_T/(2 mu)`` at speed, and the induced power is ``kappa`` times the ideal). Solved by
    :func:`rotor.solve_inflow` for the ideal inflow ``lambda' = mu_z - lambda_i'``, on which
    ``C_T = ct0 + ct1 (1 - kappa) mu_z + kappa ct1 lambda'``. ``kappa = 1`` (or kappa_in_inflow
    = 0): Glauert's law itself. ``extra``: a thrust term of the actual inflow (value and
    derivative; :func:`_inflow_gradient`), carried over to the ideal one by the chain rule."""
    k = 1.0 + P["kappa_in_inflow"] * (P[prefix + "_kappa"] - 1.0)
    if _is_number(k, 1.0):
        return rotor.solve_inflow(ct0, ct1, kin, P["eps_inflow"], extra=extra)
    extra_ideal = None
    if extra is not None:
        def extra_ideal(lam_i):
            c, dc = extra(lam_i + (k - 1.0) * (lam_i - kin.muz))
            return c, k * dc
    lam_ideal = rotor.solve_inflow(ct0 + ct1 * (1.0 - k) * kin.muz, k * ct1, kin, P["eps_inflow"], extra=extra_ideal)
    return lam_ideal + (k - 1.0) * (lam_ideal - kin.muz)


#: steady first-harmonic inflow along the flight direction, per unit lambda_0 tan(chi/2)
INFLOW_GRADIENT = 15.0 * math.pi / 32.0


def _inflow_gradient(kin, lam, P):
    """``(g, dg/dlambda)`` of the main rotor's steady inflow harmonics, or None when the option
    ``mr_inflow_gradient`` is a plain zero (uniform inflow, TM-84281).

    The steady state ``L V^-1 (C_T, 0, 0)`` of Pitt-Peters in the ``V L^-1`` form (Pitt & Peters,
    Vertica 5, 1981; ``L31 = (15 pi/64) tan(chi/2)``, ``L11 = 1/2``; the moment forcing ``C_L, C_M``
    left out): induced inflow ``lambda_0 + x (lambda_1s sin psi + lambda_1c cos psi)``
    (+ down, ``psi`` from the tail) with ``(lambda_1c, lambda_1s) = g (mu_x, -mu_y)``,
    ``g = (15 pi/32) lambda_0/(V_T + |lambda|)``, ``V_T = sqrt(mu^2 + lambda^2)``,
    ``lambda_0 = mu_z - lambda``: Glauert's ``(15 pi/32) tan(chi/2) lambda_0`` along the flight
    direction (``tan(chi/2) = mu/(V_T + |lambda|)``), more inflow at the rear; zero in hover
    (``docs/uh60.md`` 11.6). ``lambda`` the total inflow ratio (+ up), ``eps_inflow`` its
    regularization as in Glauert's law."""
    on = P["mr_inflow_gradient"]
    if _is_number(on, 0.0):
        return None
    v_t, a_l = _skew_speeds(kin, lam, P)
    d = v_t + a_l
    lam_0 = kin.muz - lam
    g = on * INFLOW_GRADIENT * lam_0 / d
    dg = on * INFLOW_GRADIENT * (-d - lam_0 * (lam / v_t + lam / a_l)) / (d * d)
    return g, dg


def _skew_speeds(kin, lam, P):
    """``(V_T, |lambda|)``, regularized by ``eps_inflow`` as in Glauert's law: the flow through the
    disk and its normal part, whose sum is the denominator of ``tan(chi/2) = mu/(V_T + |lambda|)``."""
    e2 = P["eps_inflow"] * P["eps_inflow"]
    return (ca.sqrt(kin.mux * kin.mux + kin.muy * kin.muy + lam * lam + e2), ca.sqrt(lam * lam + e2))


def _gradient_harmonics(kin, g):
    """``(lambda_1s, lambda_1c) = g (-mu_y, mu_x)``: the harmonics of :func:`_inflow_gradient`'s ``g``."""
    return -g * kin.muy, g * kin.mux


def _with_harmonics(kin, l1s, l1c):
    """Kinematics whose hub rates carry the induced inflow harmonics: in the blade-element
    integrands ``x (lambda_1s sin psi + lambda_1c cos psi)`` (+ down) enters ``u_P`` as
    ``-x (p/Omega sin psi + q/Omega cos psi)`` does, so the rates become ``p/Omega - lambda_1s``
    and ``q/Omega - lambda_1c`` (aerodynamic terms only: see :func:`_gyroscopic_terms`). The
    harmonics are per unit r/R of the real disk, so the same on the equivalent rotor of the tip
    loss (:func:`_lift_rotor`)."""
    return kin._replace(pb=kin.pb - l1s, qb=kin.qb - l1c)


def _gyroscopic_terms(hs, l1s, l1c):
    """What to add to the harmonic balance's ``f0`` of :func:`rotor.flapping_system` at the rates of
    :func:`_with_harmonics` so that its gyroscopic terms ``2 h_s (p cos psi - q sin psi)`` keep the
    true rates."""
    return ca.vertcat(0.0, -2.0 * hs * l1s, 2.0 * hs * l1c)


# ------------------------------------------------------------ Pitt-Peters (docs/uh60.md 11.7)
#
# States nu = (lambda_0, lambda_1s, lambda_1c): the induced inflow lambda_0 + x (lambda_1s sin psi +
# lambda_1c cos psi), + down, psi from the tail in the sense of rotation, shaft axes. The model is
# the V L^-1 form  M dnu/dt / Omega + V L^-1 nu = (kappa C_T, -C_L, -C_M)  (Pitt & Peters, Vertica 5,
# 1981; Peters & HaQuang, JAHS 33(4), 1988; the same L, V and forcing in J-GenHel's GenHel.jl).
# C_L, C_M are the aerodynamic roll and pitch moments of the disk loading about the hub centre over
# rho pi R^2 (Omega R)^2 R, + right wing down and + nose up in shaft axes (rotor.moment_quadrature).
# The signs for these axes, derived (docs/uh60.md 11.7, tested in tests/test_aero_uh60.py):
#   * a blade at azimuth psi lies at x R (-cos psi, sin psi, 0) (psi = 90 deg on the right, 180 at
#     the nose); its lift dL acts along -z_H, so its moment is x R dL (-sin psi, -cos psi, 0):
#     C_L = -(a sigma/2) <int x l sin psi dx>, C_M = -(a sigma/2) <int x l cos psi dx>.
#   * more lift on the left (C_L > 0) must give more downwash on the left, i.e. lambda_1s < 0;
#     more lift at the nose (C_M > 0) more downwash at the nose, lambda_1c < 0. With L's diagonal
#     and V positive that is the forcing (-C_L, -C_M); the induced harmonics then lower the lift
#     where it was raised (u_P gains -x (lambda_1s sin psi + lambda_1c cos psi)): they oppose the
#     moment.
#   * the skew couplings: the wake of a uniform load passes under the rear of the disk, so C_T
#     raises the inflow at the rear (lambda_1c > 0 along the flight direction, psi = 0 at the tail):
#     L31 = +(15 pi/64) X; the wake of a load at the nose passes under the whole disk, that of a
#     load at the tail under none of it, so C_M > 0 raises lambda_0: with the forcing -C_M,
#     L13 = -(15 pi/64) X. Both are those of the sources for this azimuth origin.
# L is Pitt-Peters' wind-axis matrix turned into shaft axes by the in-plane flow direction: with
# the skew vector d = tan(chi/2) (-mu_y, mu_x)/mu in the (1s, 1c) plane (the flight direction),
# X^2 = |d|^2, L = [[1/2, -c d^T], [c d, 2 (1 + X^2) I - 4 d d^T]], c = 15 pi/64, whose inverse
# (_pp_inverse) is written in closed form, regular at mu = 0.

#: Pitt-Peters' skew coupling L31 = c tan(chi/2): c = 15 pi/64
_PP_C = INFLOW_GRADIENT / 2.0


def _pp_inverse(d1, d2):
    """``L^-1`` of Pitt-Peters in shaft axes, rows and columns ``(lambda_0, lambda_1s, lambda_1c)``,
    for the skew vector ``d = (d1, d2)`` (above). In wind axes ``d = (0, X)`` and the inverse of
    ``[[1/2, -c X], [c X, 2 (1 - X^2)]]`` is ``[[2 (1 - X^2), c X], [-c X, 1/2]]/Delta``,
    ``Delta = 1 - (1 - c^2) X^2``; across the flight direction ``1/(2 (1 + X^2))``; turned back:

        L^-1 = [[2 (1 - X^2)/Delta, (c/Delta) d^T], [-(c/Delta) d, I/(2 (1 + X^2)) + (2 - c^2) d d^T/(2 Delta (1 + X^2))]].
    """
    c = _PP_C
    x2 = d1 * d1 + d2 * d2
    delta = 1.0 - (1.0 - c * c) * x2
    q = 1.0 / (2.0 * (1.0 + x2))
    r = (2.0 - c * c) / (2.0 * delta * (1.0 + x2))
    k = c / delta
    return ((2.0 * (1.0 - x2) / delta, k * d1, k * d2),
            (-k * d1, q + r * d1 * d1, r * d1 * d2),
            (-k * d2, r * d1 * d2, q + r * d2 * d2))


def _pp_flow(mux, muy, lam, lam0, e2):
    """``(V_T, V_m, d)`` of Pitt-Peters: the flow through the disk ``V_T = sqrt(mu^2 + lambda^2)``,
    the mass-flow parameter of the first harmonics ``V_m = (mu^2 + lambda_t (lambda_t + lambda_0))/V_T``
    (``lambda_t = -lambda`` the total inflow + down) and the skew vector ``d = (-mu_y, mu_x)/(V_T +
    |lambda|)`` (``tan(chi/2) = mu/(V_T + |lambda|)``, :func:`_skew_speeds`), regularized by ``e2 =
    eps_inflow^2`` as Glauert's law is. ``lambda`` the total inflow ratio, + up."""
    mu2 = mux * mux + muy * muy
    v_t = ca.sqrt(mu2 + lam * lam + e2)
    a_l = ca.sqrt(lam * lam + e2)
    v_m = (mu2 - lam * (lam0 - lam)) / v_t
    den = v_t + a_l
    return v_t, v_m, (-muy / den, mux / den)


#: the parameters of :func:`_pp_steady_function`, in order
_PP_STEADY_PARAMS = ("mux", "muy", "muz", "e2", "kappa", "skew", "moments", "ct0", "ct1", "cts_s", "cts_c",
                     "cm0_l", "cm0_m", "cm1_l", "cm1_m", "cms_ls", "cms_lc", "cms_ms", "cms_mc")


@functools.lru_cache(maxsize=None)
def _pp_steady_function() -> ca.Function:
    """``(lambda, p) -> (h, dh/dlambda, s)``: the steady state of Pitt-Peters at a trial total inflow
    ``lambda`` (+ up). ``p`` (:data:`_PP_STEADY_PARAMS`): the hub motion, ``e2 = eps_inflow^2``, kappa,
    the skew and moment switches (0 or 1), and the blade element as affine functions of ``lambda``
    and the harmonics ``s = (lambda_1s, lambda_1c)``: ``C_T = ct0 + ct1 lambda + cts . s``,
    ``(C_L, C_M) = cm0 + cm1 lambda + cms s`` (the flapping's answer to both included). With
    ``lambda_0 = mu_z - lambda`` and ``w = L^-1 nu``, the first-harmonic rows ``V_m w_j + C_j = 0``
    (moments switched on) are linear in ``s`` and solved; ``h = kappa C_T - V_T' w_0`` is the
    uniform row's residual in the momentum form of Glauert's law (``V_T'`` of the ideal inflow
    ``lambda_0/kappa - mu_z``, as :func:`main_rotor_dynamics`). Built once with SX symbols; its
    derivative is CasADi's, so that the Newton steps of :func:`_full_steady_inflow` are exact."""
    lam = ca.SX.sym("lambda")
    p = ca.SX.sym("p", len(_PP_STEADY_PARAMS))
    v = dict(zip(_PP_STEADY_PARAMS, ca.vertsplit(p)))
    lam0 = v["muz"] - lam
    v_t, v_m, (d1, d2) = _pp_flow(v["mux"], v["muy"], lam, lam0, v["e2"])
    Li = _pp_inverse(v["skew"] * d1, v["skew"] * d2)
    m = v["moments"]
    a11, a12 = v_m * Li[1][1] + m * v["cms_ls"], v_m * Li[1][2] + m * v["cms_lc"]
    a21, a22 = v_m * Li[2][1] + m * v["cms_ms"], v_m * Li[2][2] + m * v["cms_mc"]
    b1 = -v_m * Li[1][0] * lam0 - m * (v["cm0_l"] + v["cm1_l"] * lam)
    b2 = -v_m * Li[2][0] * lam0 - m * (v["cm0_m"] + v["cm1_m"] * lam)
    det = a11 * a22 - a12 * a21
    s1, s2 = (a22 * b1 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det
    ct = v["ct0"] + v["ct1"] * lam + v["cts_s"] * s1 + v["cts_c"] * s2
    lam_ideal = lam0 / v["kappa"] - v["muz"]
    v_t0 = ca.sqrt(v["mux"] * v["mux"] + v["muy"] * v["muy"] + lam_ideal * lam_ideal + v["e2"])
    h = v["kappa"] * ct - v_t0 * (Li[0][0] * lam0 + Li[0][1] * s1 + Li[0][2] * s2)
    return ca.Function("pitt_peters_steady", [lam, p], [h, ca.jacobian(h, lam), ca.vertcat(s1, s2)],
                       ["lambda", "p"], ["h", "dh", "s"])


#: Newton steps of the steady Pitt-Peters inflow with its moment forcing, from the thrust-only
#: steady state (the envelope check of tests/test_aero_uh60.py: at rest to 1e-11 wherever the
#: mass-flow parameter V_m is positive; 3e-9 in 20 ft/s of descent at 13 deg of collective, the
#: windmill-brake state V_m < 0, where momentum theory does not hold)
N_PP_NEWTON = 6


def _pp_params(kin, P, kappa, skew, moments, ct0, ct1, cts=(0.0, 0.0), cm0=(0.0, 0.0), cm1=(0.0, 0.0),
               cms=((0.0, 0.0), (0.0, 0.0))):
    """The parameter vector ``p`` of :func:`_pp_steady_function` (:data:`_PP_STEADY_PARAMS`)."""
    e2 = P["eps_inflow"] * P["eps_inflow"]
    return ca.vertcat(kin.mux, kin.muy, kin.muz, e2, kappa, skew, moments, ct0, ct1, cts[0], cts[1], cm0[0], cm0[1],
                      cm1[0], cm1[1], cms[0][0], cms[0][1], cms[1][0], cms[1][1])


def _moment_coefficients(ms, a, lam_e, B, k_e):
    """``(C_L, C_M)`` of the real disk from the equivalent rotor's :class:`rotor.MomentSystem`
    (:func:`_lift_rotor`: moments scale with ``B^5`` from the equivalent rotor's ``rho pi (B R)^2
    (Omega B R)^2 B R``) at flapping ``a`` and the equivalent rotor's inflow ``lam_e = lambda/B``."""
    f = -(B**5) * k_e
    m = ms.at(a, lam_e)
    return f * m[0], f * m[1]


def _kappa_torque(P, prefix, ld, lam_i, radius):
    """Torque added by kappa when it is not in the inflow law: ``(kappa - 1) T v_i / Omega``
    (``v_i/Omega = lambda_i R``), or None when it is a plain-number zero."""
    k = (P[prefix + "_kappa"] - 1.0) * (1.0 - P["kappa_in_inflow"])
    if _is_number(k, 0.0):
        return None
    return k * ld.thrust * lam_i * radius


def _main_rotor_state(vb, om, u, P, rho):
    """:func:`main_rotor.state` with tip loss, kappa and the inflow gradient: ``(a, lambda, delta, C_T)``
    (:func:`_main_rotor_steady` without the harmonics)."""
    return _main_rotor_steady(vb, om, u, P, rho)[:4]


def _main_rotor_steady(vb, om, u, P, rho):
    """``(a, lambda, delta, C_T, harmonics)`` of the quasi-steady main rotor with tip loss, kappa and
    the steady inflow harmonics ``(lambda_1s, lambda_1c)`` (None for the uniform inflow).

    With the gradient (:func:`_inflow_gradient`) the flapping and thrust are affine in ``g`` too
    (the hub rates enter the harmonic balance linearly), ``a = a_c + a_l lambda/B + a_g g`` and
    ``C_T = ct0 + ct1 lambda + ct_g g``, where the unit-``g`` terms come from the flapping at the
    rates of :func:`_with_harmonics` less the gyroscopic terms ``2 h_s (p cos psi - q sin psi)`` that
    the substitution would wrongly change (:func:`_gyroscopic_terms`); Glauert's law is then solved with ``g(lambda)`` inside
    (Newton, exact derivative). With the moment forcing (``mr_inflow_moments``) the harmonics are
    those of the full steady state, :func:`_full_steady_inflow`."""
    kin = main_rotor.kinematics(vb, om, P)
    rd = main_rotor.data(P, rho)
    B = P["mr_tip_loss"]
    kin_e, rd_e = _lift_rotor(kin, rd, B, P["mr_twist_deg"])
    fs = rotor.flapping_system(kin_e, u[0], u[1], u[2], rd_e)
    a_c, a_l = rotor.flapping_affine(fs)
    ct0, ct1 = _ct_affine(fs, a_c, a_l, rd_e, B)
    if _is_number(P["mr_inflow_gradient"], 0.0):  # uniform inflow
        lam = _solve_inflow_kappa(ct0, ct1, kin, P, "mr")
        a = a_c + a_l * (lam / B)
        ct = ct0 + ct1 * lam
        return a, lam, rotor.profile_drag(ct, rd), ct, None
    if not _is_off(P["mr_inflow_moments"]):
        return _full_steady_inflow(kin, kin_e, rd, rd_e, fs, a_c, a_l, ct0, ct1, u, P, B)
    unit = _gradient_harmonics(kin, 1.0)  # the harmonics of g = 1
    fs1 = rotor.flapping_system(_with_harmonics(kin_e, *unit), u[0], u[1], u[2], rd_e)
    f0_g = fs1.f0 - fs.f0 + _gyroscopic_terms(rd_e.hs, *unit)
    a_g = ca.solve(fs.K, f0_g)
    ct_g = B**4 * rotor.thrust_coefficient_affine(fs._replace(t0=fs1.t0 - fs.t0), a_g, a_l, rd_e)[0]

    def thrust_of_gradient(lam):
        g, dg = _inflow_gradient(kin, lam, P)
        return ct_g * g, ct_g * dg
    lam = _solve_inflow_kappa(ct0, ct1, kin, P, "mr", extra=thrust_of_gradient)
    g = _inflow_gradient(kin, lam, P)[0]
    a = a_c + a_l * (lam / B) + a_g * g
    ct = ct0 + ct1 * lam + ct_g * g
    return a, lam, rotor.profile_drag(ct, rd), ct, _gradient_harmonics(kin, g)


def _full_steady_inflow(kin, kin_e, rd, rd_e, fs, a_c, a_l, ct0, ct1, u, P, B):
    """The steady state of Pitt-Peters with the moment forcing (``mr_inflow_moments = 1``): the
    rest state of :func:`main_rotor_dynamics`, as :func:`_main_rotor_steady` returns it.

    Each harmonic ``s_k`` of the induced inflow enters the blade element as a hub rate
    (:func:`_with_harmonics`), so the flapping, thrust and moments are affine in ``(lambda, s)``:
    ``a = a_c + a_l lambda/B + A_s s`` (unit harmonics, gyroscopic terms kept at the true rates),
    ``C_T = ct0 + ct1 lambda + cts . s`` and ``(C_L, C_M)`` from :func:`rotor.moment_system` with
    that flapping. :func:`_pp_steady_function` solves the first-harmonic rows for ``s`` at each
    ``lambda``; :data:`N_PP_NEWTON` Newton steps on the uniform row, from the thrust-only steady
    state (:func:`_inflow_gradient`, Glauert's law with ``g(lambda)``), find ``lambda``."""
    hs, k_e = rd_e.hs, rd_e.lift_slope * rd_e.sigma / 2
    a_h, ct_h = [], []
    for unit in ((1.0, 0.0), (0.0, 1.0)):
        fs1 = rotor.flapping_system(_with_harmonics(kin_e, *unit), u[0], u[1], u[2], rd_e)
        a_k = ca.solve(fs.K, fs1.f0 - fs.f0 + _gyroscopic_terms(hs, *unit))
        a_h.append(a_k)
        ct_h.append(B**4 * k_e * (fs1.t0 - fs.t0 + sum(fs.ta[j] * a_k[j] for j in range(3))))
    ms = rotor.moment_system(kin_e, u[0], u[1], u[2], rd_e)
    f5, f4 = -(B**5) * k_e, -(B**4) * k_e
    cm0 = [f5 * (ms.m0[i] + sum(ms.ma[i][j] * a_c[j] for j in range(3))) for i in range(2)]
    cm1 = [f4 * (ms.ml[i] + sum(ms.ma[i][j] * a_l[j] for j in range(3))) for i in range(2)]
    cms = [[f5 * (-ms.mr[i][k] + sum(ms.ma[i][j] * a_h[k][j] for j in range(3))) for k in range(2)] for i in range(2)]
    kappa = 1.0 + P["kappa_in_inflow"] * (P["mr_kappa"] - 1.0)
    on = P["mr_inflow_gradient"]
    p = _pp_params(kin, P, kappa, on, on * P["mr_inflow_moments"], ct0, ct1, ct_h, cm0, cm1, cms)
    # start: the thrust-only steady state (the gradient option's)
    unit = _gradient_harmonics(kin, 1.0)
    ct_g = ct_h[0] * unit[0] + ct_h[1] * unit[1]

    def thrust_of_gradient(lam):
        g, dg = _inflow_gradient(kin, lam, P)
        return ct_g * g, ct_g * dg
    lam = _solve_inflow_kappa(ct0, ct1, kin, P, "mr", extra=thrust_of_gradient)
    f = _pp_steady_function()
    for _ in range(N_PP_NEWTON):
        h, dh, _ = f(lam, p)
        lam = lam - h / ca.fmax(dh, kappa * ct1)
    s = f(lam, p)[2]
    a = a_c + a_l * (lam / B) + a_h[0] * s[0] + a_h[1] * s[1]
    ct = ct0 + ct1 * lam + ct_h[0] * s[0] + ct_h[1] * s[1]
    return a, lam, rotor.profile_drag(ct, rd), ct, (s[0], s[1])


def _steady_harmonics_of(kin, a, lam, P, rho):
    """The steady harmonics with the moment forcing of a rotor state (flapping ``a`` and inflow
    ``lam`` of :func:`rotor_state`), from that state alone, so that :func:`wrench` stays affine in
    the blade angles for a given ``z`` (paper Eq. 38) and its harmonics are lagged with the rest
    of ``z`` (Eq. 41).

    The flap equations' harmonic balance ``K a = f0 + fl lambda/B`` and the moments are affine in
    the main rotor's blade angles ``(theta0, A1, B1)`` and in the harmonics ``s`` (hub rates), so
    with ``a`` and ``lambda`` given, the balance (3 rows) and the first-harmonic rows of
    Pitt-Peters (2, as :func:`_pp_steady_function`) are 5 linear equations for the blade angles
    the state was computed with and its harmonics: the same solution as
    :func:`_full_steady_inflow`'s. Their coefficients are the blade element at zero and unit blade
    angles and harmonics."""
    rd = main_rotor.data(P, rho)
    B = P["mr_tip_loss"]
    kin_e, rd_e = _lift_rotor(kin, rd, B, P["mr_twist_deg"])
    lam_e = lam / B

    def parts(u, h):
        k = _with_harmonics(kin_e, *h)
        fs = rotor.flapping_system(k, u[0], u[1], u[2], rd_e)
        return fs, fs.f0 + _gyroscopic_terms(rd_e.hs, *h), rotor.moment_system(k, u[0], u[1], u[2], rd_e).at(a, lam_e)
    fs, f_base, m_base = parts((0.0, 0.0, 0.0), (0.0, 0.0))
    cols_f, cols_m = [], []
    for u, h in (((1.0, 0.0, 0.0), (0.0, 0.0)), ((0.0, 1.0, 0.0), (0.0, 0.0)), ((0.0, 0.0, 1.0), (0.0, 0.0)),
                 ((0.0, 0.0, 0.0), (1.0, 0.0)), ((0.0, 0.0, 0.0), (0.0, 1.0))):
        _, f, m = parts(u, h)
        cols_f.append(f - f_base)
        cols_m.append([m[i] - m_base[i] for i in range(2)])
    # the balance: F_u u + F_s s = K a - fl lambda/B - f_base, so u = g - G s
    Fu, Fs = ca.horzcat(*cols_f[:3]), ca.horzcat(*cols_f[3:])
    rhs_f = ca.mtimes(fs.K, ca.vertcat(*a)) - fs.fl * lam_e - f_base
    g, G = ca.solve(Fu, rhs_f), ca.solve(Fu, Fs)
    # the rows: V_m (Li_j0 lambda_0 + Li_jk s_k) + C_j = 0, C = -B^5 k_e m (moments switched on):
    # R_u u + R_s s = r, with u eliminated (R_u = 0 with the moments off, so the gradient's s exactly)
    on = P["mr_inflow_gradient"]
    mom = on * P["mr_inflow_moments"]
    lam0 = kin.muz - lam
    _, v_m, (d1, d2) = _pp_flow(kin.mux, kin.muy, lam, lam0, P["eps_inflow"] * P["eps_inflow"])
    Li = _pp_inverse(on * d1, on * d2)
    f5 = mom * (-(B**5) * rd_e.lift_slope * rd_e.sigma / 2)
    A = [[0.0, 0.0], [0.0, 0.0]]
    r = [0.0, 0.0]
    for j in range(2):
        Ru = [f5 * cols_m[k][j] for k in range(3)]
        for k in range(2):
            A[j][k] = v_m * Li[1 + j][1 + k] + f5 * cols_m[3 + k][j] - sum(Ru[i] * G[i, k] for i in range(3))
        r[j] = -v_m * Li[1 + j][0] * lam0 - f5 * m_base[j] - sum(Ru[i] * g[i] for i in range(3))
    det = A[0][0] * A[1][1] - A[0][1] * A[1][0]
    return (A[1][1] * r[0] - A[0][1] * r[1]) / det, (A[0][0] * r[1] - A[1][0] * r[0]) / det


def _tail_rotor_state(vb, om, u, P, rho):
    """:func:`tail_rotor.state` with tip loss, kappa and the thrust-proportional coning of option P
    (``a0 = precone + k T``, solved exactly: the flapping and thrust are affine in ``a0``)."""
    kin = tail_rotor.kinematics(vb, om, P)
    rd = tail_rotor.data(P, rho)
    B = P["tr_tip_loss"]
    kin_e, rd_e = _lift_rotor(kin, rd, B, P["tr_twist_deg"])
    fs = rotor.flapping_system(kin_e, u[3], 0.0, 0.0, rd_e)
    fixed = 1.0 - P["tr_coning_option"]
    a_c, a_l = rotor.flapping_affine(fs, fixed, P["tr_precone_deg"] * fr.DEG)
    ct0, ct1 = _ct_affine(fs, a_c, a_l, rd_e, B)
    kc = fixed * P["tr_coning_deg_per_lb"]
    g = d0 = d1 = None
    if not _is_number(kc, 0.0):
        # coning a0 = a0p + kc T: with fixed coning, a = a(a0p) + g (a0 - a0p) and C_T = ... + h (a0 - a0p)
        K = fs.K
        g = ca.vertcat(1.0, -ca.solve(K[1:, 1:], K[1:, 0]))
        h = B**4 * (rd_e.lift_slope * rd_e.sigma / 2) * sum(fs.ta[j] * g[j] for j in range(3))
        k_rad = kc * fr.DEG * rho * math.pi * rd.radius**2 * (rd.omega * rd.radius) ** 2  # rad per unit C_T
        den = 1.0 - k_rad * h
        d0, d1 = k_rad * ct0 / den, k_rad * ct1 / den  # a0 - a0p = d0 + d1 lambda
        a_c = a_c + g * d0
        ct0, ct1 = ct0 + h * d0, ct1 + h * d1
    lam = _solve_inflow_kappa(ct0, ct1, kin, P, "tr")
    a = a_c + a_l * (lam / B)
    if g is not None:
        a = a + g * (d1 * lam)
    ct = ct0 + ct1 * lam
    return a, lam, rotor.profile_drag(ct, rd), ct


def _rotor_loads(kin, theta0, A1, B1, a, lam, delta, rd, rho, B, twist_deg):
    """:func:`rotor.loads` with tip loss ``B``: lift on ``[eps, B]``, profile drag to the tip."""
    kin_e, rd_e = _lift_rotor(kin, rd, B, twist_deg)
    ld = rotor.loads(kin_e, theta0, A1, B1, a, lam / B, delta, rd_e, rho)
    if _is_number(B, 1.0):
        return ld
    fx, fy, q = _outboard_profile(kin, delta, rd, B, rho)
    return ld._replace(fx=ld.fx + fx, fy=ld.fy + fy, torque=ld.torque + q)


def _main_rotor_body_loads(vb, om, u, a, lam, delta, P, rho, harmonics=None):
    """:func:`main_rotor.body_loads` with tip loss, kappa and the inflow gradient: ``(F, M, loads, kin)``.
    harmonics: the induced inflow's ``(lambda_1s, lambda_1c)`` when they are states
    (:func:`main_rotor_dynamics`), instead of the option's steady ones."""
    kin = main_rotor.kinematics(vb, om, P)
    rd = main_rotor.data(P, rho)
    if harmonics is None and not (_is_off(P["mr_inflow_gradient"]) or _is_off(P["mr_inflow_moments"])):
        harmonics = _steady_harmonics_of(kin, a, lam, P, rho)
    if harmonics is None:
        grad = _inflow_gradient(kin, lam, P)
        harmonics = None if grad is None else _gradient_harmonics(kin, grad[0])
    kin_l = kin if harmonics is None else _with_harmonics(kin, *harmonics)
    ld = _rotor_loads(kin_l, u[0], u[1], u[2], a, lam, delta, rd, rho, P["mr_tip_loss"], P["mr_twist_deg"])
    dq = _kappa_torque(P, "mr", ld, kin.muz - lam, rd.radius)
    if dq is not None:
        ld = ld._replace(torque=ld.torque + dq)
    xh, yh, zh = main_rotor.axes(P)
    F = fr.combine((xh, yh, zh), (ld.fx, ld.fy, -ld.thrust))
    M = fr.add(fr.combine((xh, yh, zh), (ld.roll, ld.pitch, ld.torque)), fr.cross(fr.arm(P, "mr_hub"), F))
    return F, M, ld, kin


def _fin_blockage(vb, P):
    """GenHel's fin blockage factor ``b + (1 - b) (V/V_b)^2`` below ``V_b``, 1 above, with GenHel's
    ``V = sqrt(u^2 + w^2)`` of the c.g. velocity ``vb`` (here relative to the air at the tail rotor)."""
    b = P["tr_blockage"]
    if _is_number(b, 1.0):
        return 1.0
    vb_fps = P["tr_blockage_kt"] * fr.KT
    ratio2 = (vb[0] * vb[0] + vb[2] * vb[2]) / (vb_fps * vb_fps)
    return 1.0 - (1.0 - b) * ca.fmax(1.0 - ratio2, 0.0)


def _tail_rotor_body_loads(vb, om, u, a, lam, delta, P, rho):
    """:func:`tail_rotor.body_loads` with tip loss, kappa and fin blockage (the thrust acting on
    the airframe is ``k_bl T``; the rotor's own loads are unchanged): ``(F, M, loads, kin, k_bl)``."""
    kin = tail_rotor.kinematics(vb, om, P)
    rd = tail_rotor.data(P, rho)
    ld = _rotor_loads(kin, u[3], 0.0, 0.0, a, lam, delta, rd, rho, P["tr_tip_loss"], P["tr_twist_deg"])
    dq = _kappa_torque(P, "tr", ld, kin.muz - lam, rd.radius)
    if dq is not None:
        ld = ld._replace(torque=ld.torque + dq)
    k_bl = _fin_blockage(vb, P)
    thrust = ld.thrust if _is_number(k_bl, 1.0) else k_bl * ld.thrust
    xt, yt, zt = tail_rotor.axes(P)
    F = fr.combine((xt, yt, zt), (ld.fx, ld.fy, -thrust))
    M = fr.add(fr.scale(ld.torque, zt), fr.cross(fr.arm(P, "tr_hub"), F))
    return F, M, ld, kin, k_bl


#: GenHel's tail interference tables (tail_k{x,z}t_a1_{m6,0,p6}_chi{000..100} in uh60.yaml)
_WAKE_A1 = (("m6", -6.0), ("0", 0.0), ("p6", 6.0))
_WAKE_CHI = tuple(range(0, 101, 10))


def _tail_wake(kin_mr, lam, a1, P):
    """GenHel's wake skew ``chi = atan2(mu_x, |lambda|) + a1`` (deg) and its tail interference factors
    ``k_zt`` (downwash) and ``k_xt`` (aft), bilinear in ``(chi, a1)``, held beyond [0, 100] x [-6, 6]
    deg ([JGH] GenHel.jl ``rotor_if``; ``|lambda|`` smoothed with ``wake_lambda_min`` as in
    :func:`empennage.wake_factor`; weights :func:`empennage.table_weights`). Returns a dict
    (``kzt``, ``kxt``, ``chi_deg``, ``model``)."""
    lam_abs = ca.sqrt(lam * lam + P["wake_lambda_min"] ** 2)
    a1_deg = a1 / fr.DEG
    chi = ca.atan2(kin_mr.mux, lam_abs) / fr.DEG + a1_deg
    w_chi = empennage.table_weights(chi, _WAKE_CHI)
    w_a1 = empennage.table_weights(a1_deg, [a for _, a in _WAKE_A1])
    kzt = kxt = 0.0
    for (tag, _), wa in zip(_WAKE_A1, w_a1):
        kzt = kzt + wa * sum(w * P[f"tail_kzt_a1_{tag}_chi{c:03d}"] for w, c in zip(w_chi, _WAKE_CHI))
        kxt = kxt + wa * sum(w * P[f"tail_kxt_a1_{tag}_chi{c:03d}"] for w, c in zip(w_chi, _WAKE_CHI))
    return {"kzt": kzt, "kxt": kxt, "chi_deg": chi, "model": P["tail_wake_model"]}


def _tail_wake_shift(vb_hs, vb_vf, vi, mux, lam, wake, P):
    """Velocities to give :func:`empennage.stabilator_loads` and :func:`empennage.fin_loads` so that
    their surfaces feel the main-rotor wake of ``tail_wake_model``: unchanged for 0 (the wake column
    those functions apply), for 1 shifted by the column's downwash minus GenHel's air velocity
    ``(-k_xt v_i, 0, k_zt v_i)``."""
    m = wake["model"]
    if _is_number(m, 0.0):
        return vb_hs, vb_vf
    out = []
    for vb, pre, k in ((vb_hs, "hs", "hs_k_mr"), (vb_vf, "vf", "vf_k_mr")):
        wf = empennage.wake_factor(*empennage._hub_offsets(P, pre), mux, lam, P)
        dz = ca.if_else(m, wake["kzt"] * vi - P[k] * wf * vi, 0.0)
        dx = ca.if_else(m, -wake["kxt"] * vi, 0.0)
        out.append(fr.sub(vb, [dx, 0.0, dz]))
    return out[0], out[1]


def rotor_state(vb, om, u, P, rho, wind=None):
    """Lagged rotor state ``z`` (CasADi column, entries :data:`Z_NAMES`) for controls ``u``.

    Quasi-steady main- and tail-rotor flapping with their Glauert inflow solved to convergence
    (``rotor.N_NEWTON`` unrolled Newton steps), profile drag from the resulting thrust, and the steady
    stabilator incidence of TM-85890 Fig. 10 (which depends on the collective stick and the
    airspeed sensed at the fuselage). ``wind``: see :func:`wrench`.
    """
    vb, om, u = fr.components(vb, "vb"), fr.components(om, "om"), fr.components(u, "u", 4)
    loc = _local(vb, wind)
    a, lam, delta, _ = _main_rotor_state(loc["mr"], om, u, P, rho)
    at, lam_t, delta_t, _ = _tail_rotor_state(loc["tr"], om, u, P, rho)
    i_hs = controls.stabilator_incidence(_forward_airspeed_kt(loc["fus"]), controls.collective_stick(u[0], P),
                                         om[1], P)
    return ca.vertcat(a[0], a[1], a[2], at[1], at[2], at[0], lam, lam_t, delta, delta_t, i_hs)


#: states of the dynamic main rotor (:func:`main_rotor_dynamics`): the induced inflow
#: (+ down; harmonics per unit r/R, psi from the tail) and the tip-path plane (shaft axes, rad)
ROTOR_DYNAMIC_STATES = ("lambda0", "lambda1s", "lambda1c", "a1", "b1")
#: Pitt-Peters apparent masses: the "corrected" M11 = 128/(75 pi) and M22 = M33 = 16/(45 pi)
#: (Pitt & Peters, Vertica 5, 1981; MBDyn DynamicInflowRotor and J-GenHel use the same)
PP_M11 = 128.0 / (75.0 * math.pi)
PP_M22 = 16.0 / (45.0 * math.pi)


def flapping_time_constant(P, rho):
    """``tau_f = 2/(D Omega)`` s, ``D = (gamma/2) ((1 - eps)^4/4 + eps (1 - eps)^3/3)``: the first-order
    tip-path-plane lag of the main rotor with its hinge offset (the aerodynamic flap damping
    about the hinge); ``16/(gamma Omega)`` for a central hinge (``eps = 0``)."""
    return _flap_lag(main_rotor.data(P, rho))


def _flap_lag(rd):
    e = rd.eps
    d = rd.lock / 2 * ((1 - e) ** 4 / 4 + e * (1 - e) ** 3 / 3)
    return 2.0 / (d * rd.omega)


def main_rotor_dynamics(vb, om, u, r, P, rho, wind=None):
    """``(dr/dt, z)``: the main rotor with dynamic inflow and tip-path-plane flapping.

    ``r`` = :data:`ROTOR_DYNAMIC_STATES`. Inflow: the three-state Pitt-Peters model in the ``V L^-1``
    form with its thrust and moment forcing (docs/uh60.md 11.7; signs derived above
    :func:`_pp_inverse`),

        M dnu/dt / Omega + V L^-1 nu = (kappa C_T, -C_L, -C_M),   nu = (lambda_0, lambda_1s, lambda_1c),

    ``M = diag(M11, M22, M22)``, ``V = diag(V_T, V_m, V_m)`` and ``L`` in shaft axes
    (:func:`_pp_flow`, :func:`_pp_inverse`: Pitt-Peters' wind-axis matrix turned by the in-plane
    flow direction, ``X = tan(chi/2)`` along it). ``C_T`` and the aerodynamic hub moments about the
    rotor centre ``C_L``, ``C_M`` (:func:`rotor.moment_system`) are those of the blade element with
    the flapping and inflow states. Flapping: ``tau_f d(a1, b1)/dt = (a1, b1)_qs - (a1, b1)``
    (:func:`flapping_time_constant`), ``(a1, b1)_qs`` the quasi-steady flapping at the current
    inflow states; coning ``a0`` quasi-steady (its mode is an oscillation near 1/rev).

    ``z`` is the rotor state (:data:`Z_NAMES`) for :func:`wrench` with
    ``harmonics=(r[1], r[2])``: the main rotor's from ``r``, the tail rotor's and the stabilator's
    quasi-steady. In a steady state ``dr/dt = 0``, ``z`` is :func:`rotor_state`'s with
    :data:`DYNAMIC_STEADY_OPTIONS` (the steady inflow gradient with the moment forcing,
    :func:`_full_steady_inflow`). The induced-power factor in the inflow (``mr_kappa`` with
    ``kappa_in_inflow = 1``, :func:`_solve_inflow_kappa`) scales the thrust forcing to
    ``kappa C_T``, with ``V_T`` of the ideal inflow ``lambda_0/kappa - mu_z``: the same steady
    state."""
    vb, om, u = fr.components(vb, "vb"), fr.components(om, "om"), fr.components(u, "u", 4)
    kappa = 1.0 + P["kappa_in_inflow"] * (P["mr_kappa"] - 1.0)
    lam0, l1s, l1c, a1, b1 = (r[i] for i in range(5))
    loc = _local(vb, wind)
    kin = main_rotor.kinematics(loc["mr"], om, P)
    rd = main_rotor.data(P, rho)
    B = P["mr_tip_loss"]
    lam = kin.muz - lam0  # total inflow ratio, + up (the quasi-steady model's lambda)
    # the harmonics enter the blade element as hub rates; the gyroscopic terms keep the true rates
    kin_e, rd_e = _lift_rotor(_with_harmonics(kin, l1s, l1c), rd, B, P["mr_twist_deg"])
    fs = rotor.flapping_system(kin_e, u[0], u[1], u[2], rd_e)
    rhs = fs.f0 + _gyroscopic_terms(rd_e.hs, l1s, l1c) + fs.fl * (lam / B)
    a_qs = ca.solve(fs.K, rhs)
    a0 = (rhs[0] - fs.K[0, 1] * a1 - fs.K[0, 2] * b1) / fs.K[0, 0]
    k_e = rd_e.lift_slope * rd_e.sigma / 2
    ct = B**4 * k_e * (fs.t0 + fs.ta[0] * a0 + fs.ta[1] * a1 + fs.ta[2] * b1) + B**3 * k_e * fs.tl * lam
    c_l, c_m = _moment_coefficients(rotor.moment_system(kin_e, u[0], u[1], u[2], rd_e), (a0, a1, b1), lam / B, B, k_e)
    # Pitt-Peters
    e2 = P["eps_inflow"] * P["eps_inflow"]
    v_t, v_m, (d1, d2) = _pp_flow(kin.mux, kin.muy, lam, lam0, e2)
    if _is_number(kappa, 1.0):
        v_t0, f_t = v_t, ct
    else:
        lam_ideal = lam0 / kappa - kin.muz
        v_t0, f_t = ca.sqrt(kin.mux * kin.mux + kin.muy * kin.muy + lam_ideal * lam_ideal + e2), kappa * ct
    Li = _pp_inverse(d1, d2)
    w = [Li[i][0] * lam0 + Li[i][1] * l1s + Li[i][2] * l1c for i in range(3)]
    omega = rd.omega
    nu_dot = omega * ca.vertcat((f_t - v_t0 * w[0]) / PP_M11, (-c_l - v_m * w[1]) / PP_M22,
                                (-c_m - v_m * w[2]) / PP_M22)
    tau = _flap_lag(rd)
    r_dot = ca.vertcat(nu_dot, (a_qs[1] - a1) / tau, (a_qs[2] - b1) / tau)
    at, lam_t, delta_t, _ = _tail_rotor_state(loc["tr"], om, u, P, rho)
    i_hs = controls.stabilator_incidence(_forward_airspeed_kt(loc["fus"]), controls.collective_stick(u[0], P),
                                         om[1], P)
    z = ca.vertcat(a0, a1, b1, at[1], at[2], at[0], lam, lam_t, rotor.profile_drag(ct, rd), delta_t, i_hs)
    return r_dot, z


def dynamic_steady_params(P) -> dict:
    """``P`` with :data:`DYNAMIC_STEADY_OPTIONS`: the quasi-steady rotor whose steady state is the
    dynamic rotor's (its trim and rest state, whatever ``P``'s options say)."""
    return {**P, **DYNAMIC_STEADY_OPTIONS}


def rotor_dynamic_state(vb, om, u, P, rho, wind=None):
    """The steady dynamic-rotor state ``r`` (:data:`ROTOR_DYNAMIC_STATES`) for a flight condition:
    the inflow and flapping of :func:`rotor_state` with :data:`DYNAMIC_STEADY_OPTIONS` (the steady
    inflow gradient with the moment forcing), where :func:`main_rotor_dynamics` is at rest."""
    Pg = dynamic_steady_params(P)
    vb, om, u = fr.components(vb, "vb"), fr.components(om, "om"), fr.components(u, "u", 4)
    a, lam, _, _, (l1s, l1c) = _main_rotor_steady(_local(vb, wind)["mr"], om, u, Pg, rho)
    kin = main_rotor.kinematics(_local(vb, wind)["mr"], om, Pg)
    return ca.vertcat(kin.muz - lam, l1s, l1c, a[1], a[2])


def _evaluate(vb, om, u, z, P, rho, wind=None, harmonics=None):
    """Every component's loads for given state ``z``; dict of intermediate results."""
    vb, om, u = fr.components(vb, "vb"), fr.components(om, "om"), fr.components(u, "u", 4)
    loc = _local(vb, wind)
    z = fr.components(z, "z", len(Z_NAMES))
    zd = dict(zip(Z_NAMES, z))
    a_mr = [zd["a0"], zd["a1"], zd["b1"]]
    a_tr = [zd["a0TR"], zd["a1TR"], zd["b1TR"]]
    F_mr, M_mr, ld_mr, kin_mr = _main_rotor_body_loads(loc["mr"], om, u, a_mr, zd["lambda"], zd["delta"], P, rho,
                                                       harmonics)
    F_tr, M_tr, ld_tr, kin_tr, k_bl = _tail_rotor_body_loads(loc["tr"], om, u, a_tr, zd["lambdaTR"], zd["deltaTR"],
                                                             P, rho)
    vi = (kin_mr.muz - zd["lambda"]) * P["mr_omega"] * P["mr_radius"]
    vi_tr = (kin_tr.muz - zd["lambdaTR"]) * P["tr_omega"] * P["tr_radius"]
    F_fus, M_fus, info_fus = fuselage.loads(loc["fus"], om, vi, P, rho)
    wake = _tail_wake(kin_mr, zd["lambda"], zd["a1"], P)
    vb_hs, vb_vf = _tail_wake_shift(loc["hs"], loc["vf"], vi, kin_mr.mux, zd["lambda"], wake, P)
    F_hs, M_hs, info_hs = empennage.stabilator_loads(vb_hs, om, vi, zd["i_HS"], kin_mr.mux, zd["lambda"], P, rho)
    F_vf, M_vf, info_vf = empennage.fin_loads(vb_vf, om, vi, vi_tr, kin_mr.mux, zd["lambda"], P, rho)
    parts = {"mr": (F_mr, M_mr), "tr": (F_tr, M_tr), "fus": (F_fus, M_fus), "hs": (F_hs, M_hs), "vf": (F_vf, M_vf)}
    return dict(z=zd, parts=parts, ld_mr=ld_mr, ld_tr=ld_tr, kin_mr=kin_mr, kin_tr=kin_tr, vi=vi, vi_tr=vi_tr,
                fus=info_fus, hs=info_hs, vf=info_vf, k_bl=k_bl, wake=wake)


def wrench(vb, om, u, z, P, rho, wind=None, harmonics=None):
    """Aerodynamic force ``F`` (lb) and moment ``M`` about the c.g. (ft lb), body axes, 3x1 each.

    Sum of main rotor, tail rotor, fuselage, stabilator and fin for the rotor state ``z`` (see
    :func:`rotor_state`). Affine in ``u`` for fixed ``z``. Gravity is not included.
    ``vb`` is the c.g. velocity relative to the ground in still air; ``wind`` (None: still
    air) gives the air velocity at each of :data:`AIR_POINTS` in body axes (ft/s), which each
    component subtracts from its own velocity. ``harmonics``: the main rotor's induced inflow
    harmonics ``(lambda_1s, lambda_1c)`` of :func:`main_rotor_dynamics` (None: none, or the
    steady ones of ``mr_inflow_gradient``).
    """
    F, M, _, _ = wrench_and_power(vb, om, u, z, P, rho, wind, harmonics)
    return F, M


def wrench_and_power(vb, om, u, z, P, rho, wind=None, harmonics=None):
    """``(F, M, P_mr, P_tr)``: :func:`wrench` and the main- and tail-rotor shaft powers
    ``Q Omega`` (ft lb/s) for the rotor state ``z``."""
    ev = _evaluate(vb, om, u, z, P, rho, wind, harmonics)
    F = [0.0, 0.0, 0.0]
    M = [0.0, 0.0, 0.0]
    for Fp, Mp in ev["parts"].values():
        F, M = fr.add(F, Fp), fr.add(M, Mp)
    return ca.vertcat(*F), ca.vertcat(*M), ev["ld_mr"].torque * P["mr_omega"], ev["ld_tr"].torque * P["tr_omega"]


def diagnostics(vb, om, u, z, P, rho, wind=None):
    """Named intermediate results (CasADi scalars) for state ``z``.

    Keys: ``thrust_lb, H_lb, Y_lb, torque_ftlb, hub_roll_ftlb, hub_pitch_ftlb, power_hp_mr,
    power_hp_tr, power_hp_total, mu, mu_z, lambda, lambda_i, vi_fps, CT, a0_deg, a1_deg, b1_deg,
    thrust_tr_lb, torque_tr_ftlb, lambda_tr, vi_tr_fps, CT_tr, a0TR_deg, a1TR_deg, b1TR_deg,
    i_HS_deg, alpha_fus_deg, psi_fus_deg, q_fus_psf, alpha_hs_deg, alpha_vf_deg, wake_hs, wake_vf,
    chi_wake_deg, k_zt, k_xt, tr_blockage, thrust_tr_net_lb`` and per component ``<c>_X_lb, <c>_Y_lb, <c>_Z_lb, <c>_L_ftlb, <c>_M_ftlb, <c>_N_ftlb`` for
    ``c`` in ``mr, tr, fus, hs, vf`` (body axes at the c.g.). ``H`` is + aft, ``Y`` + right (shaft
    axes); powers are shaft powers ``Q Omega`` in hp; angles of attack include downwash.
    ``chi_wake_deg``, ``k_zt``, ``k_xt``: GenHel's wake skew (deg) and tail interference factors
    (computed whatever ``tail_wake_model``; used only when it is 1); ``tr_blockage`` the fin
    blockage factor and ``thrust_tr_net_lb`` the tail-rotor thrust after it (``thrust_tr_lb``
    is the rotor's own).
    """
    ev = _evaluate(vb, om, u, z, P, rho, wind)
    zd, ld, lt, km = ev["z"], ev["ld_mr"], ev["ld_tr"], ev["kin_mr"]
    area_mr = ca.pi * P["mr_radius"] ** 2 * rho * (P["mr_omega"] * P["mr_radius"]) ** 2
    area_tr = ca.pi * P["tr_radius"] ** 2 * rho * (P["tr_omega"] * P["tr_radius"]) ** 2
    p_mr = ld.torque * P["mr_omega"] / fr.HP
    p_tr = lt.torque * P["tr_omega"] / fr.HP
    d = {
        "thrust_lb": ld.thrust, "H_lb": -ld.fx, "Y_lb": ld.fy, "torque_ftlb": ld.torque,
        "hub_roll_ftlb": ld.roll, "hub_pitch_ftlb": ld.pitch,
        "power_hp_mr": p_mr, "power_hp_tr": p_tr, "power_hp_total": p_mr + p_tr,
        "mu": ca.sqrt(km.mux**2 + km.muy**2), "mu_z": km.muz, "lambda": zd["lambda"],
        "lambda_i": km.muz - zd["lambda"], "vi_fps": ev["vi"], "CT": ld.thrust / area_mr,
        "a0_deg": zd["a0"] / fr.DEG, "a1_deg": zd["a1"] / fr.DEG, "b1_deg": zd["b1"] / fr.DEG,
        "thrust_tr_lb": lt.thrust, "torque_tr_ftlb": lt.torque, "lambda_tr": zd["lambdaTR"],
        "vi_tr_fps": ev["vi_tr"], "CT_tr": lt.thrust / area_tr,
        "a0TR_deg": zd["a0TR"] / fr.DEG, "a1TR_deg": zd["a1TR"] / fr.DEG, "b1TR_deg": zd["b1TR"] / fr.DEG,
        "i_HS_deg": zd["i_HS"] / fr.DEG,
        "alpha_fus_deg": ev["fus"]["alpha"] / fr.DEG, "psi_fus_deg": ev["fus"]["psi"] / fr.DEG,
        "q_fus_psf": ev["fus"]["q"],
        "alpha_hs_deg": ev["hs"]["alpha"] / fr.DEG, "alpha_vf_deg": ev["vf"]["alpha"] / fr.DEG,
        "wake_hs": ev["hs"]["wake"], "wake_vf": ev["vf"]["wake"],
        "chi_wake_deg": ev["wake"]["chi_deg"], "k_zt": ev["wake"]["kzt"], "k_xt": ev["wake"]["kxt"],
        "tr_blockage": ev["k_bl"], "thrust_tr_net_lb": ev["k_bl"] * lt.thrust,
    }
    for name, (Fp, Mp) in ev["parts"].items():
        for axis, val in zip("XYZ", Fp):
            d[f"{name}_{axis}_lb"] = val
        for axis, val in zip("LMN", Mp):
            d[f"{name}_{axis}_ftlb"] = val
    return d
