"""Stability augmentation (the inner loop, paper Eqs. 42-46).

Eq. 44, perturbations from the trim, cockpit inches:
    d_delta_c = -K_w d_w
    d_delta_e = -K_q d_q - K_theta d_theta
    d_delta_a = -K_p d_p - K_phi d_phi
    d_delta_p = -K_r d_r
with w the body-axis vertical velocity (ft/s, + down), p, q, r body rates (rad/s) and
phi, theta Euler angles (rad). Each channel is limited to +-authority inches (the SAS
actuators move the linkage, not the stick), then u_in = u_trim + L d_delta (Eq. 45).

Signs, with the cockpit senses of TM-85890 (collective + up, longitudinal + aft, lateral
+ right, pedal + right): K_q, K_theta, K_p, K_phi, K_r > 0 oppose the motion; a sink
(w > 0) must raise the collective, so the stabilizing K_w is negative.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

#: order of the gains in the SAS gain vector (one set, used by both helicopters)
GAIN_NAMES = ("K_w", "K_q", "K_theta", "K_p", "K_phi", "K_r")


def stick_perturbation(xh, xh_trim, gains, authority):
    """Eq. 44 for one helicopter: d_delta (4, inches), limited to +-authority (4, in).

    xh, xh_trim: (phi, theta, w_body, p, q, r) now and at trim (rad, ft/s, rad/s).
    """
    phi, theta, w, p, q, r = (xh[i] - xh_trim[i] for i in range(6))
    K_w, K_q, K_th, K_p, K_phi, K_r = (gains[i] for i in range(6))
    dd = ca.vertcat(-K_w * w, -K_q * q - K_th * theta, -K_p * p - K_phi * phi, -K_r * r)
    return ca.fmin(ca.fmax(dd, -authority), authority)


def sas_states(x, R1, R2):
    """(phi, theta, w_body, p, q, r) of each helicopter from the system state."""
    out = []
    for n, R in ((0, R1), (1, R2)):
        x1, x2 = x[6 * n:6 * n + 6], x[24 + 6 * n:24 + 6 * n + 6]
        w_body = ca.mtimes(R[:, 2].T, x2[0:3])  # body z component of the c.g. velocity
        out.append(ca.vertcat(x1[3], x1[4], w_body, x2[3], x2[4], x2[5]))
    return out


def u_in(x, R1, R2, xh_trim, u_trim, L, gains, authority):
    """Inner-loop control u_in (8, rad) = u_trim + L d_delta for both helicopters (Eq. 43).

    Returns (u_in, d_delta (8, in))."""
    h = sas_states(x, R1, R2)
    dd = [stick_perturbation(h[i], xh_trim[6 * i:6 * i + 6], gains, authority) for i in range(2)]
    du = ca.vertcat(ca.mtimes(L, dd[0]), ca.mtimes(L, dd[1]))
    return u_trim + du, ca.vertcat(*dd)


def trim_sas_states(x_trim) -> np.ndarray:
    """Numeric (phi, theta, w_body, p, q, r) of both helicopters at the trim (12)."""
    out = []
    for n in range(2):
        x1 = x_trim[6 * n:6 * n + 6]
        x2 = x_trim[24 + 6 * n:24 + 6 * n + 6]
        out += [x1[3], x1[4], 0.0, x2[3], x2[4], x2[5]]  # the trim is at rest
    return np.array(out, dtype=float)
