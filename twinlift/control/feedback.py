"""The paper's nonlinear outer loop: approximate input-output feedback linearization
(Eqs. 50-58), built as CasADi expressions on the system functions.

Outputs (Eq. 50, 14): xbar, ybar, z4, dx, dy, dz, x4 - xbar, y4 - ybar, phi1, theta1,
psi1, phi2, theta2, psi2; y = C1 x1 (Eq. 51), y' = C1 E x2, and (Eq. 52)
    y'' = C1 [grad_x1(E x2) E x2 + E M^-1 (r~ + S u_out)],   r~ = r + S u_in  (Eq. 53)
so that y'' = f* + D u_out with (Eq. 56)
    D  = C1 E M^-1 S,        f* = C1 [grad_x1(E x2) E x2 + E M^-1 r~].
u_out is the least-squares solution of D u_out = v - f* (Eq. 57, 14 equations, 8
controls). It is computed as (D^T D + eps I)^-1 D^T (v - f*) with eps = 1e-9 trace(D^T D)/8
(normal equations solved by Cholesky):
the paper's left inverse while D has full rank (the damping changes it by eps/sigma_min^2,
about 3e-7 relative in the paper's mission), and a
damped pseudo-inverse when the rank drops. The outer loop (Eq. 58):
    v = yc'' + K_P (yc - y) + K_D (yc' - y') + K_I integral(yc - y).
"""

from __future__ import annotations

import casadi as ca

from ..model import equations
from .. import signals

NY = signals.NY
OUTPUT_NAMES = signals.OUTPUTS

#: Table 3, in the order of OUTPUT_NAMES (K_P, K_D, K_I)
TABLE3 = {
    "K_P": (0.0625, 0.25, 1.0, 0.0625, 0.25, 1.0, 0.25, 0.25, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    "K_D": (0.5, 0.71, 1.42, 0.5, 0.71, 1.42, 1.0, 1.0, 5.0, 4.0, 4.5, 5.0, 4.0, 4.5),
    "K_I": (0.0005, 0.001, 0.1, 0.0005, 0.001, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
}


def feedback_terms(x, M, r_tilde, S, y=None):
    """(y, y', D, f*) of Eqs. 51-56 at state x for the affine form M x2' = r~ + S u_out.

    y None: the paper's outputs (Eq. 50), y = C1 x1 (Eq. 51), with the generated
    grad_x1(E x2) of Eq. 52. y an expression of x1: outputs that need not be linear, with
    y' = J E x2 and y'' = d(J E x2)/dx1 E x2 + J E x2', J = dy/dx1 (CasADi derivatives)."""
    x1, x2 = x[:equations.NX1], x[equations.NX1:]
    E = equations.fn("E")(x1)
    Ex2 = ca.mtimes(E, x2)
    if y is None:
        J = equations.fn("C1")()["C1"]
        y = ca.mtimes(J, x1)
        ydot = ca.mtimes(J, Ex2)
        curvature = ca.mtimes(J, ca.mtimes(equations.fn("dEx2_dx1")(x1, x2), Ex2))
    else:
        J = ca.jacobian(y, x1)
        ydot = ca.mtimes(J, Ex2)
        curvature = ca.mtimes(ca.jacobian(ydot, x1), Ex2)
    sol = equations.solve(M, ca.horzcat(S, r_tilde))
    MS, Mr = sol[:, :S.shape[1]], sol[:, S.shape[1]]
    D = ca.mtimes(J, ca.mtimes(E, MS))
    fstar = curvature + ca.mtimes(J, ca.mtimes(E, Mr))
    return y, ydot, D, fstar


def hold_outputs(x1, p):
    """The Eq. 50 outputs with the helicopters' attachment points in place of their c.g.s
    (nonlinear in x1: r_i = r_i* + h_i k_i). The trim's hold loop uses them: holding these
    at the Eq. 59 values puts the cables exactly vertical whatever the attitudes."""
    pts = equations.fn("points")(x1, p)
    a1, a2 = pts[:, 0], pts[:, 1]
    abar = (a1 + a2) / 2
    ix = {n: k for k, n in enumerate(signals.X1)}
    return ca.vertcat(abar[0], abar[1], x1[ix["z4"]], a1[0] - a2[0], a1[1] - a2[1], a1[2] - a2[2],
                      x1[ix["x4"]] - abar[0], x1[ix["y4"]] - abar[1],
                      *[x1[ix[n]] for n in ("phi1", "theta1", "psi1", "phi2", "theta2", "psi2")])


def outer_loop(y, ydot, xi, yc, ycd, ycdd, KP, KD, KI, swing=None, psi_bar=0.0):
    """v of Eq. 58 (all 14-vectors; gains diagonal, given as vectors).

    swing (2, 1/s): the load-swing damping option (twinlift's, not the paper's): the load's
    velocity relative to the helicopters, e' = d/dt (x4 - xbar, y4 - ybar) (outputs 7 and 8
    of Eq. 50), resolved along and across the spreader bar (heading psi_bar, rad), is fed
    back to xbar'' and ybar'' with the gains (along, across), opposing it:
    (xbar'', ybar'') -= R(psi_bar) diag(swing) R(psi_bar)^T e'.
    In the paper's closed loop the load's slow swing (period about 14 s) is a mode shared by
    the suspension and the position loops, not a free pendulum: the crane's rule (move the
    suspension with the swing) makes it worse, this sign damps it, found by measurement
    (docs/controller.md, scripts/swing_damping.py). 0 (the default, the paper's Eq. 58)
    adds exactly nothing."""
    v = ycdd + KP * (yc - y) + KD * (ycd - ydot) + KI * xi
    if swing is None:
        return v
    i, j = signals.OUTPUTS.index("x4_minus_xbar"), signals.OUTPUTS.index("y4_minus_ybar")
    c, s = ca.cos(psi_bar), ca.sin(psi_bar)
    ea = c * ydot[i] + s * ydot[j]           # along the bar
    ec = -s * ydot[i] + c * ydot[j]          # across it
    fa, fc = swing[0] * ea, swing[1] * ec
    return v - ca.vertcat(c * fa - s * fc, s * fa + c * fc, ca.DM.zeros(signals.NY - 2))


def cholesky_solve(A, b):
    """x = A^-1 b for a symmetric positive-definite A, by an explicit Cholesky factorization.

    Used for the normal equations of Eq. 57 instead of CasADi's symbolic solve, which is
    not accurate enough when D^T D is nearly singular (Cholesky is backward stable for SPD
    matrices without pivoting)."""
    n = A.shape[0]
    L = [[None] * n for _ in range(n)]
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s = s - L[j][k] * L[j][k]
        L[j][j] = ca.sqrt(s)
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s = s - L[i][k] * L[j][k]
            L[i][j] = s / L[j][j]
    y = [None] * n
    for i in range(n):
        s = b[i]
        for k in range(i):
            s = s - L[i][k] * y[k]
        y[i] = s / L[i][i]
    x = [None] * n
    for i in reversed(range(n)):
        s = y[i]
        for k in range(i + 1, n):
            s = s - L[k][i] * x[k]
        x[i] = s / L[i][i]
    return ca.vertcat(*x)


def least_squares(D, rhs, weights=None):
    """u_out of Eq. 57: (D^T W D + eps I)^-1 D^T W rhs, eps = 1e-9 trace(D^T W D) / n.

    W = diag(weights^2); the paper's Eq. 57 is weights = 1. A zero weight removes an output
    from the fit (the trim's hold loop uses that)."""
    if weights is not None:
        D = D * ca.repmat(weights, 1, D.shape[1])
        rhs = rhs * weights
    DtD = ca.mtimes(D.T, D)
    n = D.shape[1]
    eps = 1e-9 * ca.trace(DtD) / n
    return cholesky_solve(DtD + eps * ca.DM.eye(n), ca.mtimes(D.T, rhs))
