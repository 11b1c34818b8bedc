"""The controller interface (issue 28, twinlift.control.interface) and the laws shipped
(twinlift.control.lqr), against independent checks: the paper's law written again through
the interface flies the paper's run; the LQR's gains solve the Riccati equation (scipy, a
second solver) and the compiled closed loop has the design's poles."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from conftest import EX, ROOT, max_series_diff

sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(EX))


@pytest.fixture(scope="module")
def lift_paper(lift):
    return lift.run()


def test_the_default_is_the_paper_law_in_the_step_it_always_was(lift):
    """kind paper (the default): no controller in the structure, whose name and key are
    those of the step before the interface (the compile cache's entry and the runs are the
    same: /work/baseline's hashes were compared by hand, docs/controllers.md)."""
    s = lift.structure
    assert s.controller is None and lift.config.mission.controller.kind == "paper"
    assert s.name() == "step_inelastic_paper_lagged_quasi_steady_paper"
    assert ";controller=" not in s.key() and s.key().endswith(";controller_rotor=quasi_steady;outputs=paper")


def test_the_papers_law_written_through_the_interface_flies_the_papers_run(lift, lift_paper):
    """tests/paper_law.py: Eqs. 57-58 written on the interface's named signals (D, f*, the
    SAS's u, the gains); compiled into the step with the plant, its 10-s lift is the
    paper's within 1e-9 in every column of the series."""
    import paper_law
    from twinlift.control.interface import Controller
    run = lift.run(controller=Controller(paper_law.build))
    assert run.complete and run.setup.structure.controller is not None
    assert max_series_diff(run.series, lift_paper.series) <= 1e-9


@pytest.mark.slow  # 8 s: a second custom formulation of the paper's law; the fast tier keeps the interface's byte-identical paper run
def test_a_custom_law_with_own_states_and_parameters_at_the_papers_numbers_is_the_paper(lift, lift_paper):
    """examples/custom_law.py with the numbers that make it the paper's (xbar: wn =
    0.25 rad/s and zeta = 1, K_P 0.0625 and K_D 0.5 of Table 3; ybar: 0.5 rad/s and 0.71, K_P
    0.25 and K_D 0.71; height: wn = 1, K_P 1 and K_D 1.42; its own integral state with K_I
    0.1 in place of the step's xi): the same
    run within 1e-9. Then other numbers: another run, and nothing compiled."""
    import custom_law
    from twinlift import compiled
    from twinlift.control.interface import Controller
    law = Controller(custom_law.build).with_parameters(xbar_wn_rad_s=0.25, xbar_zeta=1.0, ybar_wn_rad_s=0.5,
                                                       ybar_zeta=0.71, height_wn_rad_s=1.0, height_ki=0.1)
    assert law.layout()[1].names == ["height_integral"]
    run = lift.run(controller=law)
    assert max_series_diff(run.series, lift_paper.series) <= 1e-9
    misses = len(compiled.LOG.misses)
    other = lift.run(controller=law.with_parameters(height_wn_rad_s=0.7))
    assert len(compiled.LOG.misses) == misses                       # a number is an input
    assert other.complete and max_series_diff(other.series, run.series) > 0.01


def test_a_custom_law_from_a_mission_file_relative_to_it(tmp_path):
    """mission.controller.law 'file.py:function' is found beside the mission file, keyed by
    its source's hash (an edit is another step), its parameters set by the file."""
    from twinlift import Mission
    src = (EX / "custom_law.py").read_text()
    (tmp_path / "law.py").write_text(src)
    (tmp_path / "m.yaml").write_text("mission:\n  end_time_s: 1\n  controller: {kind: custom, law: law.py:build, "
                                     "parameters: {xbar_zeta: 0.9}}\n")
    m = Mission.from_yaml(tmp_path / "m.yaml")
    c = m.controller
    assert c.kind == "custom" and c.values == {"xbar_zeta": 0.9}
    (tmp_path / "law.py").write_text(src + "\n# edited\n")
    assert Mission.from_yaml(tmp_path / "m.yaml").structure.key() != m.structure.key()
    m2 = Mission.from_yaml(tmp_path / "m.yaml", {"mission.controller.parameters.xbar_zeta": 0.5})
    assert m2.controller.values == {"xbar_zeta": 0.5}
    assert m2.structure.key() == Mission.from_yaml(tmp_path / "m.yaml").structure.key()   # numbers: no new step


@pytest.mark.parametrize("controller, expected", [
    ("{kind: custom}", "m.yaml: mission.controller.law: expected the custom law as 'file.py:function'"),
    ("{kind: paper, law: x.py:build}", "m.yaml: mission.controller.law: expected no law with kind: paper"),
    ("{kind: pid}", "m.yaml: mission.controller.kind: expected one of"),
    ("{kind: custom, law: nothere.py:build}", "mission.controller.law: expected a Python file, "),
    ("{kind: custom, law: law.py:nothing}", "mission.controller.law: law.py has no function 'nothing'"),
    ("{kind: custom, law: law.py:build, parameters: {xbar_zta: 1}}",
     "mission.controller.parameters.xbar_zta: not a parameter of the law law.py:build"),
    ("{kind: custom, law: law.py:bad}", "controller law law.py:bad: the controls A1s_1"),
    ("{kind: lqr, parameters: {max_xbar: 1}}", "mission.controller.parameters.max_xbar: not a weight of kind lqr"),
])
def test_a_bad_controller_is_one_line_naming_the_file_and_the_key(tmp_path, controller, expected):
    from twinlift import ConfigError, Mission
    (tmp_path / "law.py").write_text((EX / "custom_law.py").read_text()
                                     + "\n\ndef bad(c):\n    return {'theta0_1': c.u_trim['theta0_1']}\n")
    (tmp_path / "m.yaml").write_text(f"mission:\n  end_time_s: 1\n  controller: {controller}\n")
    with pytest.raises(ConfigError) as e:
        Mission.from_yaml(tmp_path / "m.yaml").structure
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(str(tmp_path / "m.yaml")) and expected in msg, msg


def test_the_lqr_gains_solve_the_riccati_equation(lift):
    """twinlift.control.lqr designs with python-control's lqr; its gain is R^-1 B^T P with P
    scipy's solution of the continuous algebraic Riccati equation (a second solver), and
    the design's closed loop is stable."""
    import scipy.linalg
    from twinlift.control import lqr
    K_x, K_xi, E, (A, B, Q, R), lin = lqr.design(lift)
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ P)
    _, _, _, _, keep, _ = lqr.weighting(lin, lqr.WEIGHTS)
    rows = [i for i in keep if i < lin.basis.n]
    assert np.allclose(K[:, :len(keep)] @ lin.basis.L[rows], K_x, rtol=1e-6, atol=1e-9 * np.abs(K_x).max())
    assert np.allclose(-K[:, len(keep):], K_xi, rtol=1e-6, atol=1e-9 * np.abs(K_xi).max())
    assert E.real.max() < 0
    assert np.allclose(np.sort_complex(np.linalg.eigvals(A - B @ K)), np.sort_complex(E), atol=1e-6)


@pytest.mark.slow
def test_the_compiled_lqr_loop_has_the_designs_poles(lift):
    """The LQR compiled into the step (the plant's own step: lagged rotor state, the paper's
    integrator, the projection), linearized exactly at the trim (linear.linearize_step), has
    the continuous design's poles: its slowest oscillatory roots within 2 % (the step's lag
    and its discretization are what the continuous design leaves out)."""
    from twinlift import linear
    from twinlift.control import lqr
    hover = lift.with_overrides(["mission.segments=[]", "mission.end_time_s=1"])
    _, _, E, *_ = lqr.design(hover)
    c = linear.linearize_step(hover.with_controller("lqr").prepare()).continuous()
    c = c[np.abs(c) > 1e-5]              # the step's xi of outputs the LQR does not integrate, neutral
    for e in sorted((e for e in E if e.imag > 1e-3), key=lambda e: e.real, reverse=True)[:4]:
        assert np.min(np.abs(c - e)) < 0.02 * abs(e), (e, c[np.argsort(np.abs(c - e))[:2]])
    assert c.real.max() < 1e-6          # stable, but for numerically neutral roots


@pytest.mark.slow
def test_lqr_flies_the_hold_mission_to_its_target():
    """The must-show of issue 28: `--set mission.controller.kind=lqr` flies
    examples/paper_mission_hold.yaml to the end with the load within 2 ft of its target."""
    from twinlift import Mission
    run = Mission.from_yaml(EX / "paper_mission_hold.yaml", {"mission.controller.kind": "lqr"}).run()
    assert run.complete, run.failure
    assert _load_miss(run.series) < 2.0


def _load_miss(s) -> float:
    """The load's distance from its target at the end (ft): its start moved by the commands."""
    dx = s["x4"] - s["x4"].iloc[0] - (s["yc_xbar"] - s["yc_xbar"].iloc[0])
    dy = s["y4"] - s["y4"].iloc[0] - (s["yc_ybar"] - s["yc_ybar"].iloc[0])
    dz = s["z4"] - s["yc_z4"]
    return float(np.sqrt(dx ** 2 + dy ** 2 + dz ** 2).iloc[-1])


@pytest.mark.slow
def test_a_campaign_compares_controllers(tmp_path):
    """grid: [{name: mission.controller.kind, values: [paper, lqr]}]: each sample flown by its
    law, runs.parquet records which (two different final errors: two laws flew)."""
    import subprocess

    import pandas as pd
    from conftest import BIN
    (tmp_path / "c.yaml").write_text(
        f"mission: {EX / 'paper_mission.yaml'}\ngrid:\n  - {{name: mission.controller.kind, values: [paper, lqr]}}\n"
        "set:\n  mission.end_time_s: 10\n"
        "  mission.segments: [{channel: height, start_s: 0, duration_s: 6, target_ft: 25}]\n")
    r = subprocess.run([str(BIN / "twinlift-campaign"), str(tmp_path / "c.yaml"), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-2000:]
    runs = pd.read_parquet(tmp_path / "o" / "runs.parquet").set_index("mission.controller.kind")
    assert sorted(runs.index) == ["lqr", "paper"] and runs["complete"].all()
    assert abs(runs.loc["lqr", "final_position_error_ft"] - runs.loc["paper", "final_position_error_ft"]) > 0.01
