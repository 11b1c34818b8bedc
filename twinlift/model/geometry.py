"""Geometry of the paper's hover configuration (Eq. 59) and the states built from it.

Eq. 59: x4 = y4 = z4 = 0; psi1 = psi2 = 0; cables c1, c2 vertical (phi_c = theta_c = 0);
phi3 = theta3 = theta_t = phi4 = theta4 = 0; psi3 = psi4 = -45 deg. The bridle triangle
is then vertical and contains the bar axis, the load hangs below point 5, and the
helicopter attachment points sit straight above the bar ends. The helicopter attitudes
(phi_i, theta_i) are the trim unknowns; given them, the helicopter c.g. positions follow
from r_{i* i} = h_i k_i.
"""

from __future__ import annotations

import math
from typing import Mapping

import casadi as ca
import numpy as np

from . import equations, params as _params


def bridle_offsets(params: Mapping[str, float]) -> tuple[float, float]:
    """(l_y, l_z) of Eq. 19: point 5 seen from the bar c.g. in the triangle frame (ft)."""
    L, l3, l4 = params["L"], params["l3"], params["l4"]
    ly = (l4**2 - l3**2) / (2 * L)
    lz2 = l3**2 - (L / 2 - ly) ** 2
    if lz2 <= 0:
        raise ValueError(f"bridle cannot reach: l3 = {l3}, l4 = {l4} ft with L = {L} ft "
                         "(need l3 + l4 > L and each longer than |L/2 +- l_y|)")
    return ly, math.sqrt(lz2)


def hover_state_expr(att, p, load_position=(0.0, 0.0, 0.0), psi_bar=-math.pi / 4,
                     psi_heli=(0.0, 0.0)):
    """Symbolic (CasADi) Eq. 59 state x (48), at rest.

    att = (phi1, theta1, phi2, theta2) rad and p (the multibody parameter vector) may be
    CasADi symbols; the helicopter c.g.s follow from their attitudes so that cables c1, c2
    hang vertically from them to the bar ends.
    """
    get = dict(zip(_params.names(), [p[i] for i in range(len(_params.names()))]))
    L, l3, l4 = get["L"], get["l3"], get["l4"]
    ly = (l4**2 - l3**2) / (2 * L)
    lz = ca.sqrt(l3**2 - (L / 2 - ly) ** 2)
    x4, y4, z4 = load_position
    p5 = ca.vertcat(x4, y4, z4 - get["l"])
    j3 = ca.vertcat(-ca.sin(psi_bar), ca.cos(psi_bar), 0.0)
    bar = p5 - ly * j3 - ca.vertcat(0, 0, lz)
    ends = (bar + L / 2 * j3, bar - L / 2 * j3)
    angles = [ca.vertcat(att[0], att[1], psi_heli[0]), ca.vertcat(att[2], att[3], psi_heli[1])]
    x1 = ca.vertcat(ca.DM.zeros(6), ca.DM.zeros(6), bar, 0, 0, psi_bar,
                    x4, y4, z4, 0, 0, psi_bar)
    x1[3:6] = angles[0]
    x1[9:12] = angles[1]
    R = equations.fn("rotations")(x1)
    for i in range(2):
        att_pt = ends[i] - ca.vertcat(0, 0, get[f"l{i + 1}"])
        x1[6 * i:6 * i + 3] = att_pt - get[f"h{i + 1}"] * R[3 * i:3 * i + 3, 2]
    return ca.vertcat(x1, ca.DM.zeros(24))


def hover_state(params: Mapping[str, float], attitudes=((0.0, 0.0), (0.0, 0.0)),
                load_position=(0.0, 0.0, 0.0), psi_bar=-math.pi / 4, psi_heli=(0.0, 0.0),
                velocity=(0.0, 0.0, 0.0)) -> np.ndarray:
    """State x (48) of the Eq. 59 configuration (numeric).

    attitudes: ((phi1, theta1), (phi2, theta2)) rad; load_position: (x4, y4, z4) ft;
    psi_bar: psi3 = psi4 (rad); velocity: a common inertial velocity (ft/s) of all bodies.
    """
    bridle_offsets(params)  # a clear error when the bridle cannot reach
    (a1, t1), (a2, t2) = attitudes
    p = _params.vector(params, "elastic" if all(k in params for k in _params.ELASTIC_ONLY)
                       else "inelastic")
    x = np.array(hover_state_expr([a1, t1, a2, t2], ca.DM(p), load_position, psi_bar,
                                  psi_heli)).ravel()
    for n in range(4):
        x[24 + 6 * n:27 + 6 * n] = velocity
    return x


def static_tensions(params: Mapping[str, float]) -> np.ndarray:
    """Statics of the hanging bar and load in the Eq. 59 configuration, T1..T4 (lb).

    Load: T3 n_35 + T4 n_45 = m4 g k_N in the vertical bridle plane. Bar: vertical
    balance T1 + T2 = (m3 + m4) g and moments about the bar c.g.
    T1 - T2 = T3 cos(c3) - T4 cos(c4). For the paper's symmetric bridle
    T1 = T2 = (m3 + m4) g / 2 and T3 = T4 = m4 g l3 / (2 l_z).
    """
    g = params["g"]
    ly, lz = bridle_offsets(params)
    L = params["L"]
    W3, W4 = params["m3"] * g, params["m4"] * g
    s3, s4 = (L / 2 - ly) / params["l3"], (L / 2 + ly) / params["l4"]
    c3, c4 = lz / params["l3"], lz / params["l4"]
    T3 = W4 * s4 / (c3 * s4 + c4 * s3)
    T4 = W4 * s3 / (c3 * s4 + c4 * s3)
    T1 = (W3 + W4 + T3 * c3 - T4 * c4) / 2
    T2 = (W3 + W4 - T3 * c3 + T4 * c4) / 2
    return np.array([T1, T2, T3, T4])
