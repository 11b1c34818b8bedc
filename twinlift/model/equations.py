"""The twin-lift multibody model at run time: x' = f(x, w) from the generated functions.

    x1' = E(x1) x2,   M(x1) x2' = r(x1, x2, w)          (paper Eqs. 37-38)

x (48) = x1 then x2 in the order of Eqs. 34-35; w (24) = for each body (helicopter 1,
helicopter 2, bar, load) the external force at its c.g. in inertial axes (lb, gravity not
included) then the external moment about its c.g. in body axes (ft lb). Units ft, slug,
s, lb, rad; z down.

Constraint stabilization (inelastic cables): the generated equations impose the cable
constraints at acceleration level (the paper's method), so lengths drift slowly with the
integration error. twinlift removes the drift by projection after each integration step
(``project``): a few Gauss-Newton steps bring the positions back onto |r_i| = l_i, then
the velocities are projected onto the constraint tangent space, both in the mass metric.
Projection was chosen over Baumgarte terms because it keeps the lengths exact to
rounding whatever the step size and adds no stiff, tuned terms to the dynamics.
"""

from __future__ import annotations

import functools
from typing import Mapping

import casadi as ca
import numpy as np

from .. import artifacts, vocabulary
from . import params as _params
from ..errors import ConfigError

NX1 = 24
NX = 48
NW = 24
CABLE_MODELS = vocabulary.CABLES


def _check_cables(cables: str) -> None:
    vocabulary.check("cables", cables, CABLE_MODELS)


def as_vector(name: str, value, size: int) -> np.ndarray:
    """value as a real float vector of `size` entries, or ConfigError (one line) saying why."""
    if value is None:
        raise ConfigError(f"{name}: expected {size} numbers, got None")
    try:
        arr = np.asarray(value)
    except Exception:  # noqa: BLE001 - whatever cannot become an array
        raise ConfigError(f"{name}: expected {size} numbers, got {type(value).__name__}") from None
    if np.iscomplexobj(arr):
        raise ConfigError(f"{name}: expected real numbers, got complex ones")
    try:
        arr = arr.astype(float).reshape(-1)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected {size} numbers, got {arr.dtype} entries") from None
    if arr.size != size:
        raise ConfigError(f"{name}: expected {size} numbers, got {arr.size}")
    return arr


def fn(name: str, cables: str | None = None) -> ca.Function:
    """A generated function (see generated/manifest.json for the list)."""
    return artifacts.function(name, cables)


def solve(A, b):
    """A^-1 b. For SX: CasADi's sparse Householder QR (qr_sparse, with its fill-reducing
    orderings) instead of ca.solve's dense-pattern QR: for the 24 x 24 mass matrix M of
    Eq. 38 (118 nonzeros) 3,800 operations instead of 12,800, as accurate (a QR either
    way; tests/test_multibody.py). Anything else: ca.solve."""
    if isinstance(A, ca.SX):
        V, R, beta, prinv, pc = ca.qr_sparse(A)
        return ca.qr_solve(b, V, R, beta, prinv, pc)
    return ca.solve(A, b)


def accelerations(x, w, p, cables: str):
    """Symbolic x2' and T for CasADi x (48), w (24), p: the solve of Eq. 38.

    Works with SX or MX arguments; used to build larger functions (aerodynamics,
    controller, integrator) around the generated multibody equations.
    """
    _check_cables(cables)
    x1, x2 = x[:NX1], x[NX1:]
    M = fn("M", cables)(x1, p)
    r = fn("r", cables)(x1, x2, w, p)
    x2dot = solve(M, r)
    T = fn("tensions", cables)(x1, x2, x2dot, w, p)
    return x2dot, T


def xdot_expr(x, w, p, cables: str):
    """Symbolic (x', T) for CasADi arguments."""
    x1, x2 = x[:NX1], x[NX1:]
    x2dot, T = accelerations(x, w, p, cables)
    return ca.vertcat(ca.mtimes(fn("E")(x1), x2), x2dot), T


@functools.lru_cache(maxsize=None)
def dynamics_function(cables: str = "inelastic") -> ca.Function:
    """CasADi Function (x, w, p) -> (xdot, T) of the multibody model."""
    x = ca.SX.sym("x", NX)
    w = ca.SX.sym("w", NW)
    p = ca.SX.sym("p", len(_params.names()))
    xd, T = xdot_expr(x, w, p, cables)
    return ca.Function(f"multibody_{cables}", [x, w, p], [xd, T], ["x", "w", "p"], ["xdot", "T"])


def multibody(x, w, params: Mapping[str, float], cables: str = "inelastic"):
    """Evaluate the multibody model: returns (xdot (48,), T (4,)) as numpy arrays.

    Parameters
    ----------
    x : array (48,)  state x1 then x2 (ft, rad, ft/s, rad/s), paper Eqs. 33-35
    w : array (24,)  external wrenches per body: force at the c.g. in inertial axes (lb,
        gravity excluded), moment about the c.g. in body axes (ft lb)
    params : mapping of parameter names (twinlift.model.params.defaults() gives them all)
    cables : "inelastic" (Eqs. 12, 19 differentiated twice) or "elastic" (Eq. 29)
    """
    _check_cables(cables)
    x = as_vector("x", x, NX)
    w = as_vector("w", w, NW)
    p = _params.vector(params, cables)
    xd, T = dynamics_function(cables)(x, w, p)
    return np.array(xd).reshape(-1), np.array(T).reshape(-1)


def _mass_metric(p):
    """Diagonal mass metric over x1 (and x2): masses and principal inertias per body."""
    names = _params.names()
    get = {k: p[i] for i, k in enumerate(names)}
    d = []
    for n in (1, 2, 3, 4):
        m = get[f"m{n}"]
        d += [m, m, m, get[f"Ixx{n}"], get[f"Iyy{n}"], get[f"Izz{n}"]]
    return ca.vertcat(*d)


def project_expr(x, p, iterations: int = 2):
    """Symbolic projection of x onto the inelastic constraints (positions, then velocities)."""
    x1, x2 = x[:NX1], x[NX1:]
    winv = 1 / _mass_metric(p)
    g, G = fn("constraint"), fn("constraint_jacobian")
    for _ in range(iterations):
        Gk = G(x1, p)
        A = ca.mtimes(Gk, ca.diag(winv))
        x1 = x1 - ca.mtimes(A.T, ca.solve(ca.mtimes(A, Gk.T), g(x1, p)))
    J = fn("J")(x1, p)
    A = ca.mtimes(J, ca.diag(winv))
    x2 = x2 - ca.mtimes(A.T, ca.solve(ca.mtimes(A, J.T), ca.mtimes(J, x2)))
    return ca.vertcat(x1, x2)


@functools.lru_cache(maxsize=None)
def projection_function() -> ca.Function:
    x = ca.SX.sym("x", NX)
    p = ca.SX.sym("p", len(_params.names()))
    return ca.Function("project", [x, p], [project_expr(x, p)], ["x", "p"], ["x_projected"])


def project(x, params: Mapping[str, float]) -> np.ndarray:
    """x with cable lengths restored exactly and velocities tangent to the constraints."""
    x = as_vector("x", x, NX)
    p = _params.vector(params, "inelastic")
    return np.array(projection_function()(x, p)).reshape(-1)


def energy(x, params: Mapping[str, float], cables: str = "inelastic") -> float:
    """Kinetic + gravitational (+ cable strain) energy, ft lb (z down)."""
    _check_cables(cables)
    x = as_vector("x", x, NX)
    p = _params.vector(params, cables)
    return float(fn("energy", cables)(x[:NX1], x[NX1:], p))


def momentum(x, params: Mapping[str, float]) -> np.ndarray:
    """Total linear momentum of the four bodies, slug ft/s, inertial axes."""
    x = as_vector("x", x, NX)
    p = _params.vector(params, "inelastic")
    return np.array(fn("momentum")(x[NX1:], p)).reshape(-1)


def length_error(x, params: Mapping[str, float]) -> np.ndarray:
    """|r_i| - l_i for the four cables, ft."""
    x = as_vector("x", x, NX)
    p = _params.vector(params, "inelastic")
    return np.array(fn("length_error")(x[:NX1], p)).reshape(-1)


def points(x, params: Mapping[str, float]) -> np.ndarray:
    """Inertial positions (3 x 5, ft) of the attachment points 1..5."""
    x = as_vector("x", x, NX)
    p = _params.vector(params, "inelastic")
    return np.array(fn("points")(x[:NX1], p))
