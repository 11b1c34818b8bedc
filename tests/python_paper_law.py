"""The paper's law (Eqs. 57-58) written again as a kind python law, in numpy: the independent
second formulation tests/test_python_law.py flies against tests/paper_law.py (CasADi, compiled
into the step) at the same rate. The least squares of Eq. 57 here is numpy's (LAPACK) solve
of the same damped normal equations (twinlift.control.feedback.least_squares: eps = 1e-9
trace(D^T W D) / 8), not feedback's explicit Cholesky."""

import numpy as np

from twinlift import signals

I_ALONG, I_ACROSS = signals.OUTPUTS.index("x4_minus_xbar"), signals.OUTPUTS.index("y4_minus_ybar")


def control(c):
    g = c.gains
    y, yd = c.y.vector, c.ydot.vector
    v = (c.ycdd.vector + g["K_P"].vector * (c.yc.vector - y) + g["K_D"].vector * (c.ycd.vector - yd)
         + g["K_I"].vector * c.xi.vector)                                        # Eq. 58
    psi = c.x["psi3"]                                                           # the swing damping (0: none)
    co, si = np.cos(psi), np.sin(psi)
    ea, ec = co * yd[I_ALONG] + si * yd[I_ACROSS], -si * yd[I_ALONG] + co * yd[I_ACROSS]
    fa, fc = c.swing[0] * ea, c.swing[1] * ec
    v[0] -= co * fa - si * fc
    v[1] -= si * fa + co * fc
    w = c.weights.vector
    Dw, r = c.D * w[:, None], (v - c.fstar) * w
    A = Dw.T @ Dw
    u_out = np.linalg.solve(A + 1e-9 * np.trace(A) / signals.NU * np.eye(signals.NU), Dw.T @ r)   # Eq. 57
    return {"u": c.u_sas.vector + u_out, "v": v}
