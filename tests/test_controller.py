"""The feedback-linearizing controller (Eqs. 50-58) and its command generator (Eqs. 60-62)."""


import casadi as ca
import numpy as np
import pytest

from twinlift.control import commands, feedback, gains
from twinlift.flight import simulate, trim
from twinlift import model, signals
from twinlift.model import params, system
from twinlift.model.structure import Structure
from twinlift.aero import uh60

RHO = 0.0023769
A = system.aero_vector()
AIR = system.still_air()


@pytest.fixture(scope="module")
def setup():
    structure = Structure()
    P = params.defaults()
    tr = trim.trim(structure, P, RHO)
    lo, hi = uh60.control_limits(uh60.load_params())
    c = gains.control_vector(tr, limits=(lo - 1.0, hi + 1.0))  # no clipping here
    return structure, P, tr, c


def law_outputs(law, x, u_prev, cmd, p, c):
    """The control law's outputs as numpy arrays, by name (still air, the tables' data)."""
    out = law(x, u_prev, np.zeros(14), cmd, AIR, p, A, RHO, c)
    return dict(zip(law.name_out(), (np.array(o) for o in out)))


def perturbed(tr, seed):
    rng = np.random.default_rng(seed)
    x = tr.x.copy()
    x[24:] += rng.normal(size=24) * np.tile([4, 4, 2, 0.05, 0.05, 0.05], 4)
    x[:24] += rng.normal(size=24) * np.tile([0.5, 0.5, 0.5, 0.02, 0.02, 0.05], 4)
    return x


def command(tr, seed):
    rng = np.random.default_rng(seed)
    y_trim = np.array(model.fn("outputs")(tr.x[:24])).ravel()
    return np.r_[y_trim + rng.normal(size=14) * 0.5, rng.normal(size=14) * 0.3, rng.normal(size=14) * 0.1]


def y_of(x):
    return np.array(model.fn("outputs")(x[:24])).ravel()


def output_acceleration_fd(f_x2dot, x, h=2e-3, n=8):
    """d2y/dt2 at x by central differences of y along the motion, integrated with RK4
    (n substeps) forward and backward in time, Richardson-extrapolated (h, h/2) so the
    error is O(h^4); f_x2dot(x) gives x2'."""
    return (4 * _central(f_x2dot, x, h / 2, n) - _central(f_x2dot, x, h, n)) / 3


def _central(f_x2dot, x, h, n):
    E = model.fn("E")

    def xdot(s):
        return np.r_[np.array(E(s[:24])) @ s[24:], f_x2dot(s)]

    def go(s, dt):
        for _ in range(n):
            k1 = xdot(s)
            k2 = xdot(s + dt / 2 * k1)
            k3 = xdot(s + dt / 2 * k2)
            k4 = xdot(s + dt * k3)
            s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return s
    return (y_of(go(x, h / n)) - 2 * y_of(x) + y_of(go(x, -h / n))) / h**2


@pytest.mark.parametrize("seed", [1, 2])
def test_D_and_fstar_against_finite_differences_frozen(setup, seed):
    """Eq. 52 with the rotor state frozen (Eq. 41): y'' = f* + D u_out, checked against
    finite differences of y along the plant's motion with that u and z."""
    structure, P, tr, c = setup
    p = params.vector(P)
    law = simulate.control_law(Structure(controller_rotor="frozen"))
    f = system.functions(structure)
    x = perturbed(tr, seed)
    u_prev = tr.u + np.random.default_rng(seed).normal(size=8) * 0.01
    o = law_outputs(law, x, u_prev, command(tr, seed), p, c)
    u, u_out, y = o["u"].ravel(), o["u_out"].ravel(), o["y"]
    z = np.array(f["rotor_state"](x, u_prev, A, RHO, AIR)).ravel()  # frozen at the lagged control
    assert np.abs(u_out).max() > 1e-3  # the test exercises D, not only f*
    fd = output_acceleration_fd(lambda s: np.array(f["accel"](s, u, z, p, A, RHO, AIR)[0]).ravel(), x)
    pred = o["fstar"].ravel() + o["D"] @ u_out
    np.testing.assert_allclose(pred, fd, rtol=1e-4, atol=1e-6)
    # y and y' too
    np.testing.assert_allclose(y.ravel(), y_of(x), atol=1e-12)


def test_D_and_fstar_quasi_steady_match_the_physical_plant(setup):
    """The default design linearizes Eq. 38 + Eq. 39 about u_prev; at u = u_prev its
    prediction is the physical plant's output acceleration."""
    structure, P, tr, c = setup
    p = params.vector(P)
    law = simulate.control_law(Structure(controller_rotor="quasi_steady"))
    f = system.functions(structure)
    x = perturbed(tr, 5)
    u_prev = tr.u.copy()
    for _ in range(30):  # the controller's fixed point u = u_prev
        o = law_outputs(law, x, u_prev, command(tr, 5), p, c)
        u_new = o["u"].ravel()
        if np.abs(u_new - u_prev).max() < 1e-13:
            break
        u_prev = u_new
    u, fstar, D = o["u"].ravel(), o["fstar"].ravel(), o["D"]
    u_out = o["u_out"].ravel()
    fd = output_acceleration_fd(
        lambda s: np.array(f["xdot"](s, u, p, A, RHO, AIR)[0]).ravel()[24:], x)
    np.testing.assert_allclose(fstar + D @ u_out, fd, rtol=1e-4, atol=1e-6)


def test_least_squares_is_eq57(setup):
    rng = np.random.default_rng(0)
    D = rng.normal(size=(14, 8))
    rhs = rng.normal(size=14)
    u = np.array(feedback.least_squares(ca.DM(D), ca.DM(rhs))).ravel()
    # the damping (1e-9 of the mean eigenvalue of D^T D) moves the answer by ~1e-7 here
    np.testing.assert_allclose(u, np.linalg.solve(D.T @ D, D.T @ rhs), rtol=1e-6)
    np.testing.assert_allclose(u, np.linalg.lstsq(D, rhs, rcond=None)[0], rtol=1e-6)
    # rank-deficient D: a finite, minimum-norm-like answer instead of a failure
    D[:, 7] = D[:, 6]
    u = np.array(feedback.least_squares(ca.DM(D), ca.DM(rhs))).ravel()
    assert np.all(np.isfinite(u))
    np.testing.assert_allclose(u, np.linalg.pinv(D) @ rhs, rtol=1e-4, atol=1e-6)
    # weights: a zero weight drops an output
    w = np.ones(14)
    w[3] = 0
    uw = np.array(feedback.least_squares(ca.DM(D[:, :7]), ca.DM(rhs), ca.DM(w))).ravel()
    keep = np.arange(14) != 3
    np.testing.assert_allclose(uw, np.linalg.lstsq(D[keep, :7], rhs[keep], rcond=None)[0], rtol=1e-6)


def test_outer_loop_cancels_the_sas_when_D_has_full_rank(setup):
    """With rank(D) = 8, u = u_in + D+ (v - f0* - D u_in) = D+ (v - f0*): the applied
    control does not depend on the SAS gains (docs/controller.md)."""
    structure, P, tr, c = setup
    p = params.vector(P)
    law = simulate.control_law(Structure(controller_rotor="quasi_steady"))
    x = perturbed(tr, 9)
    cmd = command(tr, 9)
    c_off = c.copy()
    c_off[signals.CTRL.slice("sas_gains")] = 0.0
    on = law_outputs(law, x, tr.u, cmd, p, c)
    u_off = law_outputs(law, x, tr.u, cmd, p, c_off)["u"].ravel()
    assert np.abs(on["u_in"].ravel() - tr.u).max() > 1e-4  # the SAS does act ...
    np.testing.assert_allclose(on["u"].ravel(), u_off, atol=1e-9)  # ... and is cancelled


def test_controls_are_clipped_and_flagged(setup):
    structure, P, tr, c = setup
    p = params.vector(P)
    law = simulate.control_law(Structure(controller_rotor="quasi_steady"))
    tight = c.copy()
    tight[signals.CTRL.slice("u_min")] = tr.u - 1e-4
    tight[signals.CTRL.slice("u_max")] = tr.u + 1e-4
    o = law_outputs(law, perturbed(tr, 3), tr.u, command(tr, 3), p, tight)
    u, sat = o["u"].ravel(), o["sat"].ravel()
    assert np.all(u <= tr.u + 1e-4 + 1e-15) and np.all(u >= tr.u - 1e-4 - 1e-15)
    assert np.abs(sat).sum() > 0
    assert set(np.unique(sat)) <= {-1.0, 0.0, 1.0}


def test_quintic_segments_eq62():
    t = np.linspace(0, 120, 9601)
    segs = [commands.Segment("height", 0, 6, 25), commands.Segment("xbar", 6, 100, 2250),
            commands.Segment("height", 106, 6, -25)]
    d, v, a, j = commands.channel_commands(t, segs, "xbar")
    # the paper's Eq. 62 written out
    s = np.clip((t - 6) / 100, 0, 1)
    np.testing.assert_allclose(d, 2250 * (10 * s**3 - 15 * s**4 + 6 * s**5), atol=1e-9)
    assert v.max() == pytest.approx(1.875 * 2250 / 100, rel=1e-6)  # 42.19 ft/s = 25.0 kt
    for t0 in (6.0, 106.0):  # zero velocity and acceleration at both ends
        k = np.argmin(np.abs(t - t0))
        assert abs(v[k]) < 1e-9 and abs(a[k]) < 1e-9
    np.testing.assert_allclose(np.gradient(d, t), v, atol=1e-3)
    np.testing.assert_allclose(np.gradient(v, t), a, atol=1e-3)
    h = commands.channel_commands(t, segs, "height")[0]
    assert h.max() == pytest.approx(25.0) and abs(h[-1]) < 1e-12


def test_heading_commands_eq60():
    t = np.linspace(0, 40, 801)
    # a quarter circle at constant speed: heading rate = speed / radius
    R, w = 500.0, 0.02
    vx, vy = -R * w * np.sin(w * t), R * w * np.cos(w * t)
    ax, ay = -R * w**2 * np.cos(w * t), -R * w**2 * np.sin(w * t)
    jx, jy = R * w**3 * np.sin(w * t), -R * w**3 * np.cos(w * t)
    psi, rate, acc = commands.headings(vx, vy, ax, ay, jx, jy, psi0=0.0)
    np.testing.assert_allclose(psi, np.pi / 2 + w * t, atol=1e-9)
    np.testing.assert_allclose(rate, w, atol=1e-12)
    np.testing.assert_allclose(acc, 0.0, atol=1e-12)
    # defined at zero speed: the last heading is held, with zero rate
    z = np.zeros(5)
    psi0, r0, a0 = commands.headings(z, z, z, z, z, z, psi0=0.3)
    assert np.all(psi0 == 0.3) and np.all(r0 == 0) and np.all(a0 == 0)
    # backwards then forwards: the heading unwraps instead of jumping by 2 pi
    vx = np.r_[-np.ones(3) * 5, np.zeros(2), np.ones(3) * 5]
    psi, _, _ = commands.headings(vx, 0 * vx + 1e-9, 0 * vx, 0 * vx, 0 * vx, 0 * vx, psi0=3.0)
    assert np.all(np.abs(np.diff(psi)) <= np.pi + 1e-9)


def test_output_commands_hold_trim_values():
    y_trim = np.arange(14) * 0.1
    segs = [commands.Segment("height", 0, 6, 25)]
    yc, ycd, ycdd = commands.output_commands(np.array([0.0, 3.0, 6.0, 10.0]), segs, y_trim)
    assert yc[2, -1] == pytest.approx(y_trim[2] - 25)  # height up is z4 down
    np.testing.assert_allclose(yc[3:10, :], np.repeat(y_trim[3:10, None], 4, axis=1))
    assert ycd[2, 1] < 0
