"""The generated multibody model: statics, conservation laws, a second formulation, and
the elastic model's stiff limit (issue "Foundation")."""

import functools
import math

import casadi as ca
import numpy as np
import pytest

from twinlift import compiled, model
from twinlift.model import geometry, params
from twinlift.flight import integrators


@pytest.fixture(scope="module")
def P():
    return params.defaults()


def pvec(P, cables="inelastic"):
    return params.vector(P, cables)


def hover_wrench(P, T=None):
    """Vertical forces that hold each helicopter's weight plus its cable tension."""
    g = P["g"]
    if T is None:
        T = geometry.static_tensions(P)
    w = np.zeros(24)
    w[2] = -(P["m1"] * g + T[0])
    w[8] = -(P["m2"] * g + T[1])
    return w


@functools.lru_cache(maxsize=None)
def trajectory_function(cables, scheme, n_steps, project=False):
    """Compiled (x0, w, p, dt) -> states after each of n_steps steps (48 x n_steps)."""
    step = integrators.free_flight_stepper(cables, scheme, project)
    x = ca.SX.sym("x", 48)
    w = ca.SX.sym("w", 24)
    p = ca.SX.sym("p", len(params.names()))
    dt = ca.SX.sym("dt")
    f = ca.Function("f", [x, w, p, dt], [step(x, w, p, dt)])
    acc = f.mapaccum("traj", n_steps, [0], [0])
    return compiled.compile_function(acc)


def fly(x0, w, p, dt, n, cables="inelastic", scheme="rk4", project=False):
    f = trajectory_function(cables, scheme, n, project)
    return np.array(f(x0, w, p, dt))


def disturbed(P, kick, rate=0.01, seed=7):
    """Hover state with the load kicked sideways and forward at `kick` ft/s, random
    smaller velocities elsewhere (rates ~`rate` rad/s), made consistent with the cables.

    Rates stay small because the Euler angles (z-y-x, z-x-y) are singular at 90 deg of
    pitch (bar: roll); a tumbling body would leave the representation, not the physics.
    """
    x = geometry.hover_state(P)
    rng = np.random.default_rng(seed)
    x[24:] += rng.standard_normal(24) * np.tile([0.5, 0.5, 0.5, rate, rate, rate], 4)
    x[42:44] += (kick, 0.7 * kick)
    return model.project(x, P)


def test_static_hover_zero_accelerations_and_tensions(P):
    """Eq. 59 with the helicopter weights held by vertical forces: at rest, paper tensions."""
    x = geometry.hover_state(P)
    xdot, T = model.multibody(x, hover_wrench(P), P)
    assert np.abs(xdot).max() < 1e-9
    # independent statics of the paper's numbers: 12,300 lb and 16,710 lb
    assert T[0] == pytest.approx(12300, rel=1e-3) and T[1] == pytest.approx(12300, rel=1e-3)
    assert T[2] == pytest.approx(16710, rel=1e-3) and T[3] == pytest.approx(16710, rel=1e-3)
    g = P["g"]
    assert T[0] == pytest.approx((P["m3"] + P["m4"]) * g / 2, rel=1e-12)
    lz = math.sqrt(P["l3"] ** 2 - (P["L"] / 2) ** 2)
    assert T[2] == pytest.approx(P["m4"] * g * P["l3"] / (2 * lz), rel=1e-12)


def test_static_hover_elastic(P):
    """Elastic cables stretched by T/k at the same configuration are also at rest."""
    T = geometry.static_tensions(P)
    Q = dict(P)
    for i in range(4):
        Q[f"l{i + 1}"] = P[f"l{i + 1}"] - T[i] / P[f"k{i + 1}"]
    x = geometry.hover_state(P)  # geometry with the stretched lengths
    xdot, Te = model.multibody(x, hover_wrench(P), Q, cables="elastic")
    assert np.abs(xdot).max() < 1e-8
    np.testing.assert_allclose(Te, T, rtol=1e-9)


def test_hover_with_attitudes_is_consistent(P):
    """The configuration builder honours the cable lengths for any helicopter attitude."""
    x = geometry.hover_state(P, attitudes=((0.05, -0.08), (-0.1, 0.2)))
    assert np.abs(model.length_error(x, P)).max() < 1e-12
    pts = model.points(x, P)
    # c1 and c2 vertical: attachment points straight above the bar ends
    np.testing.assert_allclose(pts[:2, 0], pts[:2, 2], atol=1e-12)
    np.testing.assert_allclose(pts[:2, 1], pts[:2, 3], atol=1e-12)


def test_second_formulation_lagrange_multipliers(P):
    """Inelastic accelerations and tensions equal a KKT solve built from the elastic
    model's unconstrained equations (k = 0) and the velocity-constraint matrix J."""
    rng = np.random.default_rng(3)
    Q = dict(P, k1=0.0, k2=0.0, k3=0.0, k4=0.0)
    p = pvec(Q, "elastic")
    for _ in range(3):
        x = geometry.hover_state(P, attitudes=((0.05, 0.1), (-0.04, 0.07)))
        x[:24] += 0.0  # exact geometry
        x[24:] = rng.standard_normal(24) * np.tile([3, 3, 3, 0.2, 0.2, 0.2], 4)
        x = model.project(x, P)
        w = rng.standard_normal(24) * 2000 + hover_wrench(P)
        x1, x2 = x[:24], x[24:]
        M0 = np.array(model.fn("M", "elastic")(x1, p))
        r0 = np.array(model.fn("r", "elastic")(x1, x2, w, p)).ravel()
        J = np.array(model.fn("J")(x1, p))
        E = np.array(model.fn("E")(x1))
        eps = 1e-6
        Jp = np.array(model.fn("J")(x1 + eps * E @ x2, p))
        Jm = np.array(model.fn("J")(x1 - eps * E @ x2, p))
        gamma = (Jp - Jm) @ x2 / (2 * eps)  # J' x2
        K = np.block([[M0, J.T], [J, np.zeros((4, 4))]])
        sol = np.linalg.solve(K, np.r_[r0, -gamma])
        xdot, T = model.multibody(x, w, P)
        np.testing.assert_allclose(xdot[24:], sol[:24], rtol=1e-6, atol=1e-6)
        # cable forces act as -J^T T, so the multipliers are the tensions
        np.testing.assert_allclose(T, sol[24:], rtol=1e-6, atol=1e-3)


@pytest.mark.slow
@pytest.mark.parametrize("case,kick,rate", [("free fall", 2.0, 0.005), ("lifted", 15.0, 0.01)])
def test_energy_and_lengths_conserved(P, case, kick, rate):
    """60 s with a large disturbance (the load kicked), no dissipation: energy drift
    below 1e-6 of the disturbance's kinetic energy, cable lengths within 1e-6 ft.

    Integration: RK4, dt = 2 ms, with the model's constraint stabilization (projection
    after each step; without it the acceleration-level constraints let the lengths drift
    by a few 1e-6 ft in 60 s through round-off).
    "free fall": gravity only, no external wrench. The centre of mass falls freely and its
    energy is exactly conserved on its own, so the test follows the energy of the motion
    relative to it (60 s of free fall exchange 3e9 ft lb between kinetic and potential).
    In free fall nothing holds the chain in shape, so the kick is smaller (2 ft/s): a
    harder one tumbles the bodies through the 90-deg singularity of their Euler angles
    and swings cables c1, c2 through the horizontal, where the paper-form rows
    (f x r along i_N and j_N, cf. Eqs. 9-10) are singular: see README "Limits".
    "lifted": constant vertical forces hold the helicopters (a conservative force field,
    potential -F.r), so the load swings under them (kick 15 ft/s).
    """
    x0 = disturbed(P, kick=kick, rate=rate)
    p = pvec(P)
    mass = sum(P[f"m{n}"] for n in (1, 2, 3, 4))
    m = np.repeat([P["m1"], P["m2"], P["m3"], P["m4"]], 3)
    w = np.zeros(24) if case == "free fall" else hover_wrench(P)

    def conserved(x):
        e = model.energy(x, P)
        if case == "free fall":
            pos = np.r_[x[0:3], x[6:9], x[12:15], x[18:21]]
            vel = np.r_[x[24:27], x[30:33], x[36:39], x[42:45]]
            vcm = (m * vel).reshape(4, 3).sum(axis=0) / mass
            zcm = (m * pos).reshape(4, 3).sum(axis=0)[2] / mass
            e -= 0.5 * mass * vcm @ vcm - mass * P["g"] * zcm
        for k in (0, 6):  # work potential of the constant helicopter forces
            e -= w[k:k + 3] @ x[k:k + 3]
        return e

    dt, n = 2e-3, 30000
    X = fly(x0, w, p, dt, n, project=True)
    rest = x0.copy()
    rest[24:] = 0
    kin0 = model.energy(x0, P) - model.energy(rest, P)
    assert kin0 > 500.0  # ft lb: feet-per-second motion of a 23,635-lb load
    e0 = conserved(x0)
    samples = list(range(0, n, 250)) + [n - 1]
    drift = max(abs(conserved(X[:, k]) - e0) for k in samples)
    assert drift < 1e-6 * kin0
    errs = np.array([model.length_error(X[:, k], P) for k in samples])
    assert np.abs(errs).max() < 1e-6
    # the disturbance really moved things: the load swung by many feet about the bar
    assert np.ptp(X[18, :] - X[12, :]) > 10.0
    # ... while pitch (bar: roll) stayed clear of the Euler-angle singularity and the
    # helicopter cables clear of the horizontal
    assert np.abs(X[[4, 10, 15, 22], :]).max() < 1.2
    for k in samples[::4]:
        pts = model.points(X[:, k], P)
        for a, b in ((0, 2), (1, 3)):
            r = pts[:, b] - pts[:, a]
            assert r[2] / np.linalg.norm(r) > math.cos(math.radians(80))


def test_projection_restores_constraints(P):
    x0 = disturbed(P, kick=15.0)
    bad = x0.copy()
    bad[:24] += 1e-3 * np.random.default_rng(1).standard_normal(24)
    bad[24:] += 1e-2 * np.random.default_rng(2).standard_normal(24)
    fixed = model.project(bad, P)
    assert np.abs(model.length_error(fixed, P)).max() < 1e-10
    J = np.array(model.fn("J")(fixed[:24], pvec(P)))
    assert np.abs(J @ fixed[24:]).max() < 1e-10
    # and it is a small correction
    assert np.abs(fixed - bad).max() < 0.05


@pytest.mark.slow
def test_linear_momentum_constant_without_gravity(P):
    Q = dict(P, g=0.0)
    x0 = disturbed(P, kick=15.0, rate=0.05)
    X = fly(x0, np.zeros(24), pvec(Q), 5e-3, 2000)
    m0 = model.momentum(x0, Q)
    m1 = model.momentum(X[:, -1], Q)
    scale = np.abs(m0).max()
    assert scale > 1000
    assert np.abs(m1 - m0).max() < 1e-9 * scale


@pytest.mark.slow
def test_stiff_elastic_cables_reproduce_inelastic_motion(P):
    """Elastic cables with k -> infinity converge to the inelastic motion (10 s swing)."""
    x0 = disturbed(P, kick=6.0)
    w = hover_wrench(P)
    n = 10000
    Xi = fly(x0, w, pvec(P), 1e-3, n)
    errors = []
    for k in (1e6, 1e7):
        Q = dict(P, k1=k, k2=k, k3=k, k4=k)
        # start from the same geometry with each cable stretched by its static T/k
        T = geometry.static_tensions(P)
        for i in range(4):
            Q[f"l{i + 1}"] = P[f"l{i + 1}"] - T[i] / k
        Xe = fly(x0, w, pvec(Q, "elastic"), 2e-4, 5 * n, cables="elastic")[:, 4::5]
        errors.append(np.abs(Xe[18:21] - Xi[18:21]).max())  # load position, ft
    assert np.ptp(Xi[18]) + np.ptp(Xi[19]) > 2.0  # the load did swing
    assert errors[1] < 0.02  # ft
    assert errors[1] < errors[0] / 3  # converging as k grows
