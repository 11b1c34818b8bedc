"""A custom control law for twinlift (docs/controllers.md): the paper's model inversion
(Eqs. 56-57) with the pair's position loops placed by natural frequency and damping (Table
3's are 0.25 rad/s and 1 along x, 0.5 rad/s and 0.71 along y), and the load height's
integral kept as a state of the law. Every number is a parameter: an input of the
compiled step, so changing one (mission.controller.parameters) recompiles nothing."""

import casadi as ca

from twinlift import signals
from twinlift.control import feedback


def build(c):
    KP, KD, KI = ([c.gains[k][n] for n in signals.OUTPUTS] for k in ("K_P", "K_D", "K_I"))
    for n, wn0, zeta0 in (("xbar", 0.3, 0.8), ("ybar", 0.5, 0.71)):   # rad/s, -: the pair's position
        wn = c.parameter(f"{n}_wn_rad_s", wn0)
        zeta = c.parameter(f"{n}_zeta", zeta0)
        i = signals.OUTPUTS.index(n)
        KP[i], KD[i] = wn ** 2, 2 * zeta * wn
    wh = c.parameter("height_wn_rad_s", 1.0)       # load height (z4), rad/s
    ki_h = c.parameter("height_ki", 0.1)           # 1/s^3, on the law's own integral
    e_h = c.state("height_integral")               # ft s: integral of the height error (z down)
    c.update("height_integral", e_h + c.dt * (c.yc["z4"] - c.y["z4"]))
    i = signals.OUTPUTS.index("z4")
    KP[i], KD[i], KI[i] = wh ** 2, 2 * 0.71 * wh, 0.0   # the paper's xi on z4 replaced by e_h
    err, rate = c.yc.vector - c.y.vector, c.ycd.vector - c.ydot.vector
    v = c.ycdd.vector + ca.vertcat(*KP) * err + ca.vertcat(*KD) * rate + ca.vertcat(*KI) * c.xi.vector
    v[i] = v[i] + ki_h * e_h
    u_out = feedback.least_squares(c.D, v - c.fstar, c.weights.vector)   # Eq. 57
    return {"u": c.u_sas.vector + u_out, "v": v}
