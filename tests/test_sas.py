"""Tests of the hover linearization (twinlift.linear.single) and the SAS gains (twinlift.control.sas_gains).

Independent references: the trim of twinlift.flight.trim_single (its own residual code) must be an
equilibrium of the 6-DOF equations; gravity, kinematics and the cable-load pendulum terms of
``A`` have closed forms; the heave damping is compared with blade-element/momentum theory
(Padfield, Helicopter Flight Dynamics, hover Z_w = -rho A Omega R 2 a s lambda / (16 lambda + a s));
the Jacobians with central finite differences of the nonlinear model; the SAS signs with the
nonlinear aerodynamic wrench of twinlift.aero.uh60 through twinlift.control.sas.stick_perturbation.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from twinlift.linear import single as lz
from twinlift.control import sas, sas_gains
from twinlift.aero import uh60

P = uh60.load_params()
LOAD = dict(force_ned=(0.0, 0.0, 12300.0), point_body=(0.0, 0.0, 3.6))  # paper Table 1/2 hover
IX = {n: i for i, n in enumerate(lz.STATE_NAMES)}


@pytest.fixture(scope="module")
def free():
    return lz.linearize(P)


@pytest.fixture(scope="module")
def loaded():
    return lz.linearize(P, **LOAD)


@pytest.fixture(scope="module")
def sas_data():
    return sas_gains.load_sas()


# ------------------------------------------------------------------------------ linearization

@pytest.mark.parametrize("case", ["free", "loaded"])
def test_trim_is_an_equilibrium_of_the_rigid_body_equations(case, request):
    lin = request.getfixturevalue(case)
    # trim_single solved its own force/moment balance; the 6-DOF equations must agree
    assert np.max(np.abs(lin.f0)) < 1e-8
    # and a state off the trim is not an equilibrium (the residual check can fail)
    x = lin.x0.copy()
    x[IX["theta"]] += 0.01
    assert np.max(np.abs(np.array(lz.rhs_function(P, lin.force_ned, lin.point_body)(x, lin.u0)))) > 0.1


def test_forward_flight_trim_is_an_equilibrium_too():
    # sideslip-mode trim at 60 kt: checks the body velocity built from the trim attitude
    lin = lz.linearize(P, airspeed_kt=60.0, mode="auto")
    assert lin.trim.mode == "sideslip"
    assert np.linalg.norm(lin.x0[:3]) == pytest.approx(60.0 * 1852.0 / (0.3048 * 3600.0))
    assert np.max(np.abs(lin.f0)) < 1e-8


def test_gravity_and_kinematic_entries_have_their_closed_forms(free):
    A, g = free.A, P["g"]
    phi, th = free.x0[IX["phi"]], free.x0[IX["theta"]]
    # the aerodynamics do not depend on attitude (no wind), so these are gravity alone
    assert A[IX["u"], IX["theta"]] == pytest.approx(-g * math.cos(th), rel=1e-10)
    assert A[IX["v"], IX["phi"]] == pytest.approx(g * math.cos(th) * math.cos(phi), rel=1e-10)
    assert A[IX["w"], IX["theta"]] == pytest.approx(-g * math.sin(th) * math.cos(phi), rel=1e-10)
    assert A[IX["w"], IX["phi"]] == pytest.approx(-g * math.cos(th) * math.sin(phi), rel=1e-10)
    assert A[IX["phi"], IX["p"]] == pytest.approx(1.0)
    assert A[IX["theta"], IX["q"]] == pytest.approx(math.cos(phi))
    assert A[IX["psi"], IX["r"]] == pytest.approx(math.cos(phi) / math.cos(th))
    assert np.all(A[:, IX["psi"]] == 0.0)  # heading does not feed back: neutral root


def test_cable_load_adds_the_pendulum_stiffness(free, loaded):
    # a vertical force T at h below the c.g.: L = -h T cos(theta) sin(phi), M = -h T sin(theta)
    T, h = 12300.0, 3.6
    phi, th = loaded.x0[IX["phi"]], loaded.x0[IX["theta"]]
    det = P["Ixx"] * P["Izz"] - P["Ixz"] ** 2
    dL_dphi = -h * T * math.cos(th) * math.cos(phi)
    assert loaded.A[IX["p"], IX["phi"]] == pytest.approx(P["Izz"] * dL_dphi / det, rel=1e-9)
    assert loaded.A[IX["r"], IX["phi"]] == pytest.approx(P["Ixz"] * dL_dphi / det, rel=1e-9)
    assert loaded.A[IX["q"], IX["theta"]] == pytest.approx(-h * T * math.cos(th) / P["Iyy"], rel=1e-9)
    assert free.A[IX["p"], IX["phi"]] == 0.0 and free.A[IX["q"], IX["theta"]] == 0.0


@pytest.mark.parametrize("case", ["free", "loaded"])
def test_heave_damping_matches_blade_element_momentum_theory(case, request):
    lin = request.getfixturevalue(case)
    lam = abs(lin.trim.lambda_mr)
    R = P["mr_radius"]
    a, s = P["mr_lift_slope"], P["mr_blades"] * P["mr_chord"] / (math.pi * R)
    Zw = -P["rho"] * math.pi * R ** 2 * P["mr_omega"] * R * 2 * a * s * lam / (16 * lam + a * s)
    # rotor only, no hinge offset or fuselage download: agreement within 10 %
    assert lin.A[IX["w"], IX["w"]] == pytest.approx(Zw / (P["weight"] / P["g"]), rel=0.10)


def test_jacobians_match_central_differences(loaded):
    f = lz.rhs_function(P, loaded.force_ned, loaded.point_body)
    x0, u0 = loaded.x0, loaded.u0

    def F(x, u):
        return np.array(f(x, u)).ravel()

    hx = np.array([1e-3] * 3 + [1e-5] * 6)
    A_fd = np.column_stack([(F(x0 + e, u0) - F(x0 - e, u0)) / (2 * e[i]) for i, e in enumerate(np.diag(hx))])
    B_fd = np.column_stack([(F(x0, u0 + e) - F(x0, u0 - e)) / 2e-5 for e in np.eye(4) * 1e-5])
    assert np.max(np.abs(A_fd - loaded.A) / (1.0 + np.abs(loaded.A))) < 1e-4
    assert np.max(np.abs(B_fd - loaded.B_blade) / (1.0 + np.abs(loaded.B_blade))) < 1e-4


def test_stick_inputs_go_through_the_mixing(free):
    lin_s = lz.linearize(P, inputs="stick", trim=free.trim)
    L, _ = uh60.mixing(P)
    np.testing.assert_allclose(lin_s.B, free.B_blade @ L, rtol=1e-12)
    assert lin_s.input_names == lz.STICK_INPUT_NAMES and free.input_names == lz.BLADE_INPUT_NAMES
    with pytest.raises(ValueError):
        lz.linearize(P, inputs="pedals", trim=free.trim)


# ------------------------------------------------------------------------------ SAS loop

def test_gain_matrix_is_the_law_of_twinlift_sas():
    gains = np.array([-0.1, 5.0, 3.0, 1.5, 2.0, 3.0])
    rng = np.random.default_rng(0)
    dx = rng.normal(size=9)
    x0 = rng.normal(size=9)
    x = x0 + dx
    pick = [IX[n] for n in ("phi", "theta", "w", "p", "q", "r")]
    dd = np.array(ca.DM(sas.stick_perturbation(x[pick], x0[pick], gains, ca.DM([1e6] * 4)))).ravel()
    np.testing.assert_allclose(lz.sas_gain_matrix(gains) @ dx, dd, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("case", ["free", "loaded"])
def test_sas_damps_the_rate_and_attitude_modes(case, request, sas_data):
    lin = request.getfixturevalue(case)
    gains, _ = sas_data
    op = lz.modes(lin.A)
    cl = lz.modes(lz.close_sas(lin, gains))
    for axis in ("roll", "pitch", "yaw", "heave"):
        o, c = lz.primary_mode(op, axis), lz.primary_mode(cl, axis)
        assert c.eig.real < o.eig.real, (axis, o, c)
        assert c.eig.real < -0.5, (axis, c)  # slowest design target: attitude pole -0.5 /s
    # every root but the neutral heading is stable with the SAS
    others = [m for m in cl if m.name != "heading (neutral)"]
    assert len(others) == len(cl) - 1
    assert max(m.eig.real for m in others) < -0.05
    heading = lz.find_mode(cl, "heading")
    assert abs(heading.eig) < 1e-9  # the SAS has no heading feedback: heading stays neutral


def test_bare_hover_is_unstable_and_the_sas_stabilizes_it(free, sas_data):
    op = lz.modes(free.A)
    assert max(m.eig.real for m in op) > 0.0  # the classic hover oscillation
    osc = lz.find_mode(op, "longitudinal hover oscillation")
    assert osc.eig.real > 0 and osc.eig.imag > 0
    cl = lz.modes(lz.close_sas(free, sas_data[0]))
    assert max(m.eig.real for m in cl) < 1e-9


def test_zero_gains_leave_the_eigenvalues_alone(free):
    np.testing.assert_array_equal(lz.close_sas(free, np.zeros(6)), free.A)


# ------------------------------------------------------------------------------ signs

def _wrench_change(lin, state, step, gains):
    """Change of the aerodynamic force/moment (body axes) caused by the SAS output alone."""
    x = lin.x0.copy()
    x[IX[state]] += step
    pick = [IX[n] for n in ("phi", "theta", "w", "p", "q", "r")]
    dd = np.array(ca.DM(sas.stick_perturbation(x[pick], lin.x0[pick], gains, ca.DM([1e3] * 4)))).ravel()
    vb, om = x[0:3], x[3:6]

    def fm(u):
        F, M = uh60.wrench(vb, om, u, uh60.rotor_state(vb, om, u, P, P["rho"]), P, P["rho"])
        return np.concatenate([np.array(ca.DM(F)).ravel(), np.array(ca.DM(M)).ravel()])

    return fm(lin.u0 + lin.L @ dd) - fm(lin.u0), dd


# state, gain, component of (X, Y, Z, L, M, N) the SAS must push against it
SIGN_CASES = [("w", "K_w", 2), ("q", "K_q", 4), ("theta", "K_theta", 4), ("p", "K_p", 3), ("phi", "K_phi", 3),
              ("r", "K_r", 5)]


@pytest.mark.parametrize("state, gain, comp", SIGN_CASES)
def test_each_gain_restores_its_disturbance(free, sas_data, state, gain, comp):
    gains, _ = sas_data
    only = np.where(np.array(sas.GAIN_NAMES) == gain, gains, 0.0)
    step = 1.0 if state == "w" else 0.02  # ft/s, rad/s or rad
    d, dd = _wrench_change(free, state, step, only)
    assert d[comp] * step < 0, (state, d)   # w down -> force up (Z < 0); rate/angle + -> moment -
    # the opposite sign of the gain would push the wrong way (the check can fail)
    d_bad, _ = _wrench_change(free, state, step, -only)
    assert d_bad[comp] * step > 0


def test_gain_signs_in_the_cockpit_senses(sas_data):
    # TM-85890 senses: a sink must raise the collective, so K_w < 0; the others are positive
    g = dict(zip(sas.GAIN_NAMES, sas_data[0]))
    assert g["K_w"] < 0
    assert all(g[k] > 0 for k in ("K_q", "K_theta", "K_p", "K_phi", "K_r"))


def test_sign_check_helper_agrees(loaded, sas_data):
    res = lz.sas_sign_check(loaded, sas_data[0], P)
    assert set(res) == {"w", "q", "theta", "p", "phi", "r"}
    assert all(r[3] for r in res.values())
    assert not any(r[3] for r in lz.sas_sign_check(loaded, -sas_data[0], P).values())


# ------------------------------------------------------------------------------ gains data

def test_yaml_gains_follow_the_design_rule(free):
    rule = sas_gains.design_gains(free.A, free.B_stick)
    stored, _ = sas_gains.load_sas()
    # stored to 3 significant digits; a larger gap means the model changed: rerun scripts/sas_design.py
    np.testing.assert_allclose(stored, rule, rtol=0.02)


def test_design_rule_places_the_single_axis_poles(free):
    t = sas_gains.design_targets()
    g = dict(zip(sas.GAIN_NAMES, sas_gains.design_gains(free.A, free.B_stick, t)))
    A, B = free.A, free.B_stick
    assert A[2, 2] - B[2, 0] * g["K_w"] == pytest.approx(-1 / t["tau_w"])
    pitch = np.roots([1.0, -(A[4, 4] - B[4, 1] * g["K_q"]), B[4, 1] * g["K_theta"]])
    np.testing.assert_allclose(np.sort(pitch.real), np.sort([-1 / t["tau_q"], -t["omega_theta"]]), rtol=1e-9)
    roll = np.roots([1.0, -(A[3, 3] - B[3, 2] * g["K_p"]), B[3, 2] * g["K_phi"]])
    np.testing.assert_allclose(np.sort(roll.real), np.sort([-1 / t["tau_p"], -t["omega_phi"]]), rtol=1e-9)
    assert A[5, 5] - B[5, 3] * g["K_r"] == pytest.approx(-1 / t["tau_r"])


def test_load_sas_shapes_overrides_and_errors():
    gains, auth = sas_gains.load_sas()
    assert gains.shape == (6,) and auth.shape == (4,)
    assert np.all(auth > 0)
    g2, a2 = sas_gains.load_sas({"K_q": 1.5, "authority_p": 0.35})
    assert g2[sas.GAIN_NAMES.index("K_q")] == 1.5 and a2[3] == 0.35
    assert np.array_equal(np.delete(g2, 1), np.delete(gains, 1))
    with pytest.raises(KeyError, match="K_qq"):
        sas_gains.load_sas({"K_qq": 1.0})
    with pytest.raises(KeyError, match="tau_q"):  # design targets are not overridable gains
        sas_gains.load_sas({"tau_q": 1.0})
    with pytest.raises(ValueError):
        sas_gains.load_sas({"authority_e": -1.0})


def test_every_yaml_entry_has_value_unit_and_source():
    table = sas_gains.describe_sas()
    assert set(table) == {"gains", "authority", "design"}
    assert set(table["gains"]) == set(sas.GAIN_NAMES)
    assert set(table["authority"]) == set(sas_gains.AUTHORITY_NAMES)
    for section in table.values():
        for name, entry in section.items():
            assert isinstance(entry["value"], (int, float)), name
            assert entry["unit"] and len(entry["source"]) > 20, name


def test_saturation_levels():
    lv = sas_gains.saturation_levels([-0.1, 5.0, 2.0, 1.0, 2.0, 4.0], [1.0, 1.0, 1.0, 0.7])
    assert lv["w"] == pytest.approx(10.0) and lv["q"] == pytest.approx(0.2) and lv["r"] == pytest.approx(0.175)
    assert math.isinf(sas_gains.saturation_levels(np.zeros(6), [1.0] * 4)["p"])


# ------------------------------------------------------------------------------ mode helper

def test_modes_names_a_synthetic_system():
    A = np.zeros((9, 9))
    A[IX["p"], IX["p"]] = -3.0
    A[IX["phi"], IX["p"]] = 1.0
    A[IX["w"], IX["w"]] = -0.5
    A[IX["psi"], IX["r"]] = 1.0
    A[IX["r"], IX["r"]] = -0.2
    # a lightly damped longitudinal oscillation: u and theta
    A[IX["u"], IX["u"]] = -0.1
    A[IX["u"], IX["theta"]] = -32.0
    A[IX["theta"], IX["q"]] = 1.0
    A[IX["q"], IX["u"]] = 0.01
    A[IX["q"], IX["q"]] = -0.5
    A[IX["v"], IX["v"]] = -0.05
    ml = lz.modes(A)
    assert lz.find_mode(ml, "roll subsidence").eig == pytest.approx(-3.0)
    assert lz.find_mode(ml, "roll subsidence").dominant == "p"
    assert lz.find_mode(ml, "heave").eig == pytest.approx(-0.5)
    assert lz.find_mode(ml, "yaw").eig == pytest.approx(-0.2)
    assert lz.find_mode(ml, "sway").eig == pytest.approx(-0.05)
    assert lz.find_mode(ml, "heading").eig == 0
    m = lz.primary_mode(ml, "heave")
    assert m.zeta == pytest.approx(1.0) and m.tau == pytest.approx(2.0)
    with pytest.raises(KeyError):
        lz.find_mode(ml, "subsidence")  # several match


# ------------------------------------------------------ the dynamic rotor (issue 17)
@pytest.fixture(scope="module")
def dynamic_hover():
    return lz.linearize(uh60.load_params(), 0.0, rotor_model="dynamic")


@pytest.mark.parametrize("kt", [0.0, 40.0, 100.0])
def test_the_dynamic_rotor_rests_in_its_quasi_steady_trim(kt):
    """The Pitt-Peters inflow and tip-path-plane states (uh60.main_rotor_dynamics) have the steady
    state of the quasi-steady rotor with the steady inflow gradient and the moment forcing
    (uh60.dynamic_steady_params): at that model's trim, with the rotor states of
    uh60.rotor_dynamic_state, all 14 derivatives vanish, and the 9 body derivatives are those of
    the quasi-steady linearization's trim."""
    P = uh60.load_params()
    d = lz.linearize(P, kt, rotor_model="dynamic")
    q = lz.linearize(uh60.dynamic_steady_params(P), kt)
    assert d.A.shape == (14, 14) and d.state_names[9:] == uh60.ROTOR_DYNAMIC_STATES
    assert np.abs(d.f0).max() < 1e-9
    np.testing.assert_allclose(d.x0[:9], q.x0, atol=1e-12)
    if kt > 0:  # more inflow at the rear: lambda_1c > 0 in forward flight
        assert d.x0[11] > 0.1 * d.x0[9]


def _rotor_block_roots(lin):
    return np.sort_complex(np.linalg.eigvals(lin.A[9:, 9:]))


def test_dynamic_rotor_hover_roots_match_an_independent_hover_model(dynamic_hover):
    """Hover at 16,400 lb, body held (the rotor block of A), against tests/hover_rotor_model.py
    (a hand-derived hover rotor from the sources: its own constants, Lock number, flap frequency
    with the hinge offset, the three Pitt-Peters states with the moment forcing, momentum
    theory's lambda_0 for T = W): the five roots of its first-order tip-path-plane model within
    1 % (the uniform inflow -16.5 /s; the coupled flapping-inflow pairs -6.0 +/- 0.3j /s and
    -26.0 +/- 0.3j /s). Its second-order multiblade flapping puts the regressing flap mode within
    1 % of the first-order model's slow pair (the lag form holds), and without the moment forcing
    the same model has the tip-path plane at -1/tau_f = -12.2 /s and the cyclic inflow at
    -Omega lambda_0/M22 = -12.9 /s: the forcing halves the flapping root. A wrong M11 or M22, a
    moment forcing of the wrong sign or none fails it."""
    import hover_rotor_model as HR
    got = _rotor_block_roots(dynamic_hover)
    lam0, A = HR.first_order(HR.WEIGHT)
    ref = HR.roots(A)
    assert dynamic_hover.x0[9] == pytest.approx(lam0, rel=0.005)
    for g, r in zip(got, ref):
        assert abs(g - r) < 0.01 * abs(r), (got, ref)
    slow = min(got, key=lambda e: abs(e.real))
    assert slow.real == pytest.approx(-6.0, abs=0.1)
    regressing = max(HR.roots(HR.second_order(HR.WEIGHT)[1]), key=lambda e: e.real)
    assert regressing.real == pytest.approx(slow.real, rel=0.01)
    thrust_only = HR.roots(HR.first_order(HR.WEIGHT, moments=False)[1])
    np.testing.assert_allclose(np.sort(thrust_only.real)[-2:], [-1 / HR.TAU_F] * 2, rtol=1e-12)
    assert 1.9 < -1 / HR.TAU_F / slow.real < 2.1
    assert float(uh60.flapping_time_constant(dynamic_hover.P, P["rho"])) == pytest.approx(HR.TAU_F, rel=1e-9)


def test_dynamic_rotor_keeps_the_slow_modes_and_couples_the_fast_ones(dynamic_hover):
    """Beside the quasi-steady rotor with the same steady state (inflow gradient and moment
    forcing): the six modes slower than 1 rad/s move by less than 5 %; three rotor roots lie
    beyond 15 rad/s (the inflow-flapping pair and the uniform inflow); the quasi-steady model's
    fast body subsidence (-5.2 /s) and its pitch-roll one (-1.5 /s) become, with the rotor's lag,
    four roots between 1.5 and 15 rad/s among them a roll oscillation (-3.3 +/- 4.3j /s) with
    the flapping: the dynamics the controller's quasi-steady design model does not have."""
    q = lz.linearize(uh60.dynamic_steady_params(dynamic_hover.P), 0.0)
    eq = np.linalg.eigvals(q.A)
    ed = np.linalg.eigvals(dynamic_hover.A)
    slow_q = sorted((e for e in eq if 1e-9 < abs(e) < 1.0), key=lambda e: (e.real, e.imag))
    slow_d = sorted((e for e in ed if 1e-9 < abs(e) < 1.0), key=lambda e: (e.real, e.imag))
    assert len(slow_q) == len(slow_d) == 6
    for a, b in zip(slow_q, slow_d):
        assert abs(a - b) < 0.05 * abs(a), (a, b)
    assert sum(abs(e) > 15.0 for e in ed) == 3
    fast_q = [e for e in eq if abs(e) > 1.2]
    fast_d = [e for e in ed if 1.5 < abs(e) < 15.0]
    assert len(fast_q) == 2 and all(abs(e.imag) < 1e-9 for e in fast_q)
    assert len(fast_d) == 4 and sum(abs(e.imag) > 3.0 for e in fast_d) == 2
    names = [m.name for m in lz.modes(dynamic_hover.A, dynamic_hover.state_names, lz.DYNAMIC_MODE_SCALE)]
    assert sum("inflow" in n or "flapping" in n for n in names) >= 2


def test_dynamic_rotor_keeps_the_slow_modes_at_40_kt():
    """The same comparison in forward flight (docs/uh60.md 11.7, 40 kt): the six roots slower
    than 1.2 rad/s, the unstable +0.25 /s divergence among them, move by less than 5 %
    against the quasi-steady rotor with the same steady state; three rotor roots lie beyond
    15 rad/s; the two fast body subsidences (-4.7 and -2.3 /s) become two oscillations with the
    rotor lag (-4.3 +/- 4.4j and -2.7 +/- 1.3j /s)."""
    P = uh60.load_params()
    ed = np.linalg.eigvals(lz.linearize(P, 40.0, rotor_model="dynamic").A)
    eq = np.linalg.eigvals(lz.linearize(uh60.dynamic_steady_params(P), 40.0).A)
    slow_q = sorted((e for e in eq if 1e-9 < abs(e) < 1.2), key=lambda e: (e.real, e.imag))
    slow_d = sorted((e for e in ed if 1e-9 < abs(e) < 1.2), key=lambda e: (e.real, e.imag))
    assert len(slow_q) == len(slow_d) == 6
    for a, b in zip(slow_q, slow_d):
        assert abs(a - b) < 0.05 * abs(a), (a, b)
    assert max(e.real for e in slow_d) == pytest.approx(0.25, abs=0.02)
    assert sum(abs(e) > 15.0 for e in ed) == 3
    fast_q = [e for e in eq if abs(e) > 1.2]
    fast_d = [e for e in ed if 1.2 < abs(e) < 15.0]
    assert len(fast_q) == 2 and all(abs(e.imag) < 1e-9 for e in fast_q)
    assert len(fast_d) == 4 and all(abs(e.imag) > 1.0 for e in fast_d)


# ------------------------------------------------- the one linear package (issue 26): ss, Mode

@pytest.mark.parametrize("inputs", ["blade", "stick"])
def test_the_helicopter_linearization_is_a_python_control_state_space(inputs):
    """HelicopterLinearization.ss(): a continuous python-control StateSpace of the same
    arrays (outputs the states: C = I, D = 0), signals named; its poles are the roots of
    det(sI - A) = 0, found by numpy's characteristic polynomial, a second route to them."""
    import control
    from twinlift import linear
    lin = linear.linearize_helicopter(P, inputs=inputs)
    sys_ = lin.ss()
    assert sys_.isctime(strict=True)
    for got, want in ((sys_.A, lin.A), (sys_.B, lin.B), (sys_.C, np.eye(9)), (sys_.D, np.zeros((9, 4)))):
        np.testing.assert_array_equal(got, want)
    assert list(sys_.state_labels) == list(lz.STATE_NAMES) == list(sys_.output_labels)
    assert list(sys_.input_labels) == list(lz.BLADE_INPUT_NAMES if inputs == "blade" else lz.STICK_INPUT_NAMES)
    poles = np.sort_complex(control.poles(sys_))
    charpoly = np.sort_complex(np.roots(np.poly(lin.A)))
    np.testing.assert_allclose(poles, charpoly, atol=1e-6)
    dyn = linear.linearize_helicopter(P, rotor_model="dynamic").ss()
    assert list(dyn.state_labels) == list(lz.DYNAMIC_STATE_NAMES) and dyn.nstates == 14


def test_one_helicopters_modes_are_the_packages_mode_with_its_figures(free):
    """linear.modes of one helicopter gives linear.Mode (the one class; the old name
    twinlift.linearize.modes the same list), whose figures satisfy their definitions: the
    amplitude |exp(eig t)| halves over t_half, doubles over t_double, falls by e over tau;
    the phase turns by 2 pi over a period; zeta omega_n = -Re. Shares over the model's groups
    (linear.GROUPS, in its order) and over its states sum to 1; the group is the largest."""
    import twinlift.linearize as old
    from twinlift import linear
    ml = linear.modes(free)
    assert [(m.eig, m.name) for m in ml] == [(m.eig, m.name) for m in old.modes(free.A)]
    assert {type(m) for m in ml} == {linear.Mode} and old.Mode is linear.Mode
    order = list(linear.GROUPS)
    for m in ml:
        assert list(m.shares) == [g for g in order if g in m.shares]
        assert set(m.shares) == {"surge", "sway", "heave", "roll", "pitch", "yaw", "heading"}
        assert sum(m.shares.values()) == pytest.approx(1.0) and sum(m.participation.values()) == pytest.approx(1.0)
        assert m.group == max(m.shares, key=m.shares.get)
        assert m.dominant in linear.GROUPS[m.group] or m.shares[m.group] < 0.5
        assert m.coordinates[m.dominant] == pytest.approx(1.0)
        e = m.eig
        if m.t_half is not None:
            assert abs(np.exp(e * m.t_half)) == pytest.approx(0.5)
        if m.t_double is not None:
            assert abs(np.exp(e * m.t_double)) == pytest.approx(2.0)
        if math.isfinite(m.tau):
            assert abs(np.exp(e * m.tau)) == pytest.approx(math.exp(-1.0))
        if m.period is not None:
            assert e.imag * m.period == pytest.approx(2 * math.pi)
        if m.omega_n > 1e-9:
            assert m.zeta * m.omega_n == pytest.approx(-e.real) and m.omega_n ** 2 == pytest.approx(abs(e) ** 2)
    unstable = linear.find(ml, "longitudinal hover oscillation")   # docs/sas.md 6.1: +0.057 +- 0.287i
    assert unstable.t_half is None and unstable.t_double == pytest.approx(math.log(2) / 0.057, rel=0.01)
    assert unstable.group == "surge" and unstable.dominant == "u"


def test_the_dynamic_rotors_modes_are_named_by_the_one_groups_table(dynamic_hover):
    """One helicopter with the dynamic rotor: its rotor modes belong to the groups the
    twin-lift system's rotor modes belong to ("rotor inflow", "rotor flapping" of
    linear.GROUPS). The roots are docs/uh60.md 11.7's: the uniform inflow -17.19 /s, the
    inflow-roll pair -26.05 +- 0.88j /s, the pitch-flapping subsidence -5.148 /s."""
    from twinlift import linear
    ml = linear.modes(dynamic_hover)
    inflow = linear.find(ml, "rotor inflow subsidence")
    assert inflow.eig.real == pytest.approx(-17.19, abs=0.01) and inflow.eig.imag == 0.0
    assert inflow.group == "rotor inflow" and inflow.dominant == "lambda0"
    pair = ml[0]
    assert pair.eig == pytest.approx(-26.05 + 0.88j, abs=0.01)
    assert pair.group == "rotor inflow" and pair.name == "rotor inflow-roll subsidence pair"
    pitch = linear.find(ml, "flapping subsidence")
    assert pitch.eig.real == pytest.approx(-5.148, abs=0.001) and pitch.name == "pitch-rotor flapping subsidence"
    assert all(m.omega_n > 8.0 for m in ml if m.group.startswith("rotor"))
    assert set(linear.GROUPS["rotor inflow"]) >= set(uh60.ROTOR_DYNAMIC_STATES[:3])
