"""Quasi-steady aerodynamics of the load: the 8 x 8 x 20 ft cargo container (body B4).

The paper (Prasad, Mittal & Schrage, section "Aerodynamic Models: Load") uses the fits of its
Ref. 8 (NASA TP-1285, to the Laub & Kodani 1972 wind-tunnel data), which could not be obtained.
This module implements instead a *face-normal* model that respects the 16 symmetries of the box;
its structure follows Greenwell (ICAS 2008), its numbers are engineering choices
(``data/load.yaml``; derivation and sources in ``docs/load_aero.md``).

Load body axes: x along the 20 ft length, y along the 8 ft width, z along the 8 ft height, down.
``va = (u, v, w)`` is the velocity of the load c.g. relative to the air, in body axes (ft/s), and
``om = (p, q, r)`` the body rates (rad/s). With ``d`` = box centroid - c.g. (default 0), the
centroid moves at ``vc = va + om x d`` and

    V    = sqrt(uc^2 + vc^2 + wc^2 + eps^2)                       (regularised speed)
    X    = -1/2 rho S_x C_x   uc  (k |uc|  + (1-k) V)             (end faces)
    Y_s  = -1/2 rho S_y/2 C_y v_s (k |v_s| + (1-k) V_s),  v_s = vc + K_rate r x_s
    Z_s  = -1/2 rho S_z/2 C_z w_s (k |w_s| + (1-k) V_s),  w_s = wc - K_rate q x_s
    V_s  = sqrt(uc^2 + v_s^2 + w_s^2 + eps^2),  x_s = +-x_st       (two stations, half area each)
    F    = (X, Y_+ + Y_-, Z_+ + Z_-)
    L    = 0
    M    = -sum_s (x_s + x_cp0 uc/V) Z_s
    N    = +sum_s (x_s + x_cp0 uc/V) Y_s
    M_cg = (L, M, N) + d x F

|s| means sqrt(s^2 + eps^2). At zero rate the two stations carry equal forces, so the static
model is the single-face form of ``load-aero.md`` 2.2-2.3 with the side and vertical forces
acting at x_cp = x_cp0 u/V (upstream of the centroid for x_cp0 > 0).

All functions use CasADi operations only: inputs and parameter values may be floats, numpy
arrays of length 3, or CasADi SX/MX symbols.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from .. import vocabulary
from ..io import tables

DATA_DIR = Path(__file__).resolve().parent / "data"
LOAD_YAML = DATA_DIR / "load.yaml"
RESOURCE = vocabulary.TABLES["load"]

__all__ = ["load_params", "wrench", "coefficients", "LOAD_YAML"]


def load_params(overrides=None):
    """Load-aerodynamics parameters from ``data/load.yaml`` (dict name -> value).

    ``overrides`` (dict) replaces values by name; an unknown name raises
    ``twinlift.errors.UnknownNameError`` (a KeyError).
    """
    return tables.values(RESOURCE, overrides, what="load aerodynamic parameter")


def _components(x, name):
    """Three scalar components of a length-3 vector (list, numpy, DM, SX, MX)."""
    if isinstance(x, (ca.SX, ca.MX, ca.DM)):
        if x.numel() != 3:
            raise ValueError(f"{name} must have 3 entries, got shape {x.shape}")
        return x[0], x[1], x[2]
    arr = np.asarray(x, dtype=object).reshape(-1)
    if arr.size != 3:
        raise ValueError(f"{name} must have 3 entries, got {arr.size}")
    return arr[0], arr[1], arr[2]


def _face(s, V, S, C, k, eps):
    """Face-normal force of one pair of faces: -S C s (k|s| + (1-k) V), per unit 1/2 rho."""
    return -S * C * s * (k * ca.sqrt(s * s + eps * eps) + (1 - k) * V)


def wrench(va_body, om_body, PL, rho):
    """Aerodynamic force and moment on the container (load body axes).

    Parameters
    ----------
    va_body : length-3, ft/s
        Velocity of the load c.g. relative to the air, load body axes (u, v, w).
    om_body : length-3, rad/s
        Body angular rates (p, q, r) of the load.
    PL : dict
        Parameters from :func:`load_params` (values may be CasADi symbols).
    rho : float or symbol, slug/ft^3
        Air density.

    Returns
    -------
    F, M : 3x1 CasADi (DM for numeric input, SX/MX for symbolic)
        Force (lb) and moment about the c.g. (ft lb), both in load body axes.
    """
    u, v, w = _components(va_body, "va_body")
    p, q, r = _components(om_body, "om_body")
    eps, k = PL["eps"], PL["k"]
    dx, dy, dz = PL["d_x"], PL["d_y"], PL["d_z"]

    # velocity of the box centroid: vc = va + om x d
    uc = u + q * dz - r * dy
    vc = v + r * dx - p * dz
    wc = w + p * dy - q * dx

    half_rho = 0.5 * rho
    V = ca.sqrt(uc * uc + vc * vc + wc * wc + eps * eps)
    nx = uc / V                       # direction cosine of the airspeed on x (0 at rest)

    X = half_rho * _face(uc, V, PL["S_x"], PL["C_x"], k, eps)
    Y = 0
    Z = 0
    N = 0
    M = 0
    for sign in (+1.0, -1.0):
        xs = sign * PL["x_st"]
        vs = vc + PL["K_rate"] * r * xs
        ws = wc - PL["K_rate"] * q * xs
        Vs = ca.sqrt(uc * uc + vs * vs + ws * ws + eps * eps)
        Ys = half_rho * _face(vs, Vs, 0.5 * PL["S_y"], PL["C_y"], k, eps)
        Zs = half_rho * _face(ws, Vs, 0.5 * PL["S_z"], PL["C_z"], k, eps)
        arm = xs + PL["x_cp0"] * nx   # station force acts at x_s shifted upstream by x_cp0 u/V
        Y = Y + Ys
        Z = Z + Zs
        N = N + arm * Ys
        M = M - arm * Zs
    L = 0

    # moment about the c.g. of forces given about the centroid: + d x F
    L = L + dy * Z - dz * Y
    M = M + dz * X - dx * Z
    N = N + dx * Y - dy * X
    return ca.vertcat(X, Y, Z), ca.vertcat(L, M, N)


_COEFF_NAMES = ("CX", "CY", "CZ", "Cl", "Cm", "Cn", "CD", "CL")


def _coefficients_sym(alpha, beta, PL):
    ca_, sa = ca.cos(alpha), ca.sin(alpha)
    cb, sb = ca.cos(beta), ca.sin(beta)
    n = ca.vertcat(ca_ * cb, sb, sa * cb)
    PL0 = dict(PL)
    PL0["eps"] = 0.0                   # exact static coefficients (V = 1 ft/s, no regularisation)
    F, Mo = wrench(n, [0.0, 0.0, 0.0], PL0, 2.0)   # rho = 2, V = 1: qbar = 1 lb/ft^2
    S, lr = PL["S_ref"], PL["l_ref"]
    C = {
        "CX": F[0] / S, "CY": F[1] / S, "CZ": F[2] / S,
        "Cl": Mo[0] / (S * lr), "Cm": Mo[1] / (S * lr), "Cn": Mo[2] / (S * lr),
    }
    C["CD"] = -ca.dot(F, n) / S                      # along -V
    C["CL"] = (F[0] * sa - F[2] * ca_) / S           # along -z_wind, z_wind = (-sin a, 0, cos a)
    return C


def coefficients(alpha, beta, PL):
    """Static force and moment coefficients at angle of attack ``alpha`` and sideslip ``beta`` (rad).

    Directions: alpha = atan2(w, u), beta = asin(v / V), i.e. the unit airspeed vector is
    n = (cos a cos b, sin b, sin a cos b) (alpha in (-pi, pi], beta in [-pi/2, pi/2] cover all).
    Coefficients on S_ref (64 ft^2) and l_ref (20 ft), zero body rates, no regularisation:
    CX, CY, CZ (body-axis forces), Cl, Cm, Cn (body-axis moments about the c.g.),
    CD (drag, along -V) and CL (lift, normal to V in the body x-z plane, positive up for alpha>0).

    Scalars or CasADi symbols give CasADi expressions; numpy arrays (broadcast together) give
    numpy arrays. Returns a dict with the keys above.
    """
    symbolic = any(isinstance(a, (ca.SX, ca.MX)) for a in (alpha, beta)) or any(
        isinstance(v, (ca.SX, ca.MX)) for v in PL.values()
    )
    if symbolic or (np.ndim(alpha) == 0 and np.ndim(beta) == 0):
        C = _coefficients_sym(alpha, beta, PL)
        if symbolic:
            return C
        return {key: float(val) for key, val in C.items()}
    a_arr, b_arr = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(beta, float))
    a_s, b_s = ca.SX.sym("alpha"), ca.SX.sym("beta")
    C = _coefficients_sym(a_s, b_s, PL)
    f = ca.Function("load_coefficients", [a_s, b_s], [ca.vertcat(*[C[k] for k in _COEFF_NAMES])])
    out = np.array(f.map(a_arr.size)(a_arr.reshape(1, -1), b_arr.reshape(1, -1)))
    return {key: out[i].reshape(a_arr.shape) for i, key in enumerate(_COEFF_NAMES)}
