"""Fixed-step integration schemes, as CasADi expressions (a step is a pure function).

Both take the split form of the model, x = (x1, x2), with
    x1' = kin(x1, x2) = E(x1) x2     and     x2' = acc(x1, x2, tau)
and the inputs held over the step; tau in [0, 1] is the stage's time within the step (a
delayed input, such as the lagged rotor state of the paper's Eq. 41, needs it).

``paper``: the paper's scheme ("modified Euler for velocities, averaging for positions",
as in the helicopter programs of its Ref. 7). It is read here as Heun's predictor-corrector
on x2, with positions advanced by the average of the start-of-step and end-of-step
kinematic rates:
    a0  = acc(x1, x2)                    x2p = x2 + dt a0
    x1p = x1 + dt/2 [kin(x1, x2) + kin(x1, x2p)]
    a1  = acc(x1p, x2p)                  x2n = x2 + dt/2 (a0 + a1)
    x1n = x1 + dt/2 [kin(x1, x2) + kin(x1p, x2n)]
Two evaluations of acc per step; second order.

``rk4``: the classical fourth-order Runge-Kutta method on (x1, x2); four evaluations.
"""

from __future__ import annotations

import casadi as ca

from .. import vocabulary


def step(kin, acc, x1, x2, dt, integrator: str):
    """One step of `integrator` (twinlift.vocabulary.INTEGRATORS); kin and acc are callables
    on CasADi expressions."""
    vocabulary.check("integrator", integrator, vocabulary.INTEGRATORS)
    if integrator == "paper":
        v0 = kin(x1, x2)
        a0 = acc(x1, x2, 0.0)
        x2p = x2 + dt * a0
        x1p = x1 + dt / 2 * (v0 + kin(x1, x2p))
        a1 = acc(x1p, x2p, 1.0)
        x2n = x2 + dt / 2 * (a0 + a1)
        x1n = x1 + dt / 2 * (v0 + kin(x1p, x2n))
        return x1n, x2n
    if integrator == "rk4":
        k1x, k1v = kin(x1, x2), acc(x1, x2, 0.0)
        a1, b1 = x1 + dt / 2 * k1x, x2 + dt / 2 * k1v
        k2x, k2v = kin(a1, b1), acc(a1, b1, 0.5)
        a2, b2 = x1 + dt / 2 * k2x, x2 + dt / 2 * k2v
        k3x, k3v = kin(a2, b2), acc(a2, b2, 0.5)
        a3, b3 = x1 + dt * k3x, x2 + dt * k3v
        k4x, k4v = kin(a3, b3), acc(a3, b3, 1.0)
        return (x1 + dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x),
                x2 + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v))
    raise NotImplementedError(f"integrator {integrator!r}: in the vocabulary but without a scheme here")


def free_flight_stepper(cables: str, integrator: str = "rk4", project: bool = False):
    """CasADi Function (x, w, p, dt) -> x_next for the bare multibody model, w held."""
    from ..model import equations, params

    x = ca.SX.sym("x", equations.NX)
    w = ca.SX.sym("w", equations.NW)
    p = ca.SX.sym("p", len(params.names()))
    dt = ca.SX.sym("dt")
    E = equations.fn("E")

    def kin(a, b):
        return ca.mtimes(E(a), b)

    def acc(a, b, tau):
        return equations.accelerations(ca.vertcat(a, b), w, p, cables)[0]

    x1n, x2n = step(kin, acc, x[:equations.NX1], x[equations.NX1:], dt, integrator)
    xn = ca.vertcat(x1n, x2n)
    if project:
        xn = equations.project_expr(xn, p)
    return ca.Function(f"step_{cables}_{integrator}", [x, w, p, dt], [xn], ["x", "w", "p", "dt"], ["x_next"])
