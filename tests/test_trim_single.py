"""Tests of the single-helicopter trim (twinlift.flight.trim_single) and the twinlift-trim CLI.

References: NASA TM-85890 Table 4 (level-flight trim at 16,400 lb, as transcribed in
coasho/DecisionDRLTest aircraft/uh60/uh60.toml [targets]; converted here to TM senses, longitudinal
stick + aft) and the twin-lift paper's Table 2 (hover trims with the cable load).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from twinlift.analysis import references
from twinlift.aero import uh60
from twinlift.cli import trim as cli
from twinlift.flight.trim_single import EQUATIONS, TrimError, trim_single, trim_wrench

P = uh60.load_params()

# TM-85890 Table 4 and the paper's Table 2 (twinlift/data/references.yaml, sources there):
# Table 4: kt -> (delta_e + aft, delta_a, delta_c, delta_p) in, theta, phi deg
TABLE4 = {int(v): tuple(row.values()) for v, row in references.table4().items()}
# Table 2: h -> (phi, theta, theta0, B1s, A1s, theta0TR) deg
TABLE2 = {h: tuple(row.values()) for h, row in references.table2().items()}


@pytest.fixture(scope="module")
def sweep():
    return {v: trim_single(v, P) for v in TABLE4}


def test_hover_trim_matches_tm85890_table4(sweep):
    r = sweep[1]
    de, da, dc, dp, th, ph = TABLE4[1]
    assert r.residual_max < 1e-8
    assert r.theta_deg == pytest.approx(th, abs=0.5)
    assert r.phi_deg == pytest.approx(ph, abs=0.5)
    assert r.delta_c_in == pytest.approx(dc, abs=0.5)
    # the sticks: measured 0.19 (longitudinal), 0.01 (lateral), 0.05 in (pedal) from the
    # table; 0.3 in, half the collective's tolerance, catches any real change of the model
    for got, ref in ((r.delta_e_in, de), (r.delta_a_in, da), (r.delta_p_in, dp)):
        assert got == pytest.approx(ref, abs=0.3)
    # with the pitch bias actuator the longitudinal stick is closer to the table than without
    assert abs(r.delta_e_in - de) < abs(r.delta_e_in_nopba - de)


def test_steady_inflow_gradient_brings_lateral_stick_and_roll_to_table4():
    """Issue 17's lateral targets at 20-60 kt (stick within 0.5 in, roll within 0.5 deg of
    TM-85890 Table 4) with the model option mr_inflow_gradient = 1 (the steady Pitt-Peters
    first harmonic); without it the errors are 1.18 in and 0.82 deg (docs/uh60.md 11.1).
    Measured with it: 0.32, 0.01, 0.15 in and 0.28, 0.09 deg. The hover stays within the
    hover tolerances. Pitch is not improved by it (0.67 deg low at 20 kt): the next test."""
    Pg = uh60.load_params({"mr_inflow_gradient": 1.0})
    for v in (1, 20, 40, 60):
        r, r0 = trim_single(v, Pg), trim_single(v, P)
        de, da, dc, dp, th, ph = TABLE4[v]
        assert r.residual_max < 1e-8
        if v == 1:
            assert abs(r.theta_deg - th) < 0.5 and abs(r.phi_deg - ph) < 0.5 and abs(r.delta_c_in - dc) < 0.5
            assert abs(r.delta_a_in - da) < 0.3
            continue
        assert abs(r.delta_a_in - da) < 0.5 < abs(r0.delta_a_in - da), v
        assert abs(r.phi_deg - ph) < 0.5, v
        assert abs(r.delta_c_in - r0.delta_c_in) < 0.1 and abs(r.theta_deg - r0.theta_deg) < 0.2, v



def test_the_table4_option_set_meets_issue17s_targets():
    """The UH-60 options of examples/paper_mission_table4_model.yaml (the steady inflow gradient,
    GenHel's stabilator tables, downwash 2 v_i at the stabilator; docs/uh60.md 11.9) bring
    lateral stick within 0.5 in and roll and pitch within 0.5 deg of TM-85890 Table 4 at 20, 40
    and 60 kt, with the hover within its tolerances. Measured: lateral stick +0.31 / +0.00 /
    -0.16 in, roll -0.28 / -0.08 / 0 deg, pitch -0.42 / -0.23 / -0.18 deg. Each part is needed
    for the pitch at 20 kt: without the tables -0.53, with TM-85890's 1.8 -0.55, the defaults
    -0.67 deg; the gradient alone leaves the lateral stick 1.18 in off."""
    from pathlib import Path

    from twinlift import config
    example = Path(__file__).resolve().parents[1] / "examples" / "paper_mission_table4_model.yaml"
    options = dict(config.load(example).system.aero.uh60)
    assert set(options) == {"mr_inflow_gradient", "hs_surface_tables", "hs_k_mr"}
    Pt = uh60.load_params(options)
    for v in (1, 20, 40, 60):
        r = trim_single(v, Pt)
        de, da, dc, dp, th, ph = TABLE4[v]
        assert r.residual_max < 1e-8
        assert abs(r.theta_deg - th) < 0.5 and abs(r.phi_deg - ph) < 0.5, v
        assert abs(r.delta_a_in - da) < 0.5, v
        if v == 1:
            assert abs(r.delta_c_in - dc) < 0.5 and abs(r.delta_e_in - de) < 1.0 and abs(r.delta_p_in - dp) < 1.0
    for part in ("hs_surface_tables", "hs_k_mr"):
        without = {**options, part: float(P[part])}
        assert trim_single(20, uh60.load_params(without)).theta_deg - TABLE4[20][4] < -0.5, part

def test_sweep_collective_and_longitudinal_stick_follow_table4(sweep):
    for v, r in sweep.items():
        de, _, dc, _, th, _ = TABLE4[v]
        assert r.residual_max < 1e-8
        assert r.delta_c_in == pytest.approx(dc, abs=0.3), v
        assert r.delta_e_in == pytest.approx(de, abs=0.5), v
        assert r.theta_deg == pytest.approx(th, abs=1.0), v
    assert [sweep[v].mode for v in TABLE4] == ["bank"] * 3 + ["sideslip"] * 3
    assert all(sweep[v].phi_deg == 0.0 for v in (60, 100, 140))


def test_power_required_has_a_bucket(sweep):
    p70 = trim_single(70, P).power_hp_total
    assert p70 < sweep[1].power_hp_total
    assert p70 < sweep[140].power_hp_total
    assert sweep[40].power_hp_total < sweep[1].power_hp_total


def test_hover_trim_internals():
    """Hover: thrust ~ weight less the fuselage download, inflow by momentum theory."""
    r = trim_single(0.0, P)
    assert 16000 < r.thrust_lb < 16700
    area = math.pi * P["mr_radius"] ** 2
    assert r.vi_fps == pytest.approx(math.sqrt(r.thrust_lb / (2 * P["rho"] * area)), rel=1e-6)
    assert r.mu < 1e-12 and r.phi_deg < 0  # rolled left against the tail-rotor thrust


def test_sticks_with_and_without_pba_differ_by_the_pba_input(sweep):
    r = sweep[100]
    assert r.delta_e_in - r.delta_e_in_nopba == pytest.approx(r.pba_in, abs=1e-12)
    for k in ("delta_c_in", "delta_a_in", "delta_p_in"):
        assert getattr(r, k) == getattr(r, k + "_nopba")
    st = uh60.stick_to_blade([r.delta_c_in, r.delta_e_in, r.delta_a_in, r.delta_p_in], P, pba_in=r.pba_in)
    assert np.allclose(np.degrees(st), [r.theta0_deg, r.A1s_deg, r.B1s_deg, r.theta0TR_deg])


@pytest.mark.parametrize("h", [0.0, 3.6])
def test_hover_with_cable_force_is_near_paper_table2(h):
    r = trim_wrench(P, 0.0, force_ned=(0.0, 0.0, 12300.0), point_body=(0.0, 0.0, h))
    phi, th, th0, B1s, A1s, thTR = TABLE2[h]
    assert r.residual_max < 1e-8
    assert r.phi_deg == pytest.approx(phi, abs=0.3)
    assert r.A1s_deg == pytest.approx(A1s, abs=0.3)
    assert r.theta0_deg == pytest.approx(th0, abs=0.6)
    assert r.theta_deg == pytest.approx(th, abs=0.75)
    assert r.B1s_deg == pytest.approx(B1s, abs=1.0)
    assert r.theta0TR_deg == pytest.approx(thTR, abs=1.5)
    assert r.thrust_lb == pytest.approx(16400 + 12300, rel=0.02)


def test_cable_below_cg_trends_as_in_paper_table2():
    r0 = trim_wrench(P, 0.0, force_ned=(0.0, 0.0, 12300.0), point_body=(0.0, 0.0, 0.0))
    r1 = trim_wrench(P, 0.0, force_ned=(0.0, 0.0, 12300.0), point_body=(0.0, 0.0, 3.6))
    # paper: phi -2.11 -> -1.9, theta 5.04 -> 4.3, B1s 1.95 -> 1.22, A1s -1.76 -> -2.02
    assert abs(r1.phi_deg) < abs(r0.phi_deg)
    assert r1.theta_deg < r0.theta_deg
    assert r1.B1s_deg < r0.B1s_deg
    assert r1.A1s_deg < r0.A1s_deg


def test_sideslip_mode_has_wings_level_and_balances():
    r = trim_single(100, P, mode="sideslip")
    rb = trim_single(100, P, mode="bank")
    assert r.phi_deg == 0.0 and r.beta_deg != 0.0
    assert r.residual_max < 1e-8 and rb.residual_max < 1e-8
    # both are trims of the same aircraft: collective nearly the same
    assert r.theta0_deg == pytest.approx(rb.theta0_deg, abs=0.3)


def test_failed_trim_names_every_residual_and_limits():
    with pytest.raises(TrimError) as err:
        trim_single(1.0, uh60.load_params({"rho": 1e-9}))
    assert "\n" not in str(err.value) and "residual max-norm" in str(err.value)
    msg = err.value.report()  # the multi-line report the CLI prints
    for name in EQUATIONS:
        assert name in msg
    assert "theta0" in msg
    assert set(err.value.residuals) == set(EQUATIONS)


def test_trim_beyond_control_limits_is_an_error_unless_allowed():
    heavy = uh60.load_params({"weight": 1e6})
    with pytest.raises(TrimError, match="beyond the limits") as err:
        trim_single(1.0, heavy)
    assert any(s.startswith("theta0 ") for s in err.value.at_limits)
    r = trim_single(1.0, heavy, enforce_limits=False)
    assert r.residual_max < 1e-8 and r.theta0_deg > 29.0


# ---------------------------------------------------------------------------------------- CLI
def test_cli_json(capsys):
    assert cli.main(["--single", "--airspeed-kt", "100", "--json"]) == 0
    out = capsys.readouterr().out
    d = json.loads(out)
    for k in ("phi_deg", "theta_deg", "theta0_deg", "A1s_deg", "B1s_deg", "theta0TR_deg",
              "delta_c_in", "delta_e_in", "delta_a_in", "delta_p_in", "delta_e_in_nopba"):
        assert isinstance(d[k], float)
    assert out.count("\n") == 1  # one JSON object on one line


def test_cli_table_and_set(capsys):
    assert cli.main(["--single", "--airspeed-kt", "1", "--set", "weight=15000", "--set", "rho=0.0023"]) == 0
    out = capsys.readouterr().out
    assert "UH-60A trim at 1 kt" in out and "deg" in out and "in" in out and "hp" in out
    ref = trim_single(1.0, uh60.load_params({"weight": 15000.0, "rho": 0.0023}))
    assert f"{ref.theta0_deg:10.4f}" in out


@pytest.mark.parametrize("argv,fragment", [
    (["--single", "--airspeed-kt", "1", "--set", "rhoo=0.002"], "did you mean 'rho'"),
    (["--single", "--airspeed-kt", "1", "--set", "rho=abc"], "expected a number in slug/ft^3"),
    (["--single", "--airspeed-kt", "1", "--set", "rho"], "expected NAME=VALUE"),
    (["--single", "--airspeed-kt", "20", "--set", "hs_surface_tables=2"],
     "--set hs_surface_tables=2: expected 0 or 1 (a model option"),
    (["--single", "--airspeed-kt", "20", "--set", "tail_wake_model=0.5"], "expected 0 or 1"),
    (["--single"], "--airspeed-kt"),
    ([], "nothing to trim"),
])
def test_cli_usage_errors(capsys, argv, fragment):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_cli_trim_failure_exit_3(capsys):
    assert cli.main(["--single", "--airspeed-kt", "1", "--set", "rho=1e-9"]) == 3
    err = capsys.readouterr().err
    assert all(name in err for name in EQUATIONS)
    assert cli.main(["--single", "--airspeed-kt", "1", "--set", "weight=1e6"]) == 3
    assert "theta0 = " in capsys.readouterr().err
    assert cli.main(["--single", "--airspeed-kt", "1", "--set", "weight=1e6", "--ignore-limits", "--json"]) == 0
