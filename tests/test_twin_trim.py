"""The full twin-lift system at the paper's initial condition: Table 2, statics, the
paper's settle method, and Eq. 38's affine form through the whole system."""

import json
import math

import casadi as ca
import numpy as np
import pytest

from twinlift import model
from twinlift.model import geometry, params, system
from twinlift.model.structure import Plant, Structure
from twinlift.analysis import references
from twinlift.flight import settle, trim
from twinlift.cli import trim as trim_cli

RHO = 0.0023769
DEG = math.pi / 180

#: the paper's Table 2 (deg), from twinlift/data/references.yaml (source named there)
TABLE2 = {h: {k[:-4]: v for k, v in row.items()} for h, row in references.table2().items()}
#: the issue's tolerances (deg)
TOL = dict(phi=0.5, theta=0.5, theta0=1.0, B1s=1.0, A1s=1.0, theta0TR=2.0)


@pytest.fixture(scope="module")
def plant():
    """The paper's structure (twinlift.model.structure.Structure)."""
    return Structure()


@pytest.fixture(scope="module")
def P():
    return params.defaults()


@pytest.fixture(scope="module")
def trims(plant, P):
    return {h: trim.trim(plant, dict(P, h1=h, h2=h), RHO) for h in (0.0, 3.6)}


@pytest.mark.parametrize("h", [0.0, 3.6])
def test_table2_reproduced(trims, h):
    t = trims[h]
    for i in range(2):
        got = t.helicopter(i)
        for k, ref in TABLE2[h].items():
            assert abs(got[f"{k}_deg"] - ref) <= TOL[k], (h, i, k, got[f"{k}_deg"], ref)


@pytest.mark.parametrize("h", [0.0, 3.6])
def test_trim_statics_and_residual(trims, P, h):
    t = trims[h]
    # the paper's statics: T1 = T2 = 12,300 lb, T3 = T4 = 16,710 lb
    np.testing.assert_allclose(t.T, [12300, 12300, 16710, 16710], rtol=1e-3)
    # and exactly the statics of the hanging bar and load
    np.testing.assert_allclose(t.T, geometry.static_tensions(P), rtol=1e-10)
    assert t.residual < 1e-9        # every one of the 48 state derivatives
    assert t.residual_equations < 1e-9
    # Eq. 59 holds: cables c1, c2 vertical, load at the origin, headings zero
    pts = np.array(model.points(t.x, dict(P, h1=h, h2=h)))
    np.testing.assert_allclose(pts[:2, 0], pts[:2, 2], atol=1e-9)
    np.testing.assert_allclose(pts[:2, 1], pts[:2, 3], atol=1e-9)
    np.testing.assert_allclose(t.x[18:21], 0.0, atol=1e-12)
    assert t.x[5] == 0 and t.x[11] == 0
    # the two helicopters trim alike (the configuration is symmetric)
    np.testing.assert_allclose(t.u[:4], t.u[4:], atol=1e-9)


def test_elastic_trim_hangs_at_rest(P):
    t = trim.trim(Structure(Plant(cables="elastic")), P, RHO)
    assert t.residual < 1e-8
    geo = trim.loaded_lengths(P, "elastic")
    np.testing.assert_allclose(t.T, geometry.static_tensions(geo), rtol=1e-9)


def test_moving_the_attachment_point_moves_the_trim_like_the_paper(trims):
    """h = 0 -> 3.6 ft: the paper's roll rises, pitch and B1s fall, A1s falls (Table 2)."""
    a, b = trims[0.0].helicopter(0), trims[3.6].helicopter(0)
    assert b["phi_deg"] > a["phi_deg"] and TABLE2[3.6]["phi"] > TABLE2[0.0]["phi"]
    assert b["theta_deg"] < a["theta_deg"] and TABLE2[3.6]["theta"] < TABLE2[0.0]["theta"]
    assert b["B1s_deg"] < a["B1s_deg"] and TABLE2[3.6]["B1s"] < TABLE2[0.0]["B1s"]
    assert b["A1s_deg"] < a["A1s_deg"] and TABLE2[3.6]["A1s"] < TABLE2[0.0]["A1s"]


@pytest.mark.slow  # 22 s: a second formulation of the trim (time-marching settle); the fast tier checks the root-finder trim against Table 2
def test_settle_method_reaches_the_rootfinder_trim(plant, P, trims):
    """The paper's method for h = 3.6 ft (start from the h = 0 trim, let the closed loop
    come to rest) lands on the rootfinder's trim within 0.01 deg."""
    r = settle.settle(plant, P, RHO, trims[0.0], settle.settle_control_vector(), duration=1500.0)
    ref = trims[3.6]
    # it started away from the answer ...
    assert np.abs(np.degrees(trims[0.0].attitudes - ref.attitudes)).max() > 0.3
    # ... and came to rest on it
    assert r.max_du_deg < 1e-3
    diff = np.degrees(np.r_[r.attitudes - ref.attitudes, r.u - ref.u])
    assert np.abs(diff).max() < 0.01


def test_system_forces_affine_in_u_at_fixed_rotor_state(plant, P):
    """Eq. 38: for a fixed rotor state z, r(x, u) = r0 + S u exactly, at random states."""
    f = system.functions(plant)
    p = params.vector(P)
    rng = np.random.default_rng(11)
    x = ca.SX.sym("x", 48)
    u = ca.SX.sym("u", 8)
    z = ca.SX.sym("z", 2 * system.NZ)
    a = system.aero_vector()
    air = system.still_air()
    M, r0, S = f["affine"](x, z, p, a, RHO, air)
    r_u = r0 + ca.mtimes(S, u)
    w = f["wrench"](x, u, z, a, RHO, air)[0]
    # the wrenches of all four bodies: their second derivative in u vanishes structurally
    H = ca.jacobian(ca.jacobian(w, u), u)
    assert H.nnz() == 0
    base = trim.trim(plant, P, RHO)
    for _ in range(5):
        xs = base.x.copy()
        xs[24:] += rng.normal(size=24) * np.tile([10, 10, 5, 0.2, 0.2, 0.2], 4)
        xs[:24] += rng.normal(size=24) * np.tile([1, 1, 1, 0.05, 0.05, 0.3], 4)
        u1, u2 = base.u + rng.normal(size=8) * 0.05, base.u + rng.normal(size=8) * 0.05
        zs = np.array(f["rotor_state"](xs, base.u, a, RHO, air)).ravel()
        r_fn = ca.Function("r", [x, u, z], [r_u])
        acc = lambda uu: np.array(f["accel"](xs, uu, zs, p, a, RHO, air)[0]).ravel()  # noqa: E731
        Mn = np.array(f["affine"](xs, zs, p, a, RHO, air)[0])
        # superposition: r(u1) + r(u2) = r(0) + r(u1 + u2), through M x2' = r
        lhs = Mn @ (acc(u1) + acc(u2))
        rhs = Mn @ (acc(np.zeros(8)) + acc(u1 + u2))
        assert np.abs(lhs - rhs).max() < 1e-9 * max(1.0, np.abs(lhs).max())
        # and M x2' equals r0 + S u
        np.testing.assert_allclose(Mn @ acc(u1), np.array(r_fn(xs, u1, zs)).ravel(),
                                   rtol=1e-9, atol=1e-6)


def test_twinlift_trim_cli(capsys):
    assert trim_cli.main(["examples/paper_mission.yaml", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["helicopters"]) == 2
    for k in ("phi_deg", "theta_deg", "theta0_deg", "A1s_deg", "B1s_deg", "theta0TR_deg",
              "delta_c_in", "delta_e_in", "delta_a_in", "delta_p_in"):
        assert k in d["helicopters"][0]
    assert len(d["tensions_lb"]) == 4 and d["residual"] < 1e-9
    assert abs(d["helicopters"][0]["theta_deg"] - TABLE2[3.6]["theta"]) < 0.5
    assert trim_cli.main(["examples/paper_mission.yaml", "--set", "h1=0", "--set", "h2=0"]) == 0
    table = capsys.readouterr().out
    assert "paper T2" in table and "5.04" in table and "26.49" in table  # Table 2, h = 0 column
