"""Quasi-steady rotor: first-harmonic flapping, uniform inflow, blade-element loads.

This is the rotor of NASA TM-84281 (Talbot et al. 1982) with the flapping made quasi-steady, as the
twin-lift paper uses it (Prasad, Mittal & Schrage, Eqs. 39-41); it serves both the main rotor and
the tail rotor (``docs/uh60.md`` section 2, ``uh60-model.md`` sections 2 and 3.2).

Assumptions (those of TM-84281's closed forms): rigid blades flapping about an offset hinge at
``e = eps R`` with an optional spring and pitch-flap coupling ``theta -> theta - K1 beta``; linear
lift with slope ``a`` and constant profile drag ``delta`` (small angles, no stall, no reverse-flow
correction, no tip loss, no root cut-out: the blade runs from the hinge to the tip); uniform inflow
``lambda``; first-harmonic flapping ``beta = a0 - a1 cos(psi) - b1 sin(psi)`` whose coefficients
are constant (quasi-steady), found by harmonic balance of the flap equation about the hinge

    beta'' + P^2 beta = (gamma/2) int_eps^1 (x - eps) l dx + 2 h_s (pb cos psi - qb sin psi) - w_g,

``P^2 = 1 + K_beta/(I_beta Omega^2) + e S_beta/I_beta``, ``h_s = 1 + e S_beta/I_beta``,
``w_g = S_beta g/(I_beta Omega^2)``, ``(.)' = d/dpsi``. Nondimensional section velocities
(``x = r/R``; azimuth ``psi`` from the aft position in the sense of rotation, counter-clockwise
seen from the thrust side):

    u_T = x + mu_x sin psi + mu_y cos psi
    u_P = lambda + x (pb sin psi + qb cos psi) - (x - eps) beta' - beta (mu_x cos psi - mu_y sin psi)
    theta = theta0 + theta_t x - A1 cos psi - B1 sin psi - K1 beta
    l   = theta u_T^2 + u_P u_T                      (lift,         x 1/2 rho a c (Omega R)^2)
    f_t = theta u_T u_P + u_P^2 - (delta/a) u_T^2    (in-plane, + along the blade's motion)

Everything is written in **hub-body (shaft) axes**: ``mu_x, mu_y`` are the in-plane hub velocity
components, ``A1, B1`` the cyclic and ``a1, b1`` the flapping in those axes. There is no hub-wind
rotation, hence no singularity at ``mu = 0`` (the exact-hover trim of the twin-lift is regular).
TM-84281 writes the same integrals in hub-wind axes in closed form; ``tests/tm84281_forms.py``
transcribes those forms and the tests show both agree to the O(eps^3) terms the closed forms
drop, after one correction of the transcription (``docs/uh60.md`` section 8).

The integrals are evaluated by quadrature that is *exact* for these integrands: they are
polynomials of degree <= 4 in ``x`` (3-point Gauss-Legendre on ``[eps, 1]`` is exact to degree 5)
and trigonometric polynomials of degree <= 5 in ``psi`` (the ``N_AZIMUTH = 8``-point rule is
exact below degree 8). Only CasADi operations are used: every input may be a float or a CasADi
SX/MX expression.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import casadi as ca
import numpy as np

N_AZIMUTH = 8
"""Azimuth points of the quadrature (exact for harmonics below 8; the integrands reach 5)."""
N_RADIAL = 3
"""Gauss-Legendre points from hinge to tip (exact for polynomials of degree <= 5)."""
N_NEWTON = 14
"""Unrolled Newton steps of the inflow equation (see docs/uh60.md for the convergence check)."""

_GL_XI, _GL_W = np.polynomial.legendre.leggauss(N_RADIAL)


class RotorData(NamedTuple):
    """Rotor constants (floats or CasADi expressions). Units: ft, slug, s, lb, rad."""

    radius: object
    """R, ft."""
    omega: object
    """Rotor speed Omega, rad/s."""
    blades: object
    """Number of blades b."""
    chord: object
    """Blade chord c, ft."""
    lift_slope: object
    """Section lift-curve slope a, 1/rad."""
    twist: object
    """Linear twist theta_t (tip minus root), rad; pitch theta0 + theta_t r/R."""
    eps: object
    """Hinge offset ratio e/R."""
    lock: object
    """Lock number gamma = rho a c R^4 / I_beta at the current density."""
    p2: object
    """Structural flap frequency squared P^2 = 1 + K_beta/(I_beta Omega^2) + e S_beta/I_beta."""
    hs: object
    """h_s = 1 + e S_beta/I_beta (gyroscopic hub-rate terms)."""
    k1: object
    """Pitch-flap coupling tan(delta3)."""
    w_g: object
    """Blade-weight coning term S_beta g/(I_beta Omega^2), rad."""
    k_hub: object
    """Hub stiffness b/2 (K_beta + e S_beta Omega^2), ft lb/rad (hinge-offset hub moment)."""
    delta0: object
    """Profile drag law delta = delta0 + delta2 (6 C_T/(a sigma))^2 (TM-84281 p. 20)."""
    delta2: object

    @property
    def sigma(self):
        """Solidity b c/(pi R)."""
        return self.blades * self.chord / (math.pi * self.radius)

    def k_t(self, rho):
        """K_T = b/2 rho a c R (Omega R)^2, lb: force scale of the nondimensional loads."""
        return 0.5 * self.blades * rho * self.lift_slope * self.chord * self.radius * (self.omega * self.radius) ** 2


class Kinematics(NamedTuple):
    """Nondimensional hub motion in hub-body axes."""

    mux: object
    """u_H/(Omega R): in-plane hub velocity relative to the air along x_H (forward)."""
    muy: object
    """v_H/(Omega R): along y_H."""
    muz: object
    """w_H/(Omega R): along z_H (down, i.e. + when air flows up through the disk)."""
    pb: object
    """p_H/Omega: hub angular velocity about x_H."""
    qb: object
    """q_H/Omega: about y_H."""


def hub_kinematics(vb, om, arm, axes, omega, radius) -> Kinematics:
    """Nondimensional motion of a hub at `arm` (ft, body axes from the c.g.) in the rotor's
    axes (x, y, z unit vectors in body axes): V_H = V + omega x r_H, divided by Omega R,
    and the body rates divided by Omega."""
    from . import frames as fr
    x, y, z = axes
    vh = fr.point_velocity(vb, om, arm)
    tip = omega * radius
    return Kinematics(mux=fr.dot(vh, x) / tip, muy=fr.dot(vh, y) / tip, muz=fr.dot(vh, z) / tip,
                      pb=fr.dot(om, x) / omega, qb=fr.dot(om, y) / omega)


class FlapSystem(NamedTuple):
    """Harmonic balance K a = f0 + fl lambda, and thrust bracket T = t0 + tl lambda + ta . a."""

    K: object
    f0: object
    fl: object
    t0: object
    tl: object
    ta: tuple


class Loads(NamedTuple):
    """Rotor loads on the airframe, hub-body axes (x_H, y_H, z_H = shaft down)."""

    thrust: object
    """T, lb, along -z_H."""
    fx: object
    """In-plane force along x_H, lb (= -H, H positive aft)."""
    fy: object
    """In-plane force along y_H, lb (= Y)."""
    torque: object
    """Q, ft lb, absorbed torque; acts on the airframe as +Q z_H."""
    roll: object
    """Hub moment about x_H, ft lb (hinge offset)."""
    pitch: object
    """Hub moment about y_H, ft lb (hinge offset)."""


def _radial_nodes(eps):
    """Gauss-Legendre nodes and weights on [eps, 1] (eps may be symbolic)."""
    half = (1 - eps) / 2
    return [(eps + half * (float(t) + 1), half * float(w)) for t, w in zip(_GL_XI, _GL_W)]


def _azimuth_nodes(n_az):
    return [(math.cos(2 * math.pi * k / n_az), math.sin(2 * math.pi * k / n_az)) for k in range(n_az)]


# basis of the flapping: (beta, beta', beta'') for unit a0, a1, b1 at (cos psi, sin psi)
def _flap_basis(c, s):
    return ((1.0, 0.0, 0.0), (-c, s, c), (-s, -c, s))


def flapping_quadrature(kin: Kinematics, theta0, A1, B1, rd: RotorData, n_az: int = N_AZIMUTH,
                        _polynomial: bool = False) -> FlapSystem:
    """Quasi-steady flapping equations and thrust bracket by exact quadrature (the
    definition; :func:`flapping_system` evaluates the same sums in closed form).

    Harmonic balance of the flap equation (module docstring), rows ordered and signed as in
    TM-84281 / ``uh60-model.md`` 2.2: row 0 the mean, row 1 minus the cos psi harmonic (mainly sets
    b1), row 2 minus the sin psi harmonic (mainly sets a1). Unknowns ``a = (a0, a1, b1)`` rad.

    Returns ``K`` (3x3), ``f0``, ``fl`` (3) with ``K a = f0 + fl lambda``, and the nondimensional
    thrust ``T/K_T = t0 + tl lambda + ta . a``. All are affine in ``(theta0, A1, B1)``.
    """
    eps, gam, k1 = rd.eps, rd.lock, rd.k1
    nodes = _radial_nodes(eps)
    K = [[0.0] * 3 for _ in range(3)]
    f0 = [0.0] * 3
    fl = [0.0] * 3
    t0 = tl = 0.0
    ta = [0.0] * 3
    for c, s in _azimuth_nodes(n_az):
        basis = _flap_basis(c, s)
        m_r = kin.mux * c - kin.muy * s
        rate = kin.pb * s + kin.qb * c
        res_j = [0.0] * 3   # flap-equation residual per unit a_j
        lift_j = [0.0] * 3  # radial integral of the lift per unit a_j
        mom_c = mom_l = lift_c = lift_l = 0.0
        for x, w in nodes:
            ut = x + kin.mux * s + kin.muy * c
            for j, (b, bp, _) in enumerate(basis):
                up = -(x - eps) * bp - b * m_r
                l_j = -k1 * b * ut * ut + up * ut
                res_j[j] = res_j[j] + w * (x - eps) * l_j
                lift_j[j] = lift_j[j] + w * l_j
            th = theta0 + rd.twist * x - A1 * c - B1 * s
            l_c = th * ut * ut + x * rate * ut
            mom_c = mom_c + w * (x - eps) * l_c
            mom_l = mom_l + w * (x - eps) * ut
            lift_c = lift_c + w * l_c
            lift_l = lift_l + w * ut
        r_j = [bpp + rd.p2 * b - gam / 2 * res_j[j] for j, (b, _, bpp) in enumerate(basis)]
        r_0 = -gam / 2 * mom_c - 2 * rd.hs * (kin.pb * c - kin.qb * s) + rd.w_g
        r_l = -gam / 2 * mom_l
        for i, wt in enumerate((1.0 / n_az, -2.0 * c / n_az, -2.0 * s / n_az)):
            for j in range(3):
                K[i][j] = K[i][j] + wt * r_j[j]
            f0[i] = f0[i] - wt * r_0
            fl[i] = fl[i] - wt * r_l
        t0 = t0 + lift_c / n_az
        tl = tl + lift_l / n_az
        for j in range(3):
            ta[j] = ta[j] + lift_j[j] / n_az
    return _flap_system(K, f0, fl, t0, tl, ta, _polynomial)


def _flap_system(K, f0, fl, t0, tl, ta, polynomial: bool = False):
    if polynomial:  # the expansion in _flap_terms: plain lists of _Poly
        return [K[i][j] for i in range(3) for j in range(3)] + list(f0) + list(fl) + [t0, tl] + list(ta)
    return FlapSystem(ca.blockcat(K), ca.vertcat(*f0), ca.vertcat(*fl), t0, tl, tuple(ta))



class _Poly:
    """A polynomial with float coefficients, ``{exponents: coefficient}`` over ``n``
    variables: just enough arithmetic (+, -, *, / by a number) to expand the quadratures
    of this module exactly.

    Written here rather than taken from SymPy: it expands the 24-node sums in about 0.1 s
    with no import (SymPy's import alone is about 1 s of every cold start), and numpy's
    polynomials stop at three variables."""

    __slots__ = ("terms", "n")

    def __init__(self, terms, n):
        self.terms, self.n = terms, n

    @staticmethod
    def variables(n):
        return [_Poly({tuple(int(i == k) for i in range(n)): 1.0}, n) for k in range(n)]

    def _of(self, v):
        if isinstance(v, _Poly):
            return v
        return _Poly({(0,) * self.n: float(v)} if v != 0 else {}, self.n)

    def __add__(self, o):
        t = dict(self.terms)
        for e, c in self._of(o).terms.items():
            t[e] = t.get(e, 0.0) + c
        return _Poly(t, self.n)

    __radd__ = __add__

    def __neg__(self):
        return _Poly({e: -c for e, c in self.terms.items()}, self.n)

    def __sub__(self, o):
        return self + -self._of(o)

    def __rsub__(self, o):
        return self._of(o) + -self

    def __mul__(self, o):
        t = {}
        for e1, c1 in self.terms.items():
            for e2, c2 in self._of(o).terms.items():
                e = tuple(i + j for i, j in zip(e1, e2))
                t[e] = t.get(e, 0.0) + c1 * c2
        return _Poly(t, self.n)

    __rmul__ = __mul__

    def __truediv__(self, o):
        return self * (1.0 / float(o))

    def split(self, n_state: int, tol: float = 1e-13):
        """``((state exponents, ((constant exponents, coefficient), ...)), ...)``: the terms
        grouped by their first n_state variables; coefficients below tol dropped."""
        by_state = {}
        for e, c in sorted(self.terms.items()):
            if abs(c) > tol:
                by_state.setdefault(e[:n_state], []).append((e[n_state:], c))
        return tuple((s, tuple(t)) for s, t in by_state.items())


# the variables of the expansion: the motion and controls, then the rotor constants
_FLAP_STATE = ("mux", "muy", "pb", "qb", "theta0", "A1", "B1")
_FLAP_CONST = ("eps", "lock", "k1", "p2", "hs", "w_g", "twist")
_FLAP_VARS = _FLAP_STATE + _FLAP_CONST


@functools.lru_cache(maxsize=None)
def _flap_terms(n_az: int):
    """The entries of :func:`flapping_quadrature` expanded as polynomials: for each entry
    (K row-major, f0, fl, t0, tl, ta), ``((state exponents, ((constant exponents,
    coefficient), ...)), ...)``. Coefficients below 1e-13 are the trigonometric sums that
    vanish exactly (an 8-point rule: orthogonality of the harmonics below 8) and are dropped."""
    v = dict(zip(_FLAP_VARS, _Poly.variables(len(_FLAP_VARS))))
    kin = Kinematics(v["mux"], v["muy"], 0.0, v["pb"], v["qb"])
    rd = RotorData(*[v.get(f, 0.0) for f in RotorData._fields])
    raw = flapping_quadrature(kin, v["theta0"], v["A1"], v["B1"], rd, n_az, _polynomial=True)
    return tuple(v["mux"]._of(p).split(len(_FLAP_STATE)) for p in raw)


def _monomial(values, exps, cache):
    """prod values[i]**exps[i], built from smaller monomials kept in `cache`."""
    if exps in cache:
        return cache[exps]
    i = max(k for k, e in enumerate(exps) if e)
    smaller = exps[:i] + (exps[i] - 1,) + exps[i + 1:]
    m = _monomial(values, smaller, cache) * values[i]
    cache[exps] = m
    return m


def _evaluate_terms(terms, kin: Kinematics, theta0, A1, B1, rd: RotorData):
    """The entries of an expansion (:func:`_flap_terms`, :func:`_moment_terms`) at the motion,
    controls and rotor constants given: sums of products of cached monomials."""
    state = (kin.mux, kin.muy, kin.pb, kin.qb, theta0, A1, B1)
    const = tuple(getattr(rd, f) for f in _FLAP_CONST)
    s_cache, c_cache = {(0,) * len(state): 1.0}, {(0,) * len(const): 1.0}
    vals = []
    for entry in terms:
        total = 0.0
        for s_exp, c_terms in entry:
            coef = 0.0
            for c_exp, c in c_terms:
                coef = coef + c * _monomial(const, c_exp, c_cache)
            total = total + coef * _monomial(state, s_exp, s_cache)
        vals.append(total)
    return vals


def flapping_system(kin: Kinematics, theta0, A1, B1, rd: RotorData, n_az: int = N_AZIMUTH) -> FlapSystem:
    """Quasi-steady flapping equations and thrust bracket (TM-84281 harmonic balance,
    ``uh60-model.md`` 2.2): :func:`flapping_quadrature` in closed form.

    Every entry of the quadrature is a polynomial in the motion and controls (``mu_x, mu_y,
    p/Omega, q/Omega, theta0, A1, B1``: degree <= 2 in ``mu``) whose coefficients are
    polynomials in the rotor constants (``eps, gamma, K1, P^2, h_s, w_g, theta_t``). The
    expansion is made once (:func:`_flap_terms`), so an evaluation costs a sum of 74
    products instead of the 24-node quadrature (209 operations against 1,597 with numbers for
    the constants, 562 against 1,867 with symbols).
    The coefficients depend on the rotor constants only: in a compiled step they are the same
    for every step of a run (``twinlift.flight.simulate`` computes them once). Same values as the
    quadrature to rounding (``tests/test_aero_uh60.py``)."""
    vals = _evaluate_terms(_flap_terms(n_az), kin, theta0, A1, B1, rd)
    K = [vals[0:3], vals[3:6], vals[6:9]]
    return _flap_system(K, vals[9:12], vals[12:15], vals[15], vals[16], vals[17:20])


def flapping_affine(fs: FlapSystem, fixed_coning=0.0, a0_fixed=0.0):
    """Flapping as an affine function of the inflow: ``a(lambda) = a_c + a_l lambda``.

    ``fixed_coning`` selects (may be symbolic, via ``if_else``): 0 solves all three equations
    (coning quasi-steady); 1 keeps ``a0 = a0_fixed`` and solves rows 1-2 for ``a1, b1`` (the
    tail-rotor "option P" of ``uh60-model.md`` 3.2, paper Eq. 40).
    """
    K = fs.K
    a_c = ca.solve(K, fs.f0)
    a_l = ca.solve(K, fs.fl)
    if isinstance(fixed_coning, (int, float)) and float(fixed_coning) == 0.0:
        return a_c, a_l
    Kc = K[1:, 1:]
    cyc_c = ca.solve(Kc, fs.f0[1:] - K[1:, 0] * a0_fixed)
    cyc_l = ca.solve(Kc, fs.fl[1:])
    fix_c = ca.vertcat(a0_fixed, cyc_c)
    fix_l = ca.vertcat(0.0, cyc_l)
    return ca.if_else(fixed_coning, fix_c, a_c), ca.if_else(fixed_coning, fix_l, a_l)


def thrust_coefficient_affine(fs: FlapSystem, a_c, a_l, rd: RotorData):
    """``C_T(lambda) = ct0 + ct1 lambda`` with the flapping of :func:`flapping_affine`."""
    k = rd.lift_slope * rd.sigma / 2
    c0 = fs.t0 + sum(fs.ta[j] * a_c[j] for j in range(3))
    c1 = fs.tl + sum(fs.ta[j] * a_l[j] for j in range(3))
    return k * c0, k * c1


class MomentSystem(NamedTuple):
    """First moments of the blade lift about the rotor centre, ``m = <int_eps^1 x l (sin psi,
    cos psi) dx>`` (``l`` as in the module docstring, ``<.>`` the azimuth mean), as an affine
    function of the inflow, the hub rates and the flapping:
    ``m = m0 + ml lambda + mr (pb - pb0, qb - qb0) + ma a``.
    Each field is a pair (sin row, cos row): ``m0``, ``ml`` numbers, ``mr`` and ``ma`` tuples of 2
    and 3 (``d/d(pb, qb)`` and ``d/d(a0, a1, b1)``); ``m0`` holds the controls, twist and the rates
    of the kinematics given."""

    m0: tuple
    ml: tuple
    mr: tuple
    ma: tuple

    def at(self, a, lam):
        """``m`` (sin, cos) at flapping ``a`` and inflow ``lam`` (the rates of ``m0``)."""
        return tuple(self.m0[i] + self.ml[i] * lam + sum(self.ma[i][j] * a[j] for j in range(3)) for i in range(2))


def moment_quadrature(kin: Kinematics, theta0, A1, B1, rd: RotorData, n_az: int = N_AZIMUTH,
                      _polynomial: bool = False) -> MomentSystem:
    """The lift's first moments of :class:`MomentSystem` by exact quadrature (the definition;
    :func:`moment_system` evaluates the same sums in closed form). The integrands are of degree
    <= 4 in ``x`` and of trigonometric degree <= 4 in ``psi``, so the rules of
    :func:`flapping_quadrature` are exact. They are the aerodynamic roll and pitch moments of
    the disk loading about the hub centre: ``C_L = -(a sigma/2) m[0]``, ``C_M = -(a sigma/2) m[1]``
    (blade at ``x R (-cos psi, sin psi, 0)`` in shaft axes, lift along ``-z_H``), the forcing
    of Pitt-Peters' first-harmonic inflow (``twinlift.aero.uh60.main_rotor_dynamics``)."""
    eps, k1 = rd.eps, rd.k1
    nodes = _radial_nodes(eps)
    m0 = [0.0, 0.0]
    ml = [0.0, 0.0]
    mr = [[0.0, 0.0], [0.0, 0.0]]
    ma = [[0.0] * 3, [0.0] * 3]
    for c, s in _azimuth_nodes(n_az):
        basis = _flap_basis(c, s)
        m_r = kin.mux * c - kin.muy * s
        rate = kin.pb * s + kin.qb * c
        mom_c = mom_l = mom_p = mom_q = 0.0
        mom_j = [0.0] * 3
        for x, w in nodes:
            ut = x + kin.mux * s + kin.muy * c
            th = theta0 + rd.twist * x - A1 * c - B1 * s
            mom_c = mom_c + w * x * (th * ut * ut + x * rate * ut)
            mom_l = mom_l + w * x * ut
            mom_p = mom_p + w * x * x * s * ut
            mom_q = mom_q + w * x * x * c * ut
            for j, (b, bp, _) in enumerate(basis):
                up = -(x - eps) * bp - b * m_r
                mom_j[j] = mom_j[j] + w * x * (-k1 * b * ut * ut + up * ut)
        for i, h in enumerate((s / n_az, c / n_az)):
            m0[i] = m0[i] + h * mom_c
            ml[i] = ml[i] + h * mom_l
            mr[i][0] = mr[i][0] + h * mom_p
            mr[i][1] = mr[i][1] + h * mom_q
            for j in range(3):
                ma[i][j] = ma[i][j] + h * mom_j[j]
    if _polynomial:
        return m0 + ml + mr[0] + mr[1] + ma[0] + ma[1]
    return MomentSystem(tuple(m0), tuple(ml), (tuple(mr[0]), tuple(mr[1])), (tuple(ma[0]), tuple(ma[1])))


@functools.lru_cache(maxsize=None)
def _moment_terms(n_az: int):
    """:func:`moment_quadrature` expanded as polynomials (as :func:`_flap_terms`)."""
    v = dict(zip(_FLAP_VARS, _Poly.variables(len(_FLAP_VARS))))
    kin = Kinematics(v["mux"], v["muy"], 0.0, v["pb"], v["qb"])
    rd = RotorData(*[v.get(f, 0.0) for f in RotorData._fields])
    raw = moment_quadrature(kin, v["theta0"], v["A1"], v["B1"], rd, n_az, _polynomial=True)
    return tuple(v["mux"]._of(p).split(len(_FLAP_STATE)) for p in raw)


def moment_system(kin: Kinematics, theta0, A1, B1, rd: RotorData, n_az: int = N_AZIMUTH) -> MomentSystem:
    """:func:`moment_quadrature` in closed form (the expansion of :func:`flapping_system`): the
    same values to rounding (``tests/test_aero_uh60.py``), about 100 operations with numbers
    for the rotor constants."""
    v = _evaluate_terms(_moment_terms(n_az), kin, theta0, A1, B1, rd)
    return MomentSystem((v[0], v[1]), (v[2], v[3]), ((v[4], v[5]), (v[6], v[7])), (tuple(v[8:11]), tuple(v[11:14])))


def solve_inflow(ct0, ct1, kin: Kinematics, eps_inflow, n_iter: int = N_NEWTON, extra=None):
    """Uniform inflow from Glauert's law (TM-84281 p. 12, ``uh60-model.md`` 2.4).

    Glauert: ``lambda = mu_z - lambda_i``, ``lambda_i = C_T/(2 sqrt(mu^2 + lambda^2))``, with the
    thrust ``C_T = ct0 + ct1 lambda`` of the flapping solved at that inflow. It is solved in the
    momentum form

        h(lambda) = C_T(lambda) + 2 (lambda - mu_z) sqrt(mu^2 + lambda^2 + eps^2) = 0,

    which, unlike ``lambda - mu_z + C_T/(2 sqrt(...))``, has no cusp at ``lambda = 0`` in hover (so
    it also converges at zero and negative thrust), by ``n_iter`` unrolled Newton steps
    (differentiable, fixed cost). ``h' = ct1 + 2 Lambda + 2 lambda (lambda - mu_z)/Lambda >= ct1``
    outside the vortex-ring region (steep descent, where momentum theory itself fails), so the
    slope is floored at ``ct1`` to keep steps bounded there. Start:
    ``lambda = mu_z - C_T*/(2 sqrt(mu^2 + |C_T*|/2))``, ``C_T* = C_T(mu_z)``, exact in the hover
    and high-speed limits for given thrust. ``lambda`` is + up through the disk. ``extra``: a
    callable ``lambda -> (c, dc/dlambda)``, a thrust term added to ``C_T`` (e.g. the inflow
    gradient's, ``twinlift.aero.uh60``); zero at ``lambda = mu_z``, so the start is unchanged.
    """
    mu2 = kin.mux * kin.mux + kin.muy * kin.muy
    e2 = eps_inflow * eps_inflow
    ct_star = ct0 + ct1 * kin.muz
    abs_ct = ca.sqrt(ct_star * ct_star + e2)
    lam = kin.muz - ct_star / (2 * ca.sqrt(mu2 + abs_ct / 2))
    for _ in range(n_iter):
        big = ca.sqrt(mu2 + lam * lam + e2)
        h = ct0 + ct1 * lam + 2 * (lam - kin.muz) * big
        dh = ct1 + 2 * big + 2 * lam * (lam - kin.muz) / big
        if extra is not None:
            c, dc = extra(lam)
            h, dh = h + c, dh + dc
        lam = lam - h / ca.fmax(dh, ct1)
    return lam


def inflow_residual(lam, ct, kin: Kinematics, eps_inflow):
    """Residual of Glauert's law in its original form, ``lambda - mu_z + C_T/(2 sqrt(mu^2 + lambda^2 + eps^2))``."""
    mu2 = kin.mux * kin.mux + kin.muy * kin.muy
    return lam - kin.muz + ct / (2 * ca.sqrt(mu2 + lam * lam + eps_inflow * eps_inflow))


def profile_drag(ct, rd: RotorData):
    """delta = delta0 + delta2 (6 C_T/(a sigma))^2 (TM-84281 p. 20)."""
    return rd.delta0 + rd.delta2 * (6 * ct / (rd.lift_slope * rd.sigma)) ** 2


def loads(kin: Kinematics, theta0, A1, B1, a, lam, delta, rd: RotorData, rho, n_az: int = N_AZIMUTH) -> Loads:
    """Rotor forces and moments for given flapping, inflow and profile drag (hub-body axes).

    Blade-element integrals (module docstring), summed over the ``b`` blades:

    * thrust ``T = K_T <int l dx>``; in-plane ``F = K_T <int (f_t e_t - l beta e_r) dx>`` with
      ``e_t = (sin psi, cos psi)``, ``e_r = (-cos psi, sin psi)`` (``<.>`` = azimuth mean);
    * torque ``Q = -K_T R <int x f_t dx>``;
    * hub moments from the vertical hinge shear at radius ``e``, ``S = 1/2 rho a c (Omega R)^2 R
      int l dx - S_beta beta_tt``, plus the flap spring:
      ``roll = -K_T e <int l dx sin psi> + k_hub b1``, ``pitch = -K_T e <int l dx cos psi> + k_hub a1``.

    ``a = (a0, a1, b1)`` rad (hub-body axes), ``lam`` the inflow ratio, ``delta`` the profile drag
    coefficient. For fixed ``a, lam, delta`` the loads are affine in ``(theta0, A1, B1)``.
    """
    eps = rd.eps
    a0, a1, b1 = a[0], a[1], a[2]
    nodes = _radial_nodes(eps)
    d_a = delta / rd.lift_slope
    t = fx = fy = q = sc = ss = 0.0
    for c, s in _azimuth_nodes(n_az):
        beta = a0 - a1 * c - b1 * s
        beta_p = a1 * s - b1 * c
        m_r = kin.mux * c - kin.muy * s
        rate = kin.pb * s + kin.qb * c
        lift_int = q_int = fx_n = fy_n = 0.0
        for x, w in nodes:
            ut = x + kin.mux * s + kin.muy * c
            up = lam + x * rate - (x - eps) * beta_p - beta * m_r
            th = theta0 + rd.twist * x - A1 * c - B1 * s - rd.k1 * beta
            lift = th * ut * ut + up * ut
            f_t = th * ut * up + up * up - d_a * ut * ut
            lift_int = lift_int + w * lift
            fx_n = fx_n + w * (f_t * s + lift * beta * c)
            fy_n = fy_n + w * (f_t * c - lift * beta * s)
            q_int = q_int + w * x * f_t
        t = t + lift_int
        fx = fx + fx_n
        fy = fy + fy_n
        q = q - q_int
        sc = sc + lift_int * c
        ss = ss + lift_int * s
    kt = rd.k_t(rho) / n_az
    e = eps * rd.radius
    return Loads(
        thrust=kt * t,
        fx=kt * fx,
        fy=kt * fy,
        torque=kt * rd.radius * q,
        roll=-kt * e * ss + rd.k_hub * b1,
        pitch=-kt * e * sc + rd.k_hub * a1,
    )


def quasi_steady_state(kin: Kinematics, theta0, A1, B1, rd: RotorData, eps_inflow,
                       fixed_coning=0.0, a0_fixed=0.0, n_iter: int = N_NEWTON):
    """Flapping, inflow and profile drag of the quasi-steady rotor for given controls.

    Returns ``(a, lam, delta, ct)``: flapping ``(a0, a1, b1)`` rad in hub-body axes (CasADi
    column), inflow ratio, profile-drag coefficient and thrust coefficient, all consistent
    (``lam`` solves Glauert's law with the thrust of this flapping; ``delta`` from that thrust).
    """
    fs = flapping_system(kin, theta0, A1, B1, rd)
    a_c, a_l = flapping_affine(fs, fixed_coning, a0_fixed)
    ct0, ct1 = thrust_coefficient_affine(fs, a_c, a_l, rd)
    lam = solve_inflow(ct0, ct1, kin, eps_inflow, n_iter)
    a = a_c + a_l * lam
    ct = ct0 + ct1 * lam
    return a, lam, profile_drag(ct, rd), ct
