"""Tests of the UH-60A aerodynamic model: twinlift.aero.uh60 and its component modules.

References are independent of the model code: TM-84281's closed forms in hub-wind axes
(tests/tm84281_forms.py, transcribed from uh60-model.md), textbook flapping and momentum-theory
results, numbers printed in uh60-model.md / TM-85890 transcriptions, GenHel's fuselage tables
(as quoted in uh60-model.md 4.4), and structural properties (affinity in u, symmetry, finite
gradients at exact hover).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
import yaml

import tm84281_forms as TM
from twinlift.aero import controls, empennage, fuselage, main_rotor, rotor, tail_rotor, uh60
from twinlift.aero import frames as fr

P = uh60.load_params()
RHO = P["rho"]
DEG = math.pi / 180
RAW = yaml.safe_load(open(uh60.UH60_YAML, encoding="utf-8"))


def _rd(eps=0.0, gam=8.0, K1=0.0, p2=1.0, hs=1.0, wg=0.0, twist=0.0, k_hub=0.0):
    return rotor.RotorData(radius=26.83, omega=27.0, blades=4, chord=1.73, lift_slope=5.73, twist=twist, eps=eps,
                           lock=gam, p2=p2, hs=hs, k1=K1, w_g=wg, k_hub=k_hub, delta0=0.009, delta2=0.3)


def _solve(kin, th0, A1, B1, lam, rd):
    fs = rotor.flapping_system(kin, th0, A1, B1, rd)
    return np.array(ca.solve(ca.DM(fs.K), ca.DM(fs.f0 + fs.fl * lam))).ravel()


# ---------------------------------------------------------------------------------------- data
def test_every_parameter_has_value_unit_source():
    for name, entry in RAW.items():
        assert set(entry) >= {"value", "unit", "source"}, name
        assert isinstance(entry["value"], (int, float)), name
        assert str(entry["source"]).strip() and str(entry["unit"]).strip(), name
    assert all(isinstance(v, float) for v in P.values())


def test_overrides_and_unknown_key():
    assert uh60.load_params({"rho": 0.002})["rho"] == 0.002
    with pytest.raises(KeyError, match="did you mean 'rho'"):
        uh60.load_params({"rhoo": 0.002})
    from twinlift.errors import ConfigError
    with pytest.raises(ConfigError, match="hs_surface_tables: expected 0 or 1"):
        uh60.load_params({"hs_surface_tables": 2.0})
    assert uh60.load_params({"hs_surface_tables": 1})["hs_surface_tables"] == 1


def test_data_cross_checks_against_transcriptions():
    # solidity b c/(pi R) = 0.08210 (TM-85890 Table 1 via celikgo/galata)
    assert main_rotor.data(P, RHO).sigma == pytest.approx(0.08210, abs=2e-5)
    # tail-rotor chord 0.81 ft (GenHel CHRDTR) from sigma = 0.1875
    assert tail_rotor.data(P, RHO).chord == pytest.approx(0.81, abs=0.002)
    # I_beta = 1490 slug ft^2, P^2 = 1.0727, K_hub = 2758 ft lb/deg (uh60-model.md 2.7, 6)
    i_beta = P["rho_lock_ref"] * P["mr_lift_slope"] * P["mr_chord"] * P["mr_radius"] ** 4 / P["mr_lock"]
    assert i_beta == pytest.approx(1490, abs=2)
    rd = main_rotor.data(P, RHO)
    assert rd.p2 == pytest.approx(1.0727, abs=2e-4)
    assert rd.k_hub * DEG == pytest.approx(2758, abs=5)
    # Lock number scales with density
    assert main_rotor.data(P, RHO / 2).lock == pytest.approx(P["mr_lock"] / 2)


# ------------------------------------------------------------------------ rotor vs TM-84281 forms
@pytest.mark.parametrize("eps,K1", [(0.0, 0.0), (0.0, 0.7), (0.04659, 0.0), (0.04659, 0.7)])
def test_flapping_equations_match_tm84281_closed_forms(eps, K1):
    rng = np.random.default_rng(3)
    tol = 1e-12 if eps == 0 else 1e-4  # the closed forms drop O(eps^3) terms
    for _ in range(40):
        mu, lam, pb, qb = rng.uniform(0, 0.4), rng.uniform(-0.08, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)
        th0, A1, B1, tw = rng.uniform(0.1, 0.5), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), -0.3142
        rd = _rd(eps, 8.19, K1, 1.07, 1.07, 0.0025, tw)
        fs = rotor.flapping_system(rotor.Kinematics(mu, 0.0, 0.0, pb, qb), th0, A1, B1, rd)
        K_ref, f_ref = TM.flapping_matrices(mu, lam, pb, qb, th0, tw, A1, B1, eps, 8.19, K1, 1.07, 1.07, 0.0025)
        assert np.allclose(np.array(ca.DM(fs.K)), K_ref, atol=tol, rtol=0)
        assert np.allclose(np.array(ca.DM(fs.f0 + fs.fl * lam)).ravel(), f_ref, atol=tol, rtol=0)


@pytest.mark.parametrize("eps,K1", [(0.0, 0.0), (0.0, 0.7), (0.04659, 0.0), (0.04659, 0.7)])
def test_loads_match_tm84281_closed_forms(eps, K1):
    rng = np.random.default_rng(4)
    tol = 1e-12 if eps == 0 else 5e-5
    for _ in range(40):
        mu, lam, pb, qb = rng.uniform(0, 0.4), rng.uniform(-0.08, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)
        th0, A1, B1, tw = rng.uniform(0.1, 0.5), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), -0.3142
        a0, a1, b1, delta = rng.uniform(0.02, 0.08), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.01
        rd = _rd(eps, 8.19, K1, twist=tw)
        ld = rotor.loads(rotor.Kinematics(mu, 0.0, 0.0, pb, qb), th0, A1, B1, [a0, a1, b1], lam, delta, rd, RHO)
        kt, R = rd.k_t(RHO), rd.radius
        T, H, Y, Q, Mbr, Lbr = TM.loads(mu, lam, pb, qb, th0, tw, A1, B1, a0, a1, b1, eps, K1, delta, 5.73)
        assert float(ld.thrust) / kt == pytest.approx(T, abs=tol)
        assert -float(ld.fx) / kt == pytest.approx(H, abs=tol)  # H_W positive downwind (aft)
        assert float(ld.fy) / kt == pytest.approx(Y, abs=tol)
        assert float(ld.torque) / (kt * R) == pytest.approx(Q, abs=tol)
        if eps > 0:
            e = eps * R
            assert -float(ld.pitch) / (kt * e) == pytest.approx(Mbr, abs=tol)
            assert -float(ld.roll) / (kt * e) == pytest.approx(Lbr, abs=tol)


def test_uh60_model_md_torque_lacks_twist_rate_term():
    """The one discrepancy found in uh60-model.md 2.6: Q lacks -theta_t mu pb / 8."""
    mu, pb, tw = 0.3, 0.02, -0.3142
    kin = rotor.Kinematics(mu, 0.0, 0.0, pb, 0.0)
    rd = _rd(twist=tw)
    q = float(rotor.loads(kin, 0.3, 0.0, 0.0, [0, 0, 0], -0.02, 0.01, rd, RHO).torque) / (rd.k_t(RHO) * rd.radius)
    args = (mu, -0.02, pb, 0.0, 0.3, tw, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.01, 5.73)
    q_doc = TM.loads(*args, corrected=False)[3]
    assert q - q_doc == pytest.approx(-tw * mu * pb / 8, rel=1e-9)


def test_azimuth_quadrature_is_exact():
    rng = np.random.default_rng(5)
    rd = main_rotor.data(P, RHO)
    for _ in range(5):
        kin = rotor.Kinematics(*rng.uniform(-0.3, 0.3, 2), rng.uniform(-0.05, 0.05), *rng.uniform(-0.03, 0.03, 2))
        u, a = rng.uniform(-0.2, 0.4, 3), rng.uniform(-0.1, 0.1, 3)
        l8 = rotor.loads(kin, *u, a, -0.03, 0.01, rd, RHO, n_az=8)
        l32 = rotor.loads(kin, *u, a, -0.03, 0.01, rd, RHO, n_az=32)
        assert np.allclose([float(v) for v in l8], [float(v) for v in l32], rtol=1e-12, atol=1e-9)
        f8 = rotor.flapping_system(kin, *u, rd, n_az=8)
        f32 = rotor.flapping_quadrature(kin, *u, rd, n_az=32)
        assert np.allclose(np.array(f8.K), np.array(f32.K), atol=1e-13)
        assert np.allclose(np.array(f8.f0), np.array(f32.f0), atol=1e-13)


def test_flapping_closed_form_is_the_quadrature():
    """rotor.flapping_system (the quadrature expanded once into polynomials) against
    rotor.flapping_quadrature, the sums it expands, at random motion, controls and rotor
    constants (pitch-flap coupling, hinge offset, spring, twist): equal to rounding, also as
    CasADi expressions of symbolic constants, and for another azimuth rule."""
    rng = np.random.default_rng(11)
    for n_az in (8, 12):
        for _ in range(20):
            kin = rotor.Kinematics(*rng.uniform(-0.4, 0.4, 2), 0.0, *rng.uniform(-0.05, 0.05, 2))
            u = rng.uniform(-0.3, 0.4, 3)
            rd = _rd(eps=rng.uniform(0, 0.1), gam=rng.uniform(4, 10), K1=rng.uniform(-0.5, 0.5),
                     p2=rng.uniform(1, 1.3), hs=rng.uniform(1, 1.1), wg=rng.uniform(0, 0.01), twist=rng.uniform(-0.4, 0))
            fc, fq = rotor.flapping_system(kin, *u, rd, n_az=n_az), rotor.flapping_quadrature(kin, *u, rd, n_az=n_az)
            for x, y in zip(fc, fq):
                x, y = np.array(ca.DM(ca.vertcat(*x) if isinstance(x, tuple) else x)), np.array(
                    ca.DM(ca.vertcat(*y) if isinstance(y, tuple) else y))
                assert np.allclose(x, y, rtol=1e-13, atol=1e-14)
    # symbolic constants: one CasADi function of both forms
    ks = [ca.SX.sym(n) for n in ("mux", "muy", "pb", "qb")]
    us = [ca.SX.sym(n) for n in ("th0", "A1", "B1")]
    rs = rotor.RotorData(*[ca.SX.sym(n) for n in rotor.RotorData._fields])
    kin = rotor.Kinematics(ks[0], ks[1], 0.0, ks[2], ks[3])

    def flat(fs):
        return ca.vertcat(ca.vec(fs.K), fs.f0, fs.fl, fs.t0, fs.tl, *fs.ta)
    f = ca.Function("f", [ca.vertcat(*ks, *us, *rs)], [flat(rotor.flapping_system(kin, *us, rs)),
                                                       flat(rotor.flapping_quadrature(kin, *us, rs))])
    for _ in range(20):
        v = np.concatenate([rng.uniform(-0.4, 0.4, 4), rng.uniform(-0.3, 0.4, 3), np.array(_rd(
            eps=0.05, gam=8.0, K1=0.3, p2=1.07, hs=1.05, wg=0.004, twist=-0.3)) * rng.uniform(0.5, 1.5, 15)])
        x, y = (np.array(r).ravel() for r in f(v))
        assert np.allclose(x, y, rtol=1e-13, atol=1e-14)


def test_rotor_is_rotation_equivariant():
    """Same physics for a hub moving sideways: rotating velocity, rates, cyclic rotates the results."""
    rd = main_rotor.data(P, RHO)
    g = 0.7  # rotate the in-plane frame by g
    c, s = math.cos(g), math.sin(g)

    def rot(x, y):  # components of a vector after rotating it by +g about z (down)
        return c * x - s * y, s * x + c * y

    mux, muy, pb, qb, th0, A1, B1 = 0.25, 0.05, 0.01, -0.02, 0.35, 0.02, 0.05
    lam = -0.02
    # cyclic and flapping rotate like vectors (B1, A1) ~ (x, y): pitch -A1 cos psi - B1 sin psi
    mux2, muy2 = rot(mux, muy)
    pb2, qb2 = rot(pb, qb)
    B12, A12 = rot(B1, A1)
    a = _solve(rotor.Kinematics(mux, muy, 0.0, pb, qb), th0, A1, B1, lam, rd)
    a2 = _solve(rotor.Kinematics(mux2, muy2, 0.0, pb2, qb2), th0, A12, B12, lam, rd)
    assert a2[0] == pytest.approx(a[0], abs=1e-13)
    # flapping: beta = -a1 cos - b1 sin, i.e. (-a1, -b1) ~ (x, y) with psi from aft: (a1, b1) rotates as (x, y)
    assert rot(-a[1], a[2])[0] == pytest.approx(-a2[1], abs=1e-13)
    assert rot(-a[1], a[2])[1] == pytest.approx(a2[2], abs=1e-13)
    l1 = rotor.loads(rotor.Kinematics(mux, muy, 0.0, pb, qb), th0, A1, B1, a, lam, 0.01, rd, RHO)
    l2 = rotor.loads(rotor.Kinematics(mux2, muy2, 0.0, pb2, qb2), th0, A12, B12, a2, lam, 0.01, rd, RHO)
    assert float(l2.thrust) == pytest.approx(float(l1.thrust), rel=1e-12)
    assert float(l2.torque) == pytest.approx(float(l1.torque), rel=1e-12)
    fx2, fy2 = rot(float(l1.fx), float(l1.fy))
    assert (float(l2.fx), float(l2.fy)) == pytest.approx((fx2, fy2), rel=1e-10, abs=1e-9)
    mx2, my2 = rot(float(l1.roll), float(l1.pitch))
    assert (float(l2.roll), float(l2.pitch)) == pytest.approx((mx2, my2), rel=1e-10, abs=1e-9)


# ----------------------------------------------------------------------- classical flapping limits
def test_classical_flapping_limits_hover():
    """eps = K1 = 0, P = 1, mu = 0: b1 = A1 - 16/g pb - qb, a1 = -B1 + pb - 16/g qb, a0 = g/8 (th0 + 4/5 tw + 4/3 lam)."""
    gam, th0, tw, lam, A1, B1, pb, qb = 8.0, 0.3, -0.2, -0.05, 0.03, -0.04, 0.004, -0.006
    a0, a1, b1 = _solve(rotor.Kinematics(0.0, 0.0, 0.0, pb, qb), th0, A1, B1, lam, _rd(gam=gam, twist=tw))
    assert a0 == pytest.approx(gam / 8 * (th0 + 0.8 * tw + 4 / 3 * lam), rel=1e-12)
    assert b1 == pytest.approx(A1 - 16 / gam * pb - qb, rel=1e-12)
    assert a1 == pytest.approx(-B1 + pb - 16 / gam * qb, rel=1e-12)


@pytest.mark.parametrize("mu", [0.1, 0.25, 0.4])
def test_classical_flapping_forward_flight(mu):
    """Textbook uniform-inflow results (eps = 0, P = 1): a0, blow-back a1 and coning-induced b1."""
    gam, th0, tw, lam, A1, B1 = 8.0, 0.3, -0.2, -0.03, 0.02, 0.05
    a0, a1, b1 = _solve(rotor.Kinematics(mu, 0.0, 0.0, 0.0, 0.0), th0, A1, B1, lam, _rd(gam=gam, twist=tw))
    assert a0 == pytest.approx(gam / 8 * (th0 * (1 + mu**2) + 0.8 * tw * (1 + 5 / 6 * mu**2) + 4 / 3 * lam - 4 / 3 * mu * B1), rel=1e-12)
    assert a1 == pytest.approx((8 / 3 * mu * th0 + 2 * mu * tw + 2 * mu * lam - (1 + 1.5 * mu**2) * B1) / (1 - mu**2 / 2), rel=1e-12)
    assert b1 == pytest.approx(A1 + 4 / 3 * mu * a0 / (1 + mu**2 / 2), rel=1e-12)


def _state(vb, om, u, P_=P):
    z = np.array(uh60.rotor_state(vb, om, u, P_, P_["rho"])).ravel()
    return dict(zip(uh60.Z_NAMES, z)), z


def test_blowback_and_coning_lateral_flapping_in_forward_flight():
    """Zero cyclic: the disk tilts aft (a1 > 0) increasingly with speed, and to the advancing side
    (right, b1 > 0) through coning, for the counter-clockwise UH-60 rotor."""
    a1_prev = 0.0
    for v_kt in (40, 80, 120):
        zd, _ = _state([v_kt * fr.KT, 0, 0], [0, 0, 0], [22 * DEG, 0, 0, 15 * DEG])
        assert zd["a1"] > a1_prev
        assert zd["b1"] > 0
        a1_prev = zd["a1"]


# ------------------------------------------------------------------------------------ inflow
def test_hover_inflow_is_momentum_theory():
    z = uh60.rotor_state([0, 0, 0], [0, 0, 0], [22 * DEG, -1 * DEG, 1.5 * DEG, 24 * DEG], P, RHO)
    d = uh60.diagnostics([0, 0, 0], [0, 0, 0], [22 * DEG, -1 * DEG, 1.5 * DEG, 24 * DEG], z, P, RHO)
    area = math.pi * P["mr_radius"] ** 2
    assert float(d["vi_fps"]) == pytest.approx(math.sqrt(float(d["thrust_lb"]) / (2 * RHO * area)), rel=1e-10)
    area_t = math.pi * P["tr_radius"] ** 2
    assert float(d["vi_tr_fps"]) == pytest.approx(math.sqrt(float(d["thrust_tr_lb"]) / (2 * RHO * area_t)), rel=1e-9)


@pytest.mark.parametrize("vc", [-20.0, 20.0])
def test_axial_flight_inflow_is_momentum_theory(vc):
    """Vertical climb (vc > 0) and descent: v_i = -vc/2 + sqrt(vc^2/4 + T/(2 rho A)) (shaft vertical)."""
    Pv = uh60.load_params({"mr_shaft_tilt_deg": 0.0})
    u = [22 * DEG, 0, 0, 24 * DEG]
    z = uh60.rotor_state([0, 0, -vc], [0, 0, 0], u, Pv, RHO)
    d = uh60.diagnostics([0, 0, -vc], [0, 0, 0], u, z, Pv, RHO)
    vh2 = float(d["thrust_lb"]) / (2 * RHO * math.pi * Pv["mr_radius"] ** 2)
    assert float(d["vi_fps"]) == pytest.approx(-vc / 2 + math.sqrt(vc**2 / 4 + vh2), rel=1e-10)


def test_inflow_converged_over_envelope():
    """Glauert's law residual after the unrolled Newton steps, hover to 160 kt, +-20 ft/s vertical."""
    vb, om, u = ca.SX.sym("vb", 3), ca.SX.sym("om", 3), ca.SX.sym("u", 4)
    out = []
    for mod, th, cyc, kw in ((main_rotor, u[0], (u[1], u[2]), {}),
                             (tail_rotor, u[3], (0.0, 0.0), {"fixed_coning": 1.0 - P["tr_coning_option"]})):
        kin = mod.kinematics([vb[i] for i in range(3)], [om[i] for i in range(3)], P)
        rd = mod.data(P, RHO)
        fs = rotor.flapping_system(kin, th, *cyc, rd)
        a_c, a_l = rotor.flapping_affine(fs, **kw)
        ct0, ct1 = rotor.thrust_coefficient_affine(fs, a_c, a_l, rd)
        lam = rotor.solve_inflow(ct0, ct1, kin, P["eps_inflow"])
        out.append(rotor.inflow_residual(lam, ct0 + ct1 * lam, kin, P["eps_inflow"]))
    f = ca.Function("res", [vb, om, u], [ca.vertcat(*out)])
    worst = 0.0
    for v_kt in (0.0, 1.0, 60.0, 160.0):
        for w in (-20.0, 0.0, 20.0):
            for th0 in (13.0, 22.0, 29.0):
                for tr in (-12.0, 10.0, 32.0):
                    r = f([v_kt * fr.KT, 0, w], [0.02, -0.02, 0.05], [th0 * DEG, -2 * DEG, 5 * DEG, tr * DEG])
                    worst = max(worst, float(np.max(np.abs(np.array(r)))))
    assert worst < 1e-10


# ------------------------------------------------------------------------------- whole model
def _wrench_functions(P_=P):
    vb, om, u, z = ca.SX.sym("vb", 3), ca.SX.sym("om", 3), ca.SX.sym("u", 4), ca.SX.sym("z", len(uh60.Z_NAMES))
    F, M = uh60.wrench(vb, om, u, z, P_, P_["rho"])
    zs = uh60.rotor_state(vb, om, u, P_, P_["rho"])
    return (ca.Function("w", [vb, om, u, z], [ca.vertcat(F, M)]), ca.Function("z", [vb, om, u], [zs]),
            (vb, om, u, z, ca.vertcat(F, M), zs))


WF, ZF, SYMS = _wrench_functions()


def test_wrench_is_affine_in_u_at_fixed_z():
    vb, om, u, z, W, _ = SYMS
    for i in range(6):
        assert ca.hessian(W[i], u)[0].nnz() == 0  # structurally zero: exactly affine
    rng = np.random.default_rng(6)
    for _ in range(10):
        v = rng.normal(size=3) * rng.choice([0.0, 30.0, 200.0])
        o = rng.normal(size=3) * 0.2
        zz = np.array(ZF(v, o, np.radians(rng.uniform([15, -5, -5, 0], [28, 5, 10, 30])))).ravel()
        u1, u2 = np.radians(rng.uniform(-10, 10, 4)), np.radians(rng.uniform(-10, 10, 4))
        lhs = np.array(WF(v, o, u1, zz) + WF(v, o, u2, zz)).ravel()
        rhs = np.array(WF(v, o, np.zeros(4), zz) + WF(v, o, u1 + u2, zz)).ravel()
        assert np.allclose(lhs, rhs, rtol=1e-11, atol=1e-7)


def test_rotor_state_is_self_consistent():
    """With z = rotor_state(u), the flapping solves the flap equations and Glauert holds with the
    wrench's own thrust: wrench(vb, om, u, rotor_state(...)) is the quasi-steady model."""
    vb, om, u = [120.0, 8.0, 6.0], [0.05, -0.03, 0.02], [21 * DEG, -1.5 * DEG, 4 * DEG, 16 * DEG]
    zd, z = _state(vb, om, u)
    kin = main_rotor.kinematics(vb, om, P)
    rd = main_rotor.data(P, RHO)
    fs = rotor.flapping_system(kin, *u[:3], rd)
    a = np.array([zd["a0"], zd["a1"], zd["b1"]])
    assert np.allclose(np.array(ca.DM(fs.K)) @ a, np.array(ca.DM(fs.f0 + fs.fl * zd["lambda"])).ravel(), atol=1e-14)
    d = uh60.diagnostics(vb, om, u, z, P, RHO)
    ct = float(d["CT"])
    mu2 = float(kin.mux) ** 2 + float(kin.muy) ** 2
    assert float(d["lambda_i"]) == pytest.approx(ct / (2 * math.sqrt(mu2 + zd["lambda"] ** 2)), rel=1e-10)
    assert zd["delta"] == pytest.approx(P["mr_delta0"] + P["mr_delta2"] * (6 * ct / (P["mr_lift_slope"] * rd.sigma)) ** 2)


def test_gradients_finite_at_exact_hover_and_sideways_flow():
    vb, om, u, z, W, zs = SYMS
    X = ca.vertcat(vb, om, u)
    Wq = ca.substitute(W, z, zs)
    J = ca.Function("J", [X], [ca.jacobian(Wq, X), ca.jacobian(zs, X)])
    for x in ([0, 0, 0, 0, 0, 0], [0, 50, 0, 0, 0, 0], [0, 0, -20, 0, 0, 0], [-30, 0, 0, 0, 0, 0]):
        for jac in J(np.concatenate([x, np.radians([22, -1, 1.5, 24])])):
            assert np.all(np.isfinite(np.array(jac)))


def test_flapping_slice_and_names():
    _, z = _state([100.0, 0, 0], [0, 0, 0], [20 * DEG, -1 * DEG, 4 * DEG, 17 * DEG])
    assert uh60.Z_NAMES[uh60.A_SLICE] == ["a0", "a1", "b1", "a1TR", "b1TR"]
    assert np.array_equal(np.array(uh60.flapping(ca.DM(z))).ravel(), z[:5])


def test_symbolic_parameters_and_mx_inputs():
    vb, om, u = [40.0, 3.0, 2.0], [0.1, -0.05, 0.02], [20 * DEG, -1 * DEG, 2 * DEG, 15 * DEG]
    ref = np.array(WF(vb, om, u, ZF(vb, om, u))).ravel()
    Ps = {k: ca.SX.sym(k) for k in P}
    zs = uh60.rotor_state(vb, om, u, Ps, Ps["rho"])
    F, M = uh60.wrench(vb, om, u, zs, Ps, Ps["rho"])
    f = ca.Function("f", [ca.vertcat(*Ps.values())], [ca.vertcat(F, M)])
    assert np.allclose(np.array(f(list(P.values()))).ravel(), ref, rtol=1e-10, atol=1e-8)
    vm, om_m, um = ca.MX.sym("vb", 3), ca.MX.sym("om", 3), ca.MX.sym("u", 4)
    zm = uh60.rotor_state(vm, om_m, um, P, RHO)
    Fm, Mm = uh60.wrench(vm, om_m, um, zm, P, RHO)
    fm = ca.Function("fm", [vm, om_m, um], [ca.vertcat(Fm, Mm)])
    assert np.allclose(np.array(fm(vb, om, u)).ravel(), ref, rtol=1e-10, atol=1e-8)


def test_tail_rotor_cant_gives_upward_force_and_right_thrust():
    u = [22 * DEG, 0, 0, 24 * DEG]
    _, z = _state([0, 0, 0], [0, 0, 0], u)
    d = uh60.diagnostics([0, 0, 0], [0, 0, 0], u, z, P, RHO)
    fy, fz = float(d["tr_Y_lb"]), float(d["tr_Z_lb"])
    assert fy > 0 and fz < 0
    assert -fz / fy == pytest.approx(math.tan(20 * DEG), rel=0.02)  # thrust along (0, cos G, -sin G)
    # main-rotor torque reaction yaws the nose right; the tail rotor yaws it left
    assert float(d["mr_N_ftlb"]) > 0 > float(d["tr_N_ftlb"])


def test_tail_rotor_coning_options():
    """Option P keeps the precone; option C cones and, through delta-3, loses thrust at equal pitch."""
    u = [22 * DEG, 0, 0, 24 * DEG]
    zp, _ = _state([0, 0, 0], [0, 0, 0], u)
    PC = uh60.load_params({"tr_coning_option": 1.0})
    zc, z_c = _state([0, 0, 0], [0, 0, 0], u, PC)
    assert zp["a0TR"] == 0.0 and zc["a0TR"] > 0.5 * DEG
    tc = float(uh60.diagnostics([0, 0, 0], [0, 0, 0], u, z_c, PC, RHO)["thrust_tr_lb"])
    _, z_p = _state([0, 0, 0], [0, 0, 0], u)
    tp = float(uh60.diagnostics([0, 0, 0], [0, 0, 0], u, z_p, P, RHO)["thrust_tr_lb"])
    assert tc < tp


# ----------------------------------------------------------------------------- fuselage, tail
def test_fuselage_regression_branches_join():
    """The transcribed branches join to the printed digits at |psi| = 10, 20, 25 deg, except the
    yawing moment at psi = -20 deg: it jumps by twice the inner branch's constant -1.83172 ft^3,
    which is not odd in psi (uh60-model.md 4.2 reports continuity, checked there for psi > 0)."""
    for b in (P["fus_l_lo_deg"], P["fus_l_mid_deg"], P["fus_N_lo_deg"]):
        for sgn in (1, -1):
            inner = np.array([float(c) for c in fuselage.coefficients(0.05, sgn * (b - 1e-7) * DEG, P)])
            outer = np.array([float(c) for c in fuselage.coefficients(0.05, sgn * (b + 1e-7) * DEG, P)])
            jump = outer - inner
            if sgn < 0 and b == P["fus_N_lo_deg"]:
                assert jump[5] == pytest.approx(-2 * P["fus_N_lo_0"], abs=0.02)
                jump[5] = 0.0
            assert np.allclose(jump, 0.0, atol=0.02)  # ft^2, ft^3


# rel: the tolerance of each case. GenHel's tables are quoted to two or three figures
# (uh60-model.md 4.4), and TM-85890's regressions are a fit to other data: the fit meets the
# tables within 3 % (measured 0.0-2.9 %) except the side force at 10 deg, 11 % high
# (25.5 against 23 ft^2; the regression's side-force slope is TM-85890's, kept).
@pytest.mark.parametrize("alpha,psi,index,genhel,rel", [
    (0.0, 10.0, 2, 23.0, 0.12),     # Y/q at psi = 10 deg (GenHel table 23 ft^2)
    (0.0, 10.0, 5, 180.0, 0.03),    # N/q at 10 deg
    (0.0, 90.0, 5, -420.0, 0.03),   # N/q at 90 deg
    (0.0, 20.0, 3, -75.0, 0.03),    # l/q at 20 deg
    (10.0, 0.0, 1, 20.0, 0.03),     # L/q at alpha = 10 deg
    (90.0, 0.0, 0, 150.0, 0.03),    # D/q at alpha = 90 deg
    (-90.0, 0.0, 0, 150.0, 0.03),
    (-10.0, 0.0, 4, -380.0, 0.03),  # M/q at alpha = -10 deg
])
def test_fuselage_regressions_near_genhel_tables(alpha, psi, index, genhel, rel):
    """TM-85890 regressions vs GenHel's fuselage tables (values quoted in uh60-model.md 4.4)."""
    val = float(fuselage.coefficients(alpha * DEG, psi * DEG, P)[index])
    assert val == pytest.approx(genhel, rel=rel)


def test_surface_coefficients_appendix_e():
    A, clmax = P["hs_aspect"], P["hs_cl_max"]
    a_s = 2 * math.pi / (1 + 2 / A)
    for al in (0.01, 0.1, -0.1):
        cl, cd = empennage.surface_coefficients(al, 0.0, A, 0.0, clmax, P)
        assert float(cl) == pytest.approx(a_s * al)
        assert float(cd) == pytest.approx(0.009 + 0.11 * al**2 + (a_s * al) ** 2 / (0.8 * math.pi * A))
    cl_s, _ = empennage.surface_coefficients(clmax / a_s, 0.0, A, 0.0, clmax, P)
    assert float(cl_s) == pytest.approx(clmax, rel=1e-9)
    cl90, cd90 = empennage.surface_coefficients(math.pi / 2, 0.0, A, 0.0, clmax, P)
    assert float(cl90) == pytest.approx(0.0, abs=1e-12)
    assert float(cd90) == pytest.approx(-0.1254 + 0.9415 * math.pi / 2 + 0.977525)
    for al in (0.3, 1.0, 2.0, 3.0):  # odd in alpha
        assert float(empennage.surface_coefficients(-al, 0.0, A, 0.0, clmax, P)[0]) == pytest.approx(
            -float(empennage.surface_coefficients(al, 0.0, A, 0.0, clmax, P)[0]))



#: GenHel's UH-60 stabilator tables as printed in J-GenHel H60_constants.jl (ALTAIL, CLTAIL[1,:],
#: CDTAIL[1,:]), typed here from that file to check the transcription in uh60.yaml
_GH_ALPHA = [-90, -80, -70, -60, -50, -40, -30, -25, -20, -15, -10, -5, 0, 5, 10, 15, 20, 25, 30, 40, 50, 60, 70, 80, 90]
_GH_CL = [0, -0.294, -0.558, -0.745, -0.847, -0.847, -0.970, -1.030, -1.030, -0.930, -0.710, -0.356, 0,
          0.356, 0.71, 0.93, 1.03, 1.03, 0.97, 0.847, 0.847, 0.745, 0.558, 0.294, 0]
_GH_CD = [1.2, 1.161, 1.05, 0.888, 0.702, 0.531, 0.43, 0.37, 0.36, 0.19, 0.04, 0.022, 0.01, 0.022, 0.04, 0.19,
          0.36, 0.37, 0.43, 0.531, 0.702, 0.888, 1.05, 1.161, 1.2]


def test_stabilator_tables_are_genhels_interpolated_linearly():
    """hs_surface_tables = 1: the stabilator's coefficients are GenHel's tables, linear between the
    nodes and held beyond +-90 deg (GenHel's table_lookup). Reference: numpy.interp, which holds the
    end values too, on the tables typed from H60_constants.jl."""
    assert list(empennage.TABLE_ALPHA_DEG) == _GH_ALPHA
    rng = np.random.default_rng(3)
    for a in [*_GH_ALPHA, *rng.uniform(-90, 90, 40), -135.0, 170.0, -179.0]:
        cl, cd = empennage.table_coefficients(a * DEG, P, "hs")
        assert float(cl) == pytest.approx(np.interp(a, _GH_ALPHA, _GH_CL), abs=1e-12), a
        assert float(cd) == pytest.approx(np.interp(a, _GH_ALPHA, _GH_CD), abs=1e-12), a


def test_stabilator_loads_with_genhels_tables():
    """The stabilator's force with hs_surface_tables = 1 against a numpy evaluation of the same
    resolution (lift normal to the local wind, drag along it, eta q S) with the coefficients
    from numpy.interp of GenHel's tables, in and out of the rotor wake; the fin is unchanged."""
    Pt = uh60.load_params({"hs_surface_tables": 1.0})
    r = np.array(fr.arm(P, "hs"), float)
    rng = np.random.default_rng(8)
    for k in range(8):
        vb = rng.normal([60.0, 0.0, 5.0], [40.0, 10.0, 15.0])
        om = rng.normal(0, 0.1, 3)
        i_hs, vi, mux = rng.uniform(-8, 39) * DEG, rng.uniform(5, 35), (0.0, 0.08)[k % 2]
        F, M, info = empennage.stabilator_loads(vb, om, vi, i_hs, mux, -0.04, Pt, RHO)
        wf = float(empennage.wake_factor(*empennage._hub_offsets(P, "hs"), mux, -0.04, P))
        u, v, w = vb + np.cross(om, r) - [0.0, 0.0, P["hs_k_mr"] * wf * vi]
        aw = math.atan2(w, u)
        al = math.atan2(math.sin(aw + i_hs), math.cos(aw + i_hs))
        be = math.atan2(v, math.sqrt(u * u + w * w + P["eps_speed"] ** 2))  # the regularized sideslip
        cl, cd = np.interp(al / DEG, _GH_ALPHA, _GH_CL), np.interp(al / DEG, _GH_ALPHA, _GH_CD)
        f = 0.5 * RHO * (u * u + v * v + w * w) * P["hs_area"] * P["hs_eta"]
        ref = [f * (-cd * math.cos(be) * math.cos(aw) + cl * math.sin(aw)), -f * cd * math.sin(be),
               f * (-cl * math.cos(aw) - cd * math.cos(be) * math.sin(aw))]
        np.testing.assert_allclose(np.array([float(x) for x in F]), ref, rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(np.array([float(x) for x in M]), np.cross(r, ref), rtol=0, atol=1e-9 * np.abs(r).max() * np.abs(ref).max())
        Ff, _, _ = empennage.fin_loads(vb, om, vi, 0.0, mux, -0.04, Pt, RHO)
        Ff0, _, _ = empennage.fin_loads(vb, om, vi, 0.0, mux, -0.04, P, RHO)
        assert [float(x) for x in Ff] == [float(x) for x in Ff0]
    # it is another model, not a relabelling: at 20 deg of angle of attack App. E is past its stall
    cl_e, _ = empennage.surface_coefficients(-20 * DEG, 0.0, P["hs_aspect"], 0.0, P["hs_cl_max"], P)
    cl_t, _ = empennage.table_coefficients(-20 * DEG, Pt, "hs")
    assert float(cl_t) == -1.03 and -0.9 < float(cl_e) < -0.7

def test_fin_restores_sideslip_and_tail_rotor_wash_pushes_fin_right():
    """Sideslip to the right (v > 0) gives a fin force to the left; in hover the tail-rotor wake
    (blowing left through the fin) gives a fin force to the left too."""
    F, _, _ = empennage.fin_loads([150.0, 15.0, 0.0], [0, 0, 0], 0.0, 0.0, 0.0, -0.02, P, RHO)
    assert float(F[1]) < 0
    # the wash term is optional (vf_k_tr, default 0: not part of the paper's model)
    Pw = dict(P, vf_k_tr=1.0)
    F0, _, _ = empennage.fin_loads([0.0, 0.0, 0.0], [0, 0, 0], 0.0, 50.0, 0.0, -0.05, Pw, RHO)
    assert float(F0[1]) < 0
    F1, _, _ = empennage.fin_loads([0.0, 0.0, 0.0], [0, 0, 0], 0.0, 50.0, 0.0, -0.05, P, RHO)
    assert abs(float(F1[1])) < 1e-9


def test_stabilator_wake_factor():
    lhs, hhs = (P["hs_sta_in"] - P["mr_hub_sta_in"]) / 12, (P["mr_hub_wl_in"] - P["hs_wl_in"]) / 12
    assert float(empennage.wake_factor(lhs, hhs, 0.0, -0.054, P)) == 0.0     # hover: outside the wake
    assert float(empennage.wake_factor(lhs, hhs, 0.05, -0.04, P)) == 1.0     # 20 kt: inside
    assert float(empennage.wake_factor(lhs, hhs, 0.25, -0.02, P)) == 1.0     # 100 kt: downwash persists
    Pc = uh60.load_params({"wake_far_field": 0.0})
    assert float(empennage.wake_factor(lhs, hhs, 0.25, -0.02, Pc)) == 0.0    # column blown past


# ------------------------------------------------------------------------------------ controls
def test_mixing_matrix_matches_uh60_model_md():
    L, b = uh60.mixing(P)
    ref = np.array([[0.02792, 0, 0, 0], [-0.004467, 0, 0.02792, 0], [0.008100, -0.04939, 0, 0.02838],
                    [0.02234, 0, 0, -0.07734]])
    assert np.allclose(L, ref, atol=6e-6)
    assert np.allclose(b, [0.2286, 0, 0, 0.1743])
    # full collective travel spans the paper's theta0 limits 13..29 deg
    assert math.degrees(b[0]) == pytest.approx(13.1, abs=0.05)
    assert math.degrees(b[0] + 10 * L[0, 0]) == pytest.approx(29.1, abs=0.05)


def test_stick_blade_round_trip_with_pba_and_rates():
    d = np.array([5.7, 0.13, 0.23, -1.28])
    for pba, p, q in ((0.0, 0.0, 0.0), (0.68, 0.1, -0.2)):
        u = uh60.stick_to_blade(d, P, pba_in=pba, p=p, q=q)
        assert np.allclose(uh60.blade_to_stick(u, P, pba_in=pba, p=p, q=q), d)
    # forward PBA input needs the same amount of aft stick for the same B1s
    u0 = uh60.stick_to_blade(d, P)
    d_pba = uh60.blade_to_stick(u0, P, pba_in=0.5)
    assert d_pba[1] - d[1] == pytest.approx(0.5)


def test_pba_and_stabilator_schedule_values():
    # hover, theta = 5 deg: command -0.375*5 - 4.9 = -6.775 % -> 0.6775 in forward (uh60-model.md 7.3)
    assert float(uh60.pba_steady(5 * DEG, 0.0, 0.0, P)) == pytest.approx(0.6775)
    # authority limit: theta = 20 deg, q = 57 deg/s would command -7.5 - 4.53 - 4.9 = -16.9 % -> -15 % = 1.5 in
    assert float(uh60.pba_steady(20 * DEG, 1.0, 0.0, P)) == pytest.approx(1.5)
    # pitch 20 deg nose down, 180 kt: 7.5 + 5.25 - 4.9 = 7.85 % -> 0.785 in aft
    assert float(uh60.pba_steady(-20 * DEG, 0.0, 180.0, P)) == pytest.approx(-0.785)
    # stabilator: 39 deg (position limit) below 30 kt; at 100 kt with 44 % collective
    # 42 - 50 (0.67 + 0.003286 (20 + 6)) - 0.1119 * 20 = 42 - 37.7718 - 2.238 = 1.9902 deg
    assert float(controls.stabilator_incidence(10.0, 5.0, 0.0, P)) / DEG == pytest.approx(39.0)
    assert float(controls.stabilator_incidence(100.0, 4.4, 0.0, P)) / DEG == pytest.approx(1.9902, abs=1e-9)


def test_control_limits_from_paper_table2():
    lo, hi = uh60.control_limits(P)
    assert np.allclose(np.degrees(lo), [13, -11, -17.7, -12])
    assert np.allclose(np.degrees(hi), [29, 11, 17.7, 32])


# ------------------------------------------------------------------- issue 17 options (docs/uh60.md 11)
NEW_OPTIONS = {"mr_tip_loss": 0.973, "mr_kappa": 1.15, "tr_tip_loss": 0.92, "tr_kappa": 1.15,
               "tr_coning_deg_per_lb": 0.001455, "tr_blockage": 0.9, "tail_wake_model": 1.0}


def _former_model(vb, om, u, P_, rho, wind=None):
    """The model as it was before the options: the component modules assembled directly."""
    loc = uh60._local(fr.components(vb), wind)
    u = fr.components(u, "u", 4)
    a, lam, delta, _ = main_rotor.state(loc["mr"], om, u, P_, rho)
    at, lam_t, delta_t, _ = tail_rotor.state(loc["tr"], om, u, P_, rho)
    i_hs = controls.stabilator_incidence(uh60._forward_airspeed_kt(loc["fus"]), controls.collective_stick(u[0], P_),
                                         om[1], P_)
    z = ca.vertcat(a[0], a[1], a[2], at[1], at[2], at[0], lam, lam_t, delta, delta_t, i_hs)
    F_mr, M_mr, _, kin = main_rotor.body_loads(loc["mr"], om, u, [a[0], a[1], a[2]], lam, delta, P_, rho)
    F_tr, M_tr, _, kin_t = tail_rotor.body_loads(loc["tr"], om, u, [at[0], at[1], at[2]], lam_t, delta_t, P_, rho)
    vi = (kin.muz - lam) * P_["mr_omega"] * P_["mr_radius"]
    vi_tr = (kin_t.muz - lam_t) * P_["tr_omega"] * P_["tr_radius"]
    parts = [(F_mr, M_mr), (F_tr, M_tr), fuselage.loads(loc["fus"], om, vi, P_, rho)[:2],
             empennage.stabilator_loads(loc["hs"], om, vi, i_hs, kin.mux, lam, P_, rho)[:2],
             empennage.fin_loads(loc["vf"], om, vi, vi_tr, kin.mux, lam, P_, rho)[:2]]
    F, M = [0.0] * 3, [0.0] * 3
    for Fp, Mp in parts:
        F, M = fr.add(F, Fp), fr.add(M, Mp)
    return z, ca.vertcat(*F, *M)


def _cases(n, seed):
    rng = np.random.default_rng(seed)
    for k in range(n):
        vb = rng.normal(size=3) * rng.choice([0.0, 5.0, 40.0, 150.0])
        om = rng.normal(size=3) * 0.1
        u = np.radians(rng.uniform([14, -5, -5, 0], [28, 5, 10, 30]))
        wind = None if k % 2 else [list(rng.normal(size=3) * 5) for _ in range(5)]
        yield vb, om, u, wind


def test_issue17_options_off_by_default_and_bit_for_bit():
    """The defaults are the former model to the last bit, with numeric and with symbolic parameters
    (the twin-lift system's compiled functions take them as symbols)."""
    for key, value in {"mr_tip_loss": 1.0, "mr_kappa": 1.0, "tr_tip_loss": 1.0, "tr_kappa": 1.0,
                       "tr_coning_deg_per_lb": 0.0, "tr_blockage": 1.0, "tail_wake_model": 0.0,
                       "mr_inflow_gradient": 0.0, "hs_surface_tables": 0.0, "mr_inflow_moments": 0.0}.items():
        assert P[key] == value, key
    for vb, om, u, wind in _cases(12, 21):
        z_ref, w_ref = _former_model(vb, om, u, P, RHO, wind)
        z = uh60.rotor_state(vb, om, u, P, RHO, wind)
        F, M = uh60.wrench(vb, om, u, z, P, RHO, wind)
        assert np.array_equal(np.array(ca.DM(z)), np.array(ca.DM(z_ref)))
        assert np.array_equal(np.array(ca.DM(ca.vertcat(F, M))), np.array(ca.DM(w_ref)))
    Ps = {k: ca.SX.sym(k) for k in P}
    vbs, oms, us, ws = ca.SX.sym("vb", 3), ca.SX.sym("om", 3), ca.SX.sym("u", 4), ca.SX.sym("w", 15)
    wind_s = [[ws[3 * i + j] for j in range(3)] for i in range(5)]
    args = [vbs, oms, us, ws, ca.vertcat(*Ps.values())]
    z = uh60.rotor_state(vbs, oms, us, Ps, Ps["rho"], wind_s)
    new = ca.Function("new", args, [z, ca.vertcat(*uh60.wrench(vbs, oms, us, z, Ps, Ps["rho"], wind_s))])
    old = ca.Function("old", args, list(_former_model(vbs, oms, us, Ps, Ps["rho"], wind_s)))
    pv = list(P.values())
    for vb, om, u, wind in _cases(12, 22):
        w = np.zeros(15) if wind is None else np.ravel(wind)
        for a, b in zip(new(vb, om, u, w, pv), old(vb, om, u, w, pv)):
            assert np.array_equal(np.array(a), np.array(b))


def test_inflow_gradient_solves_the_flap_equation_and_glauert_with_the_harmonic_inflow():
    """mr_inflow_gradient = 1 against an independent numpy blade element (64 azimuths, 40 radial
    points) with the induced inflow lambda_0 + x (lambda_1s sin psi + lambda_1c cos psi) written
    out, the harmonics from Glauert's tan(chi/2) form (chi = atan2(mu, |lambda|)): the rotor
    state's flapping zeroes the mean and first harmonics of the flap equation (with hub rates,
    so the gyroscopic terms are checked), its thrust satisfies Glauert's law with that inflow,
    and the main rotor's thrust and hub moments are those of the same blade element."""
    Pg = uh60.load_params({"mr_inflow_gradient": 1.0})
    rd = main_rotor.data(Pg, RHO)
    rng = np.random.default_rng(17)
    xg, wg = np.polynomial.legendre.leggauss(40)
    eps = rd.eps
    x, w = eps + (1 - eps) / 2 * (xg + 1), (1 - eps) / 2 * wg
    for _ in range(6):
        vb = [rng.uniform(20, 140) * fr.KT, rng.uniform(-15, 15), rng.uniform(-5, 5)]
        om = rng.normal(size=3) * 0.08
        u = np.radians(rng.uniform([14, -5, -5, 5], [26, 5, 10, 25]))
        z = np.array(ca.DM(uh60.rotor_state(vb, om, u, Pg, RHO))).ravel()
        a0, a1, b1, lam = z[0], z[1], z[2], z[6]
        kin = main_rotor.kinematics(vb, om, Pg)
        mu = math.hypot(kin.mux, kin.muy)
        lam0 = kin.muz - lam
        chi = math.atan2(mu, abs(lam))
        l1c, l1s = (15 * math.pi / 32) * lam0 * math.tan(chi / 2) * np.array([kin.mux, -kin.muy]) / mu
        assert l1c * kin.mux > 0  # more inflow at the rear in forward flight
        res = np.zeros(3)
        lift_mean = l_c = l_s = 0.0
        n_az = 64
        for k in range(n_az):
            psi = 2 * math.pi * k / n_az
            c, s = math.cos(psi), math.sin(psi)
            beta, bp, bpp = a0 - a1 * c - b1 * s, a1 * s - b1 * c, a1 * c + b1 * s
            ut = x + kin.mux * s + kin.muy * c
            up = (kin.muz - lam0 - x * (l1s * s + l1c * c) + x * (kin.pb * s + kin.qb * c) - (x - eps) * bp
                  - beta * (kin.mux * c - kin.muy * s))
            th = u[0] + rd.twist * x - u[1] * c - u[2] * s - rd.k1 * beta
            lift = th * ut * ut + up * ut
            r = (bpp + rd.p2 * beta - rd.lock / 2 * np.sum(w * (x - eps) * lift)
                 - 2 * rd.hs * (kin.pb * c - kin.qb * s) + rd.w_g)
            res += np.array([1.0, c, s]) * r / n_az
            lift_mean += np.sum(w * lift) / n_az
            l_c += np.sum(w * lift) * c / n_az
            l_s += np.sum(w * lift) * s / n_az
        assert np.abs(res).max() < 1e-10, res
        ct = rd.lift_slope * rd.sigma / 2 * lift_mean
        e2 = Pg["eps_inflow"] ** 2
        assert lam0 == pytest.approx(ct / (2 * math.sqrt(mu * mu + lam * lam + e2)), rel=1e-9)
        _, _, ld, _ = uh60._main_rotor_body_loads(vb, om, u, z[:3], lam, z[8], Pg, RHO)
        assert float(ld.thrust) == pytest.approx(ct * RHO * math.pi * rd.radius ** 2 * (rd.omega * rd.radius) ** 2,
                                                 rel=1e-9)
        kt, e = rd.k_t(RHO), eps * rd.radius
        assert float(ld.roll) == pytest.approx(-kt * e * l_s + rd.k_hub * b1, rel=1e-9)
        assert float(ld.pitch) == pytest.approx(-kt * e * l_c + rd.k_hub * a1, rel=1e-9)


def _direct_loads(kin, th0, A1, B1, a, lam, delta, rd, B, n_az=64, n_r=40):
    """Independent blade-element quadrature (numpy): lift terms on [eps, B], profile drag on [eps, 1]."""
    eps = rd.eps
    xg, wg = np.polynomial.legendre.leggauss(n_r)
    out = np.zeros(6)  # T, fx, fy, Q, roll, pitch
    for lo, hi, lift_on in ((eps, B, True), (B, 1.0, False)):
        x, w = lo + (hi - lo) / 2 * (xg + 1), (hi - lo) / 2 * wg
        for k in range(n_az):
            psi = 2 * math.pi * k / n_az
            c, s = math.cos(psi), math.sin(psi)
            beta, bp = a[0] - a[1] * c - a[2] * s, a[1] * s - a[2] * c
            ut = x + kin.mux * s + kin.muy * c
            up = lam + x * (kin.pb * s + kin.qb * c) - (x - eps) * bp - beta * (kin.mux * c - kin.muy * s)
            th = th0 + rd.twist * x - A1 * c - B1 * s - rd.k1 * beta
            lift = (th * ut * ut + up * ut) * lift_on
            f_t = (th * ut * up + up * up) * lift_on - delta / rd.lift_slope * ut * ut
            out += np.array([np.sum(w * lift), np.sum(w * (f_t * s + lift * beta * c)),
                             np.sum(w * (f_t * c - lift * beta * s)), -np.sum(w * x * f_t),
                             np.sum(w * lift) * s, np.sum(w * lift) * c]) / n_az
    kt, e = rd.k_t(RHO), eps * rd.radius
    return np.array([kt * out[0], kt * out[1], kt * out[2], kt * rd.radius * out[3],
                     -kt * e * out[4] + rd.k_hub * a[2], -kt * e * out[5] + rd.k_hub * a[1]])


@pytest.mark.parametrize("B", [1.0, 0.97, 0.9])
def test_tip_loss_loads_match_direct_integration(B):
    """uh60's tip loss (equivalent rotor of radius B R plus the outboard profile drag) against a direct
    quadrature with the lift cut at B R and the profile drag to the tip, main and tail rotor."""
    rng = np.random.default_rng(7)
    for rd, tw in ((main_rotor.data(P, RHO), P["mr_twist_deg"]), (tail_rotor.data(P, RHO), P["tr_twist_deg"])):
        for _ in range(4):
            kin = rotor.Kinematics(*rng.uniform(-0.3, 0.3, 2), rng.uniform(-0.05, 0.05), *rng.uniform(-0.03, 0.03, 2))
            th0, A1, B1 = rng.uniform(0.1, 0.4), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)
            a, lam, delta = rng.uniform(-0.06, 0.06, 3), rng.uniform(-0.08, 0.0), 0.011
            ld = uh60._rotor_loads(kin, th0, A1, B1, a, lam, delta, rd, RHO, B, tw)
            ref = _direct_loads(kin, th0, A1, B1, a, lam, delta, rd, B)
            got = np.array([float(v) for v in ld])
            assert np.allclose(got, ref, rtol=1e-9, atol=1e-6)


def test_tip_loss_flapping_solves_the_tip_lossed_flap_equation():
    """The state's flapping satisfies the harmonic balance of the flap equation with the aerodynamic
    moment integrated from the hinge to B R (direct quadrature), and Glauert's law with its thrust."""
    B = 0.95
    Pb = uh60.load_params({"mr_tip_loss": B})
    vb, om, u = [60.0, 8.0, 4.0], [0.05, -0.04, 0.02], np.radians([21.0, -1.5, 3.0, 18.0])
    zd, z = _state(vb, om, u, Pb)
    kin, rd = main_rotor.kinematics(vb, om, Pb), main_rotor.data(Pb, RHO)
    a, lam, eps = [zd["a0"], zd["a1"], zd["b1"]], zd["lambda"], rd.eps
    xg, wg = np.polynomial.legendre.leggauss(40)
    x, w = eps + (B - eps) / 2 * (xg + 1), (B - eps) / 2 * wg
    psi = np.linspace(0, 2 * math.pi, 64, endpoint=False)
    res = []
    for p in psi:
        c, s = math.cos(p), math.sin(p)
        beta, bp, bpp = a[0] - a[1] * c - a[2] * s, a[1] * s - a[2] * c, a[1] * c + a[2] * s
        ut = x + float(kin.mux) * s + float(kin.muy) * c
        up = (lam + x * (float(kin.pb) * s + float(kin.qb) * c) - (x - eps) * bp
              - beta * (float(kin.mux) * c - float(kin.muy) * s))
        th = u[0] + rd.twist * x - u[1] * c - u[2] * s
        res.append(bpp + rd.p2 * beta - rd.lock / 2 * np.sum(w * (x - eps) * (th * ut * ut + up * ut))
                   - 2 * rd.hs * (float(kin.pb) * c - float(kin.qb) * s) + rd.w_g)
    res = np.array(res)
    assert max(abs(res.mean()), abs(np.mean(res * np.cos(psi))), abs(np.mean(res * np.sin(psi)))) < 1e-13
    d = uh60.diagnostics(vb, om, u, z, Pb, RHO)
    mu2 = float(kin.mux) ** 2 + float(kin.muy) ** 2
    assert float(d["lambda_i"]) == pytest.approx(float(d["CT"]) / (2 * math.sqrt(mu2 + lam**2)), rel=1e-10)


def test_tip_loss_costs_thrust_at_fixed_pitch():
    u = np.radians([22.35, -1.13, 1.69, 22.86])
    T = {}
    for B in (1.0, 0.973):
        Pb = uh60.load_params({"mr_tip_loss": B})
        _, z = _state([0, 0, 0], [0, 0, 0], u, Pb)
        T[B] = float(uh60.diagnostics([0, 0, 0], [0, 0, 0], u, z, Pb, RHO)["thrust_lb"])
    # -18 deg of twist: the outer 2.7 % of the span carries little lift (research note: ~2.7 % at fixed inflow;
    # the inflow falls with the thrust, so the loss at fixed pitch is smaller)
    assert 0.96 < T[0.973] / T[1.0] < 0.99


@pytest.mark.parametrize("v", [0.0, 60.0, 150.0])
def test_kappa_scales_the_induced_velocity(v):
    u = np.radians([22.0, -1.0, 2.0, 22.0])
    for k in (1.0, 1.15, 1.3):
        Pk = uh60.load_params({"mr_kappa": k, "tr_kappa": k})
        _, z = _state([v, 0, 0], [0, 0, 0], u, Pk)
        d = uh60.diagnostics([v, 0, 0], [0, 0, 0], u, z, Pk, RHO)
        for ct, lam_i, muz, mu in ((d["CT"], d["lambda_i"], d["mu_z"], d["mu"]),):
            lam_ideal = float(lam_i) / k  # Glauert's law holds for lambda_i / kappa
            assert lam_ideal == pytest.approx(float(ct) / (2 * math.sqrt(float(mu) ** 2 + (float(muz) - lam_ideal) ** 2)),
                                              rel=1e-10)
        if v == 0.0:
            area = math.pi * Pk["mr_radius"] ** 2
            assert float(d["vi_fps"]) == pytest.approx(k * math.sqrt(float(d["thrust_lb"]) / (2 * RHO * area)), rel=1e-10)
            area_t = math.pi * Pk["tr_radius"] ** 2
            assert float(d["vi_tr_fps"]) == pytest.approx(k * math.sqrt(float(d["thrust_tr_lb"]) / (2 * RHO * area_t)),
                                                          rel=1e-9)


def test_kappa_in_the_power_only_adds_kappa_minus_one_times_T_vi():
    u = np.radians([22.0, -1.0, 2.0, 22.0])
    _, z0 = _state([0, 0, 0], [0, 0, 0], u)
    d0 = uh60.diagnostics([0, 0, 0], [0, 0, 0], u, z0, P, RHO)
    Pk = uh60.load_params({"mr_kappa": 1.15, "kappa_in_inflow": 0.0})
    _, zk = _state([0, 0, 0], [0, 0, 0], u, Pk)
    assert np.array_equal(zk, z0)  # inflow, flapping and thrust unchanged
    dk = uh60.diagnostics([0, 0, 0], [0, 0, 0], u, zk, Pk, RHO)
    dp = 0.15 * float(d0["thrust_lb"]) * float(d0["vi_fps"]) / fr.HP
    assert float(dk["power_hp_mr"]) - float(d0["power_hp_mr"]) == pytest.approx(dp, rel=1e-10)
    # the extra torque reacts on the airframe (nose right)
    assert float(dk["mr_N_ftlb"]) - float(d0["mr_N_ftlb"]) > 0


def test_hover_power_against_momentum_theory_and_the_figure_of_merit_range():
    """Hover at 16,400 lb, sea level: the main rotor's shaft power against modified momentum theory
    (Johnson, Helicopter Theory, 1980, 2.2 and 2.6; Leishman, Principles of Helicopter
    Aerodynamics, 2nd ed., 2006, ch. 2), P = kappa T sqrt(T/(2 rho A)) + rho A (Omega R)^3 sigma
    delta/8, with the constants written here from the sources (TM-85890 Table 1: R = 26.83 ft,
    Omega = 27.0 rad/s, 4 blades of 1.73 ft chord, a = 5.73 /rad; TM-84281 p. 20: delta = 0.009 +
    0.3 (6 C_T/(a sigma))^2), within 0.2 % with kappa 1 and 1.15 (the model's small-angle blade
    element with uniform inflow is that formula to the hinge offset's eps^4 in the profile
    term). The figure of merit T sqrt(T/(2 rho A))/P lies in the 0.7-0.8 that Leishman (2006,
    ch. 2) gives for modern rotors with kappa = 1 and falls below it with kappa = 1.15."""
    from twinlift.flight.trim_single import trim_single
    R, omega, blades, chord, a, rho = 26.83, 27.0, 4, 1.73, 5.73, 0.002377
    area, sigma = math.pi * R**2, blades * chord / (math.pi * R)
    for kappa in (1.0, 1.15):
        r = trim_single(0.0, uh60.load_params({"mr_kappa": kappa}))
        T = r.thrust_lb
        ct = T / (rho * area * (omega * R) ** 2)
        delta = 0.009 + 0.3 * (6 * ct / (a * sigma)) ** 2
        p_ideal = T * math.sqrt(T / (2 * rho * area))
        p_ref = kappa * p_ideal + rho * area * (omega * R) ** 3 * sigma * delta / 8
        assert r.power_hp_mr * fr.HP == pytest.approx(p_ref, rel=0.002)
        fm = p_ideal / (r.power_hp_mr * fr.HP)
        if kappa == 1.0:
            assert 0.70 < fm < 0.80
        else:
            assert fm < 0.70


def _wake(mux, lam, a1_deg, P_=P):
    return uh60._tail_wake(rotor.Kinematics(mux, 0.0, 0.0, 0.0, 0.0), lam, a1_deg * DEG, P_)


def test_tail_wake_tables_interpolate_genhel():
    """GenHel's k_zt, k_xt (uh60-model.md 5.6) at the grid, between it and clipped outside it."""
    lam = -0.04
    lmin = P["wake_lambda_min"]
    for chi, a1, kzt, kxt in ((40.0, 0.0, 1.98, 0.36), (40.0, 6.0, 2.06, 0.04), (40.0, -6.0, 1.86, 0.54),
                              (45.0, 0.0, (1.98 + 2.04) / 2, (0.36 + 0.60) / 2), (40.0, 3.0, (1.98 + 2.06) / 2, 0.2)):
        mux = math.tan((chi - a1) * DEG) * math.sqrt(lam**2 + lmin**2)
        w = _wake(mux, lam, a1)
        assert float(w["chi_deg"]) == pytest.approx(chi, abs=1e-9)
        assert float(w["kzt"]) == pytest.approx(kzt, abs=1e-9)
        assert float(w["kxt"]) == pytest.approx(kxt, abs=1e-9)
    assert float(_wake(0.0, -0.054, 0.0)["kzt"]) == pytest.approx(0.40)  # hover
    assert float(_wake(0.0, -0.054, -8.0)["kzt"]) == pytest.approx(-0.13)  # chi and a1 clipped
    assert float(_wake(-0.1, -0.03, 0.0)["kzt"]) == pytest.approx(0.40)  # rearward flight: chi clipped at 0


def test_tail_wake_model_sets_the_air_velocity_at_stabilator_and_fin():
    """tail_wake_model = 1: both surfaces feel (-k_xt v_i, 0, k_zt v_i) instead of the column's downwash."""
    Pw = uh60.load_params({"tail_wake_model": 1.0})
    vb, om, u = [50.0, 3.0, 2.0], [0.02, 0.03, -0.01], np.radians([20.0, -1.0, 3.0, 18.0])
    _, z = _state(vb, om, u, Pw)
    d = uh60.diagnostics(vb, om, u, z, Pw, RHO)
    vi, kzt, kxt = float(d["vi_fps"]), float(d["k_zt"]), float(d["k_xt"])
    assert 1.8 < kzt < 2.2 and kxt > 0
    zd = dict(zip(uh60.Z_NAMES, np.array(ca.DM(z)).ravel()))
    kin = main_rotor.kinematics(vb, om, Pw)
    # reference: the column-free surfaces (k = 0) with the air velocity applied to the c.g. velocity
    P0 = dict(Pw, hs_k_mr=0.0, vf_k_mr=0.0)
    shifted = fr.sub(vb, [-kxt * vi, 0.0, kzt * vi])
    F_hs, _, _ = empennage.stabilator_loads(shifted, om, vi, zd["i_HS"], kin.mux, zd["lambda"], P0, RHO)
    vi_tr = float(d["vi_tr_fps"])
    F_vf, _, _ = empennage.fin_loads(shifted, om, vi, vi_tr, kin.mux, zd["lambda"], P0, RHO)
    for axis, k in enumerate("XYZ"):
        assert float(d[f"hs_{k}_lb"]) == pytest.approx(float(F_hs[axis]), rel=1e-9, abs=1e-9)
        assert float(d[f"vf_{k}_lb"]) == pytest.approx(float(F_vf[axis]), rel=1e-9, abs=1e-9)


def test_tail_rotor_coning_grows_with_thrust():
    """tr_coning_deg_per_lb (option P): a0TR = precone + k T_TR exactly, and through delta-3 the
    thrust at a given collective falls."""
    u = [22 * DEG, 0, 0, 24 * DEG]
    k = 0.001455
    for pre in (0.0, 0.5):
        Pc = uh60.load_params({"tr_coning_deg_per_lb": k, "tr_precone_deg": pre})
        zc, z = _state([30.0, 0, 0], [0.01, 0, 0.02], u, Pc)
        d = uh60.diagnostics([30.0, 0, 0], [0.01, 0, 0.02], u, z, Pc, RHO)
        assert zc["a0TR"] / DEG == pytest.approx(pre + k * float(d["thrust_tr_lb"]), rel=1e-12)
    _, z0 = _state([30.0, 0, 0], [0.01, 0, 0.02], u)
    t0 = float(uh60.diagnostics([30.0, 0, 0], [0.01, 0, 0.02], u, z0, P, RHO)["thrust_tr_lb"])
    assert float(d["thrust_tr_lb"]) < t0
    # option C ignores it (quasi-steady coning)
    PC = uh60.load_params({"tr_coning_option": 1.0})
    PCk = uh60.load_params({"tr_coning_option": 1.0, "tr_coning_deg_per_lb": k})
    assert np.allclose(_state([30.0, 0, 0], [0, 0, 0], u, PC)[1], _state([30.0, 0, 0], [0, 0, 0], u, PCk)[1],
                       rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("v_kt,factor", [(0.0, 0.9), (15.0, 0.925), (30.0, 1.0), (80.0, 1.0)])
def test_fin_blockage_of_the_tail_rotor_thrust(v_kt, factor):
    Pb = uh60.load_params({"tr_blockage": 0.9})
    vb, u = [v_kt * fr.KT, 0.0, 0.0], [22 * DEG, 0, 0, 24 * DEG]
    _, z = _state(vb, [0, 0, 0], u, Pb)
    d = uh60.diagnostics(vb, [0, 0, 0], u, z, Pb, RHO)
    _, z0 = _state(vb, [0, 0, 0], u)
    d0 = uh60.diagnostics(vb, [0, 0, 0], u, z0, P, RHO)
    assert float(d["tr_blockage"]) == pytest.approx(factor, rel=1e-12)
    assert float(d["thrust_tr_lb"]) == pytest.approx(float(d0["thrust_tr_lb"]), rel=1e-14)  # rotor unchanged
    assert float(d["thrust_tr_net_lb"]) == pytest.approx(factor * float(d["thrust_tr_lb"]), rel=1e-12)
    assert float(d["power_hp_tr"]) == pytest.approx(float(d0["power_hp_tr"]), rel=1e-14)
    if factor < 1:
        assert float(d["tr_Y_lb"]) < float(d0["tr_Y_lb"])


def test_options_with_symbolic_parameters_and_in_a_trim():
    from twinlift.flight.trim_single import trim_single
    Po = uh60.load_params(NEW_OPTIONS)
    vb, om, u = [40.0, 3.0, 2.0], [0.1, -0.05, 0.02], [20 * DEG, -1 * DEG, 2 * DEG, 15 * DEG]
    z = uh60.rotor_state(vb, om, u, Po, RHO)
    ref = np.array(ca.DM(ca.vertcat(z, *uh60.wrench(vb, om, u, z, Po, RHO)))).ravel()
    Ps = {k: ca.SX.sym(k) for k in Po}
    zs = uh60.rotor_state(vb, om, u, Ps, Ps["rho"])
    f = ca.Function("f", [ca.vertcat(*Ps.values())], [ca.vertcat(zs, *uh60.wrench(vb, om, u, zs, Ps, Ps["rho"]))])
    assert np.allclose(np.array(f(list(Po.values()))).ravel(), ref, rtol=1e-10, atol=1e-8)
    for v in (0.0, 25.0, 100.0):
        r = trim_single(v, Po)
        assert r.residual_max < 1e-8


@pytest.mark.parametrize("ov", [{}, {"mr_kappa": 1.15}, {"mr_tip_loss": 0.95, "mr_kappa": 1.15, "mr_delta3_deg": 10.0}])
def test_dynamic_rotor_at_rest_is_the_quasi_steady_pitt_peters_steady_state(ov):
    """Two formulations of the same steady state: uh60.main_rotor_dynamics (Pitt-Peters and
    tip-path-plane states, the harmonics as states, the flapping solved row by row, the moment
    forcing from the flapping states) at the states of uh60.rotor_dynamic_state has every
    derivative zero and the rotor state and wrench of the quasi-steady rotor with the steady
    inflow gradient and the moment forcing (uh60.DYNAMIC_STEADY_OPTIONS: harmonics, flapping and
    the uniform row solved together; its wrench re-solves the harmonics from z), with tip loss,
    kappa and pitch-flap coupling. The moment forcing changes that steady state: the thrust-only
    one (mr_inflow_moments = 0) differs. (This found that the steady option scaled the harmonics
    by 1/B on the tip-loss rotor.)"""
    P = uh60.load_params(ov)
    Pg = uh60.dynamic_steady_params(P)
    assert Pg["mr_inflow_gradient"] == Pg["mr_inflow_moments"] == 1.0
    moved = 0.0
    for vb, om, u, wind in _cases(8, 31):
        r0 = uh60.rotor_dynamic_state(vb, om, u, P, RHO, wind)
        r_dot, z = uh60.main_rotor_dynamics(vb, om, u, r0, P, RHO, wind)
        zq = uh60.rotor_state(vb, om, u, Pg, RHO, wind)
        assert np.abs(np.array(ca.DM(r_dot))).max() < 1e-12
        np.testing.assert_allclose(np.array(ca.DM(z)).ravel(), np.array(ca.DM(zq)).ravel(), rtol=0, atol=1e-12)
        w = ca.vertcat(*uh60.wrench(vb, om, u, z, P, RHO, wind, harmonics=(r0[1], r0[2])))
        wq = ca.vertcat(*uh60.wrench(vb, om, u, zq, Pg, RHO, wind))
        np.testing.assert_allclose(np.array(ca.DM(w)).ravel(), np.array(ca.DM(wq)).ravel(), rtol=1e-10, atol=1e-7)
        zt = uh60.rotor_state(vb, om, u, {**Pg, "mr_inflow_moments": 0.0}, RHO, wind)
        moved = max(moved, float(np.abs(np.array(ca.DM(zt - zq))[1:3]).max()))
    assert moved > 1e-3  # rad of flapping


# ------------------------------------------- Pitt-Peters with its moment forcing (issue 30)
def test_moment_closed_form_is_the_quadrature():
    """rotor.moment_system (the lift's first moments expanded once into polynomials) against
    rotor.moment_quadrature, and that quadrature against a 32-azimuth rule (exact at 8)."""
    rng = np.random.default_rng(30)
    for _ in range(20):
        kin = rotor.Kinematics(*rng.uniform(-0.4, 0.4, 2), 0.0, *rng.uniform(-0.05, 0.05, 2))
        u = rng.uniform(-0.3, 0.4, 3)
        rd = _rd(eps=rng.uniform(0, 0.1), gam=rng.uniform(4, 10), K1=rng.uniform(-0.5, 0.5),
                 p2=rng.uniform(1, 1.3), hs=rng.uniform(1, 1.1), wg=rng.uniform(0, 0.01), twist=rng.uniform(-0.4, 0))
        flat = [np.array([float(v) for v in (*f.m0, *f.ml, *f.mr[0], *f.mr[1], *f.ma[0], *f.ma[1])])
                for f in (rotor.moment_system(kin, *u, rd), rotor.moment_quadrature(kin, *u, rd),
                          rotor.moment_quadrature(kin, *u, rd, n_az=32))]
        assert np.allclose(flat[0], flat[1], rtol=1e-13, atol=1e-14)
        assert np.allclose(flat[1], flat[2], rtol=1e-12, atol=1e-14)


def _blade_element(kin, u, a, nu, rd, B=1.0, n_az=64, n_r=40):
    """Independent numpy blade element with the induced inflow lambda_0 + x (lambda_1s sin psi +
    lambda_1c cos psi) written out: (flap-equation harmonics (mean, cos, sin) at the flapping a,
    C_T, C_L, C_M), the moments those of the lift about the hub centre (blade at x R (-cos psi,
    sin psi, 0) in shaft axes, lift along -z_H: moment x R dL (-sin psi, -cos psi)), lift on
    [eps, B]."""
    eps = rd.eps
    xg, wg = np.polynomial.legendre.leggauss(n_r)
    x, w = eps + (B - eps) / 2 * (xg + 1), (B - eps) / 2 * wg
    lam0, l1s, l1c = nu
    res = np.zeros(3)
    t = cl = cm = 0.0
    for k in range(n_az):
        psi = 2 * math.pi * k / n_az
        c, s = math.cos(psi), math.sin(psi)
        beta, bp, bpp = a[0] - a[1] * c - a[2] * s, a[1] * s - a[2] * c, a[1] * c + a[2] * s
        ut = x + kin.mux * s + kin.muy * c
        up = (kin.muz - lam0 - x * (l1s * s + l1c * c) + x * (kin.pb * s + kin.qb * c) - (x - eps) * bp
              - beta * (kin.mux * c - kin.muy * s))
        th = u[0] + rd.twist * x - u[1] * c - u[2] * s - rd.k1 * beta
        lift = th * ut * ut + up * ut
        r = (bpp + rd.p2 * beta - rd.lock / 2 * np.sum(w * (x - eps) * lift)
             - 2 * rd.hs * (kin.pb * c - kin.qb * s) + rd.w_g)
        res += np.array([1.0, c, s]) * r / n_az
        t += np.sum(w * lift) / n_az
        cl -= np.sum(w * x * lift) * s / n_az
        cm -= np.sum(w * x * lift) * c / n_az
    k_e = rd.lift_slope * rd.sigma / 2
    return res, k_e * t, k_e * cl, k_e * cm


def _quasi_steady_flapping(kin, u, nu, rd):
    """The flapping that zeroes _blade_element's flap harmonics (they are affine in a)."""
    r0 = _blade_element(kin, u, np.zeros(3), nu, rd)[0]
    J = np.column_stack([_blade_element(kin, u, e, nu, rd)[0] - r0 for e in np.eye(3)])
    return np.linalg.solve(J, -r0)


def _pitt_peters_wind_axes(kin, nu, forcing, omega):
    """dnu/dt of Pitt-Peters written in wind axes (Pitt & Peters, Vertica 5, 1981; Peters &
    HaQuang, JAHS 33(4), 1988; the form of J-GenHel's GenHel.jl): M dnu_w/dt / Omega + V L_w^-1
    nu_w = F_w, L_w = [[1/2, 0, -(15 pi/64) X], [0, 2 (1 + X^2), 0], [(15 pi/64) X, 0, 2 (1 - X^2)]],
    X = tan(chi/2), chi = atan2(mu, |lambda|), V = diag(V_T, V_m, V_m), the harmonics and the
    moment forcing turned by the sideslip beta_w = atan2(mu_y, mu_x) (psi_w = psi + beta_w), M =
    diag(128/(75 pi), 16/(45 pi), 16/(45 pi)), and turned back."""
    mu = math.hypot(kin.mux, kin.muy)
    bw = math.atan2(kin.muy, kin.mux) if mu > 0 else 0.0
    rot = np.array([[math.cos(bw), math.sin(bw)], [-math.sin(bw), math.cos(bw)]])
    lam0 = nu[0]
    lam = kin.muz - lam0
    v_t = math.hypot(mu, lam)
    lam_t = lam0 - kin.muz
    v_m = (mu * mu + lam_t * (lam_t + lam0)) / v_t
    X = math.tan(math.atan2(mu, abs(lam)) / 2)
    c = 15 * math.pi / 64
    Lw = np.array([[0.5, 0.0, -c * X], [0.0, 2 * (1 + X * X), 0.0], [c * X, 0.0, 2 * (1 - X * X)]])
    nu_w = np.r_[lam0, rot @ nu[1:]]
    f_w = np.r_[forcing[0], rot @ forcing[1:]]
    M = np.diag([128 / (75 * math.pi), 16 / (45 * math.pi), 16 / (45 * math.pi)])
    dw = omega * np.linalg.solve(M, f_w - np.diag([v_t, v_m, v_m]) @ np.linalg.solve(Lw, nu_w))
    return np.r_[dw[0], rot.T @ dw[1:]]


def test_pitt_peters_with_moment_forcing_against_an_independent_wind_axis_formulation():
    """uh60.main_rotor_dynamics against a second formulation written here: the numpy blade element
    for C_T, C_L, C_M (about the hub centre) and the quasi-steady flapping, Pitt-Peters in wind axes
    with the forcing (C_T, -C_L, -C_M) (_pitt_peters_wind_axes), and the tip-path-plane lag with
    tau_f = 2/(D Omega), D = (gamma/2) int_eps^1 x (x - eps)^2 dx, at random flight states,
    inflow and flapping states (hover to 150 ft/s, sideslip, hub rates). A sign error of a moment,
    a wrong L13/L31, M22, V_m or a rotation the wrong way fails it."""
    rd = main_rotor.data(P, RHO)
    eps = rd.eps
    xg, wg = np.polynomial.legendre.leggauss(20)
    D = rd.lock / 2 * np.sum((1 - eps) / 2 * wg * (eps + (1 - eps) / 2 * (xg + 1)) * ((1 - eps) / 2 * (xg + 1)) ** 2)
    tau_f = 2 / (D * rd.omega)
    rng = np.random.default_rng(300)
    for k in range(8):
        vb = [0.0, 0.0, 0.0] if k == 0 else list(rng.normal(size=3) * rng.choice([5.0, 40.0, 150.0]))
        om = [0.0, 0.0, 0.0] if k == 0 else list(rng.normal(size=3) * 0.08)
        u = np.radians(rng.uniform([14, -5, -5, 5], [26, 5, 10, 25]))
        r = np.r_[rng.uniform(0.03, 0.07), rng.uniform(-0.02, 0.02, 2), np.radians(rng.uniform(-4, 4, 2))]
        r_dot, z = uh60.main_rotor_dynamics(vb, om, u, list(r), P, RHO)
        r_dot = np.array(ca.DM(r_dot)).ravel()
        kin = rotor.Kinematics(*(float(v) for v in main_rotor.kinematics(vb, om, P)))
        a_qs = _quasi_steady_flapping(kin, u, r[:3], rd)
        # coning quasi-steady with the tip-path plane of the states: the mean row zero (affine in a0)
        m0, m1 = (_blade_element(kin, u, np.r_[c0, r[3:]], r[:3], rd)[0][0] for c0 in (0.0, 1.0))
        a = np.r_[-m0 / (m1 - m0), r[3:]]
        _, ct, cl, cm = _blade_element(kin, u, a, r[:3], rd)
        nu_dot = _pitt_peters_wind_axes(kin, r[:3], np.array([ct, -cl, -cm]), rd.omega)
        np.testing.assert_allclose(r_dot[:3], nu_dot, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(r_dot[3:], (a_qs[1:] - r[3:]) / tau_f, rtol=1e-9, atol=1e-9)
        assert float(np.array(ca.DM(z))[0, 0]) == pytest.approx(a[0], abs=1e-12)


@pytest.mark.parametrize("axis", ["roll", "pitch"])
def test_a_roll_or_pitch_moment_drives_the_inflow_harmonic_that_opposes_it(axis):
    """Hover, tip-path plane held level, no cyclic inflow: a longitudinal cyclic B1 > 0 lowers the
    pitch on the right (psi = 90 deg), so the disk loading rolls it right-wing-down (C_L > 0,
    numpy blade element); a lateral cyclic A1 > 0 raises the pitch at the nose (C_M > 0). The
    dynamic inflow answers with lambda_1s (lambda_1c) falling: more downwash on the left (at the
    nose), where the lift was raised. With the flapping held, the harmonic that balances the first-
    harmonic row (found from uh60.main_rotor_dynamics) gives, by the same blade element, an induced
    moment that opposes the first and is smaller than it, and it is momentum theory's first
    harmonic in hover, lambda_1 = -C/lambda_0 (L = diag(1/2, 2, 2), V_m = 2 lambda_0)."""
    rd = main_rotor.data(P, RHO)
    lam0 = 0.054
    i = 1 if axis == "roll" else 2
    u = np.radians([20.0, 2.0, 0.0, 15.0]) if axis == "pitch" else np.radians([20.0, 0.0, 2.0, 15.0])
    kin = rotor.Kinematics(0.0, 0.0, 0.0, 0.0, 0.0)
    r = [lam0, 0.0, 0.0, 0.0, 0.0]
    _, _, cl, cm = _blade_element(kin, u, np.zeros(3), [lam0, 0.0, 0.0], rd)
    c0, other = (cl, cm) if axis == "roll" else (cm, cl)
    assert c0 > 1e-5 and abs(other) < 1e-12 * abs(c0) + 1e-15
    d0 = float(np.array(ca.DM(uh60.main_rotor_dynamics([0, 0, 0], [0, 0, 0], u, r, P, RHO)[0]))[i, 0])
    assert d0 < 0
    r1 = list(r)
    r1[i] = 1e-3
    d1 = float(np.array(ca.DM(uh60.main_rotor_dynamics([0, 0, 0], [0, 0, 0], u, r1, P, RHO)[0]))[i, 0])
    lam1 = -d0 * 1e-3 / (d1 - d0)  # the row is affine in the harmonic with the flapping held
    assert lam1 < 0
    nu = [lam0, lam1, 0.0] if axis == "roll" else [lam0, 0.0, lam1]
    _, _, cl1, cm1 = _blade_element(kin, u, np.zeros(3), nu, rd)
    c1 = cl1 if axis == "roll" else cm1
    assert -c0 < c1 - c0 < 0  # opposes, does not reverse
    assert lam1 == pytest.approx(-c1 / lam0, rel=1e-9)


def test_steady_pitt_peters_with_moments_converges_over_the_envelope():
    """The quasi-steady rotor's steady state with the moment forcing (uh60._full_steady_inflow:
    uh60.N_PP_NEWTON Newton steps from the thrust-only state) is at rest in the dynamic rotor's
    equations over 0-160 kt, +-20 ft/s vertical speed, +-30 deg sideslip, collective 13-29 deg,
    cyclic +-5 deg and hub rates: to 1e-11 where the first harmonics' mass-flow parameter V_m =
    (mu^2 + lambda_t (lambda_t + lambda_0))/V_T is positive, to 1e-8 in the windmill-brake state
    (steep descent at low collective, the total inflow lambda_t up through the disk, V_m < 0: outside
    momentum theory), which the grid reaches at 20 ft/s of descent and 13 deg."""
    worst = {True: 0.0, False: 0.0}
    for v_kt in (0.0, 1.0, 10.0, 40.0, 80.0, 160.0):
        for w in (-20.0, 0.0, 20.0):
            for beta in (0.0, 30.0):
                for th0, cyc in ((13.0, -5.0), (21.0, 0.0), (29.0, 5.0)):
                    vb = [v_kt * fr.KT * math.cos(beta * DEG), v_kt * fr.KT * math.sin(beta * DEG), w]
                    om, u = [0.05, -0.05, 0.1], np.radians([th0, cyc, -cyc, 15.0])
                    r0 = np.array(ca.DM(uh60.rotor_dynamic_state(vb, om, u, P, RHO))).ravel()
                    r_dot = np.array(ca.DM(uh60.main_rotor_dynamics(vb, om, u, list(r0), P, RHO)[0])).ravel()
                    kin = main_rotor.kinematics(vb, om, P)
                    mu2, lam_t = float(kin.mux) ** 2 + float(kin.muy) ** 2, r0[0] - float(kin.muz)
                    normal = mu2 + lam_t * (lam_t + r0[0]) > 0
                    worst[normal] = max(worst[normal], np.abs(r_dot).max())
    assert worst[True] < 1e-11
    assert 0 < worst[False] < 1e-8


def test_inflow_moments_need_the_gradient():
    from twinlift.errors import ConfigError
    with pytest.raises(ConfigError, match="mr_inflow_moments: 1 needs mr_inflow_gradient: 1"):
        uh60.load_params({"mr_inflow_moments": 1.0})
    Pm = uh60.load_params({"mr_inflow_moments": 1.0, "mr_inflow_gradient": 1.0})
    assert Pm["mr_inflow_moments"] == 1.0


def test_the_moment_forced_wrench_is_affine_in_the_blade_angles_for_a_given_rotor_state():
    """Paper Eq. 38 with the moment forcing: the quasi-steady wrench recovers the harmonics from
    z alone (uh60._steady_harmonics_of), so for a given z it is affine in u (its Hessian in u is
    structurally zero) and the harmonics it uses are those of the steady state z came from."""
    Pm = uh60.dynamic_steady_params(P)
    vb, om, u = ca.SX.sym("vb", 3), ca.SX.sym("om", 3), ca.SX.sym("u", 4)
    z = ca.SX.sym("z", len(uh60.Z_NAMES))
    w = ca.vertcat(*uh60.wrench(vb, om, u, z, Pm, RHO))
    assert ca.jacobian(ca.jacobian(w, u), u).nnz() == 0
    for vbn, omn, un, _ in _cases(4, 33):
        a, lam, _, _, harm = uh60._main_rotor_steady(vbn, omn, un, Pm, RHO)
        kin = main_rotor.kinematics(vbn, omn, Pm)
        got = uh60._steady_harmonics_of(kin, [a[0], a[1], a[2]], lam, Pm, RHO)
        np.testing.assert_allclose([float(g) for g in got], [float(h) for h in harm], rtol=1e-9, atol=1e-13)
