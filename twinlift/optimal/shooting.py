"""Minimum-time control of a linear time-invariant system by direct multiple shooting,
solved with IPOPT (CasADi's Opti): stage 1 of twinlift.optimal, and the machinery the
double-integrator test checks against its bang-bang answer.

    z' = A z + B w            w constant on each of N equal intervals of the free time T
    lo <= C z + D w <= hi     at m equally spaced points of every interval (its end included)
    z(0) = z0, E z(T) = e,    ||H_j z(T) - c_j|| <= r_j (terminal balls)
    minimize  T + rho * sum_k h w_k^2   (rho: a small regularization of the input)

Each interval is integrated exactly: its m steps are exp([[A, B], [0, 0]] T / (N m)),
computed inside the NLP as a function of T by scaling and squaring of the Taylor series
(degree 12, scaled until the step's matrix has 1-norm <= 0.5: error below 1e-15 relative),
so CasADi differentiates it exactly. The states at the N + 1 nodes are variables (multiple
shooting); continuity joins them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

TAYLOR_DEGREE = 12


@dataclass
class PathBound:
    """lo <= C z + D w <= hi (rows), at every sample point."""

    C: np.ndarray
    D: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    names: tuple = ()


@dataclass
class Ball:
    """||H z(T) - center|| <= radius: a terminal condition (e.g. the load within its
    tolerance some seconds after the move: H = C exp(A s))."""

    H: np.ndarray
    center: np.ndarray
    radius: float
    name: str = ""


@dataclass
class ShootingResult:
    T: float
    w: np.ndarray            # (nw, N)
    Z: np.ndarray            # (nz, N + 1) node states
    status: str
    iterations: int
    success: bool
    wall_s: float
    samples: np.ndarray = field(default=None, repr=False)  # (rows, N m): the path outputs
    multipliers: np.ndarray = field(default=None, repr=False)  # of the path bounds, same shape


def expm_taylor(M: ca.MX, norm_bound: float) -> ca.MX:
    """exp(M) of a symbolic matrix whose 1-norm is at most norm_bound: scaling and squaring
    of the Taylor series."""
    s = int(max(0, np.ceil(np.log2(max(norm_bound, 1e-300) / 0.5))))
    X = M / 2.0 ** s
    n = M.shape[0]
    E = ca.MX.eye(n)
    term = ca.MX.eye(n)
    for i in range(1, TAYLOR_DEGREE + 1):
        term = ca.mtimes(term, X) / i
        E = E + term
    for _ in range(s):
        E = ca.mtimes(E, E)
    return E


def simulate(A, B, z0, w, T: float) -> np.ndarray:
    """The node states (nz, N + 1) of inputs w (nw, N) held over N intervals of T / N."""
    from scipy.linalg import expm
    A, B = np.atleast_2d(A), np.atleast_2d(B)
    nz, nw = B.shape
    N = w.shape[1]
    M = np.zeros((nz + nw, nz + nw))
    M[:nz, :nz], M[:nz, nz:] = A, B
    E = expm(M * T / N)
    Z = np.zeros((nz, N + 1))
    Z[:, 0] = z0
    for k in range(N):
        Z[:, k + 1] = E[:nz, :nz] @ Z[:, k] + E[:nz, nz:] @ w[:, k]
    return Z


def min_time(A, B, z0, N: int, m: int, path: list, E=None, e=None, balls=(), T_guess: float = 10.0,
             w_guess=None, Z_guess=None, T_bounds=(1e-3, 1e4), rho: float = 0.0, max_iter: int = 1000,
             tol: float = 1e-8, print_level: int = 0) -> ShootingResult:
    """Solve the problem of the module docstring. A (nz, nz), B (nz, nw); path: PathBound
    list; E, e: terminal equalities; balls: Ball list; guesses: T, w (nw, N), Z (nz, N+1)."""
    import time
    A, B = np.atleast_2d(np.asarray(A, float)), np.atleast_2d(np.asarray(B, float))
    nz, nw = B.shape
    M = np.zeros((nz + nw, nz + nw))
    M[:nz, :nz], M[:nz, nz:] = A, B
    opti = ca.Opti()
    T = opti.variable()
    W = opti.variable(nw, N)
    Z = opti.variable(nz, N + 1)
    step = expm_taylor(ca.MX(M) * (T / (N * m)), np.linalg.norm(M, 1) * T_bounds[1] / (N * m))
    Phi, Gam = step[:nz, :nz], step[:nz, nz:]
    opti.subject_to(Z[:, 0] == np.asarray(z0, float))
    rows = []
    for k in range(N):
        z = Z[:, k]
        for _ in range(m):
            z = ca.mtimes(Phi, z) + ca.mtimes(Gam, W[:, k])
            rows.append(ca.vertcat(*[ca.mtimes(p.C, z) + ca.mtimes(p.D, W[:, k]) for p in path])
                        if path else ca.MX(0, 1))
        opti.subject_to(Z[:, k + 1] == z)
    Y = ca.horzcat(*rows)
    lo = np.concatenate([p.lo for p in path]) if path else np.zeros(0)
    hi = np.concatenate([p.hi for p in path]) if path else np.zeros(0)
    if path:
        con_path = opti.bounded(np.tile(lo[:, None], (1, N * m)), Y, np.tile(hi[:, None], (1, N * m)))
        opti.subject_to(con_path)
    if E is not None:
        opti.subject_to(ca.mtimes(np.atleast_2d(E), Z[:, N]) == np.asarray(e, float))
    for b in balls:
        opti.subject_to(ca.sumsqr(ca.mtimes(b.H, Z[:, N]) - b.center) <= b.radius ** 2)
    opti.subject_to(opti.bounded(T_bounds[0], T, T_bounds[1]))
    opti.minimize(T + rho * (T / N) * ca.sumsqr(W))
    opti.set_initial(T, T_guess)
    if w_guess is not None:
        opti.set_initial(W, np.asarray(w_guess, float).reshape(nw, N))
    if Z_guess is None and w_guess is not None:  # the guess's own states: a consistent start
        Z_guess = simulate(A, B, z0, np.asarray(w_guess, float).reshape(nw, N), T_guess)
    if Z_guess is not None:
        opti.set_initial(Z, Z_guess)
    opti.solver("ipopt", {"print_time": False, "ipopt.sb": "yes"},
                {"print_level": print_level, "max_iter": max_iter, "tol": tol})
    t0 = time.perf_counter()
    try:
        sol = opti.solve()
        ok = True
    except RuntimeError:
        sol = opti.debug
        ok = False
    st = sol.stats()
    lam = None
    if path:
        try:
            lam = np.atleast_2d(sol.value(opti.dual(con_path)))
        except RuntimeError:
            lam = None
    return ShootingResult(T=float(sol.value(T)), w=np.atleast_2d(sol.value(W)).reshape(nw, N),
                          Z=np.atleast_2d(sol.value(Z)).reshape(nz, N + 1), status=st["return_status"],
                          iterations=int(st["iter_count"]), success=ok, wall_s=time.perf_counter() - t0,
                          samples=np.atleast_2d(sol.value(Y)).reshape(len(lo), N * m) if path else None,
                          multipliers=lam)
