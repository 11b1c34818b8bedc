"""Ground contact of the load (body B4): a flat, level ground plane and four contact points.

The ground plane lies at height h (ft, up; z = -h, z down) from system.ground.height_ft. The
load touches it at the four bottom corners of its footprint, rho_c = (+-a, +-b, d) in load
body axes (ground.yaml: half_length a, half_width b, bottom d). At each corner c, with
r_c = r4 + R4 rho_c and v_c = v4 + R4 (omega4 x rho_c) (inertial, z down):

    delta  = z_c + h                                  (penetration, ft; > 0 below the ground)
    N      = max(0, k delta + c delta')  if delta > 0, else 0            (normal force, lb, up)
    F_t    = -mu N (v_cx, v_cy) / sqrt(v_cx^2 + v_cy^2 + v_s^2)          (friction, lb)
    F_c    = (F_tx, F_ty, -N)                          (inertial axes)

The load's wrench gains sum F_c (inertial, at its c.g.) and sum rho_c x R4^T F_c (body axes),
the layout of twinlift.model.system.wrench_expr. The normal force never pulls; the
regularized Coulomb friction acts as a stiff damper below the slip speed v_s (a load at rest
creeps at v_s F / (mu N) under a side force F below mu N). The helicopters and the bar have no
contact: they are kept clear of the ground (the monitor stops a run whose helicopter or bar
goes below it).

Every number is an entry of the data vector (model.system.AERO, block "ground"): a new
stiffness or ground height recompiles nothing.
"""

from __future__ import annotations

import functools

import casadi as ca

from .. import signals, vocabulary
from . import equations
from ..io import tables

RESOURCE = vocabulary.TABLES["ground"]
#: the corners' signs (x, y) in load body axes, in the order of the per-corner outputs
CORNERS = ((1, 1), (1, -1), (-1, -1), (-1, 1))


def ground_params(overrides=None) -> dict:
    """The ground-contact parameters of ground.yaml (name -> value), with overrides by name."""
    return tables.values(RESOURCE, overrides, what="ground-contact parameter")


def _R4(x1):
    """The load's rotation (body -> inertial) from the generated function (as system.body_rotations)."""
    return equations.fn("rotations")(x1)[9:12, :]


def corner_terms(x, G: dict):
    """[(rho_c, F_c (inertial), N_c, delta_c)] of the four corners at state x (48) for the
    ground parameters G (a dict of numbers or symbols, ground.yaml's names)."""
    x1, x2 = x[:signals.NX1], x[signals.NX1:]
    R = _R4(x1)
    r4 = x1[signals.body_position(4)]
    v4 = x[signals.body_velocity(4)]
    om = x[signals.body_rates(4)]
    out = []
    for sx, sy in CORNERS:
        rho = ca.vertcat(sx * G["half_length"], sy * G["half_width"], G["bottom"])
        rc = r4 + ca.mtimes(R, rho)
        vc = v4 + ca.mtimes(R, ca.cross(om, rho))
        delta = rc[2] + G["height"]
        N = ca.if_else(delta > 0, ca.fmax(0, G["stiffness"] * delta + G["damping"] * vc[2]), 0)
        scale = -G["friction"] * N / ca.sqrt(vc[0] ** 2 + vc[1] ** 2 + G["slip_speed"] ** 2)
        out.append((rho, ca.vertcat(scale * vc[0], scale * vc[1], -N), N, delta))
    del x2
    return out


def wrench(x, G: dict):
    """(F (3, inertial, at the load's c.g.), M (3, load body axes), N (the total normal force,
    lb), n (the number of corners below the ground)) of the contact at state x."""
    R = _R4(x[:signals.NX1])
    F, M, N, n = ca.SX.zeros(3), ca.SX.zeros(3), 0, 0
    for rho, Fc, Nc, delta in corner_terms(x, G):
        F += Fc
        M += ca.cross(rho, ca.mtimes(R.T, Fc))
        N += Nc
        n += ca.if_else(delta > 0, 1, 0)
    return F, M, N, n


def wrench_vector(x, G: dict):
    """The contact as a 24-vector in the layout of system.wrench_expr (zero but the load's slots)."""
    F, M, _, _ = wrench(x, G)
    return ca.vertcat(ca.SX.zeros(18), F, M)


def bottom_height(x1, G: dict):
    """The height (ft, up) of the load's lowest corner above the ground plane: -max delta_c."""
    R = _R4(x1)
    r4 = x1[signals.body_position(4)]
    lows = []
    for sx, sy in CORNERS:
        rho = ca.vertcat(sx * G["half_length"], sy * G["half_width"], G["bottom"])
        lows.append(-(r4[2] + ca.mtimes(R, rho)[2] + G["height"]))
    return ca.mmin(ca.vertcat(*lows))


@functools.lru_cache(maxsize=1)
def function() -> ca.Function:
    """contact (x, g) -> (F, M, N, n_down, bottom_height): the contact's named signals at a state
    (x 48; g the ground parameters in ground.yaml's order: the "ground" block of the data vector
    model.system.AERO): the force (lb, inertial) and moment (ft lb, load body axes) on the load,
    the total normal force (lb), the corners below the ground, the load's lowest corner above the
    ground (ft)."""
    names = tuple(ground_params())
    x = ca.SX.sym("x", signals.NX)
    g = ca.SX.sym("g", len(names))
    G = {n: g[k] for k, n in enumerate(names)}
    F, M, N, n = wrench(x, G)
    return ca.Function("contact", [x, g], [F, M, N, n, bottom_height(x[:signals.NX1], G)],
                       ["x", "g"], ["F", "M", "N", "n_down", "bottom_height"])


def static_set(m4: float, g: float, G: dict) -> float:
    """The load's static set on level ground (ft): the penetration at which the four corners
    carry its weight, m4 g / (4 k)."""
    return m4 * g / (4.0 * G["stiffness"])


def resting_modes(m4: float, inertia, G: dict, psi: float = 0.0, g: float = 32.174):
    """The eigenvalues (1/s) of the load alone resting on level ground, linearized at rest (its
    six rigid-body degrees of freedom on the four corners, friction included: at rest it is the
    damper mu N / v_s of each corner): the contact's own dynamics, to hold against the
    integrator's stability at a time step (docs/mission.md "Ground contact"). inertia: (Ixx4,
    Iyy4, Izz4) slug ft^2; psi: the load's yaw (rad); g: ft/s^2 (the parameters' g)."""
    import numpy as np
    q = ca.SX.sym("q", 12)                         # (x, y, z, phi, theta, psi, xd, yd, zd, p, q, r) of the load
    x = ca.SX.zeros(signals.NX)
    x[signals.body_position(4)] = q[0:3]
    x[signals.body_angles(4)] = q[3:6]
    x[signals.body_velocity(4)] = q[6:9]
    x[signals.body_rates(4)] = q[9:12]
    F, M, _, _ = wrench(x, G)
    Ivec = ca.DM(list(inertia))
    acc = ca.vertcat(F / m4 + ca.DM([0, 0, g]), M / Ivec)
    f = ca.vertcat(q[6:12], acc)                  # small angles: the Euler rates are the body rates
    z0 = -(G["height"] + G["bottom"]) + static_set(m4, g, G)
    q0 = np.r_[0, 0, z0, 0, 0, psi, np.zeros(6)]
    A = np.array(ca.Function("A", [q], [ca.jacobian(f, q)])(q0))
    return np.linalg.eigvals(A)


def amplification(lam, dt: float, integrator: str = "rk4"):
    """|R(lambda dt)| of an integrator on y' = lambda y: RK4's R(h) = 1 + h + h^2/2 + h^3/6 +
    h^4/24, the paper's predictor-corrector read as Heun's, R(h) = 1 + h + h^2/2
    (twinlift.flight.integrators); below 1 where a mode is integrated stably at the step dt."""
    import numpy as np
    h = np.asarray(lam, complex) * dt
    R = 1 + h + h ** 2 / 2
    if integrator == "rk4":
        R = R + h ** 3 / 6 + h ** 4 / 24
    return np.abs(R)


def check_step(P: dict, G: dict, dt: float, integrator: str, where: str = "mission.time_step_s") -> None:
    """ConfigError (one line) when a mode of the load resting on the ground (:func:`resting_modes`)
    is unstable at the step dt with the integrator: the run would be silently wrong (a limit
    cycle of the contact). P: the multibody parameters; G: the ground parameters."""
    import numpy as np
    from ..errors import ConfigError
    lam = resting_modes(P["m4"], (P["Ixx4"], P["Iyy4"], P["Izz4"]), G, g=P["g"])
    R = amplification(lam, dt, integrator)
    if R.max() > 1 + 1e-9:
        k = int(np.argmax(R))
        ok = dt
        while ok > 1e-6 and amplification(lam, ok, integrator).max() > 1 + 1e-9:
            ok *= 0.9
        raise ConfigError(f"{where}: the load's contact with the ground (system.ground) has a mode at "
                          f"{lam[k].real:.4g}{lam[k].imag:+.4g}j 1/s that the {integrator} integrator does not hold at "
                          f"dt = {dt:g} s (|R| = {R[k]:.3g}); expected a step of at most about {ok:.2g} s, or a larger "
                          f"system.ground.contact.slip_speed or a smaller stiffness or damping")
