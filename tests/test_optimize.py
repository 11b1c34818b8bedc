"""The optimizer (twinlift.optimal): its machinery on problems with known answers, and its
errors.

References: the minimum-time move of a double integrator x'' = u, |u| <= u_max, from rest
to rest over a distance d, is bang-bang with one switch at T/2 and T* = 2 sqrt(d / u_max)
(Pontryagin; e.g. Bryson & Ho, Applied Optimal Control, 1975, section 3.9); with an even
number of intervals the switch falls on a break, so the piecewise-constant optimum is the
analytic one exactly. The piecewise-cubic command of twinlift.optimal.profile against its
closed-form integral, and the commands file it writes against the same curve.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from conftest import BIN
from twinlift import ConfigError, InfeasibleError
from twinlift.optimal import shooting
from twinlift.optimal.profile import Profile, end_map, integrate
from twinlift.optimal.spec import Spec

A_DI = np.array([[0.0, 1.0], [0.0, 0.0]])
B_DI = np.array([[0.0], [1.0]])


def _double_integrator(d, u_max, N, T_bounds=(1e-3, 1e4), T_guess=None):
    path = [shooting.PathBound(np.zeros((1, 2)), np.ones((1, 1)), np.array([-u_max]), np.array([u_max]), ("u",))]
    return shooting.min_time(A_DI, B_DI, np.zeros(2), N, 2, path, E=np.eye(2), e=np.array([d, 0.0]),
                             T_guess=T_guess or 3.0 * np.sqrt(d / u_max), w_guess=np.zeros((1, N)),
                             T_bounds=T_bounds, rho=0.0, tol=1e-10)


@pytest.mark.parametrize("d,u_max,N", [(100.0, 2.0, 10), (2250.0, 5.0, 20)])
def test_double_integrator_minimum_time_is_bang_bang(d, u_max, N):
    res = _double_integrator(d, u_max, N)
    assert res.success, res.status
    T_star = 2.0 * np.sqrt(d / u_max)
    assert res.T == pytest.approx(T_star, rel=1e-6)
    expected = np.r_[np.full(N // 2, u_max), np.full(N // 2, -u_max)]
    assert np.max(np.abs(res.w[0] - expected)) <= 1e-4 * u_max
    # the node states: the analytic trajectory at the breaks
    t = np.linspace(0.0, T_star, N + 1)
    x = np.where(t <= T_star / 2, 0.5 * u_max * t ** 2, d - 0.5 * u_max * (T_star - t) ** 2)
    assert np.max(np.abs(res.Z[0] - x)) <= 1e-5 * d


def test_double_integrator_beyond_its_time_bound_is_infeasible():
    """T at most half of T*: IPOPT reports the problem infeasible (no success)."""
    d, u_max = 100.0, 2.0
    res = _double_integrator(d, u_max, 10, T_bounds=(0.1, np.sqrt(d / u_max)), T_guess=5.0)
    assert not res.success
    assert "Infeasible" in res.status or "Restoration" in res.status or "Converge" in res.status


def test_the_profile_integrates_its_jerks_exactly():
    """X(t) of piecewise-constant jerk against numpy's polynomial integral, interval by interval."""
    rng = np.random.default_rng(2)
    N, T = 8, 40.0
    w = rng.normal(size=N) * 500
    M = end_map(N)
    w -= np.linalg.pinv(M) @ (M @ w - np.array([300.0, 0.0, 0.0]))
    prof = Profile(T, {"xbar": w}, {"xbar": 300.0})
    assert prof.end_error() <= 1e-9
    X, V, A = integrate(w)
    for k in range(N):
        p = np.polynomial.Polynomial([X[k], V[k], A[k] / 2, w[k] / 6])  # in tau - k / N
        s = np.linspace(0.0, 1.0 / N, 7)[:-1]
        t = (k / N + s) * T
        x, v, a, j = prof.at(t, "xbar")
        assert np.max(np.abs(x - p(s))) <= 1e-9 * 300
        assert np.max(np.abs(v - p.deriv(1)(s) / T)) <= 1e-9 * 300
        assert np.max(np.abs(a - p.deriv(2)(s) / T ** 2)) <= 1e-9 * 300
    x, v, a, _ = prof.at(np.array([T, T + 5.0]), "xbar")
    assert np.allclose(x, 300.0, atol=1e-9) and not np.any(v) and not np.any(a)


def test_the_quintic_guess_keeps_the_quintics_ends_and_is_close_to_it():
    from twinlift.optimal.profile import quintic_reference
    prof = Profile.quintic({"xbar": 2250.0}, 100.0, 40)
    assert prof.end_error() <= 1e-9
    t = np.linspace(0, 100, 401)
    x = prof.at(t, "xbar")[0]
    xq = quintic_reference(t, 100.0, 2250.0)[0]
    assert np.max(np.abs(x - xq)) <= 1e-3 * 2250  # the jerk sampled at 40 midpoints


def _spec(tmp_path, text):
    p = tmp_path / "spec.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("text,needle", [
    ("move: {forward_ft: 0}\n", "move.forward_ft: expected a displacement"),
    ("move: {forward_ft: 100}\ngrid: {intervals: 2}\n", "grid.intervals"),
    ("move: {forward_ft: 100}\nobjective: {minimize: fastest}\n", "objective.minimize"),
    ("move: {forward_ft: 100}\nconstraints: {max_roll_deg: -1}\n", "constraints.max_roll_deg"),
    ("move: {forward_ft: 100}\nsolver: {tolerance: 1}\n", "solver.tolerance"),
    ("move: {forward_ft: 100}\nspeed: 3\n", "speed"),
])
def test_a_bad_spec_is_one_line_naming_the_key(tmp_path, text, needle):
    with pytest.raises(ConfigError) as e:
        Spec.from_yaml(_spec(tmp_path, text))
    msg = str(e.value)
    assert "\n" not in msg and needle in msg and "spec.yaml" in msg


def test_an_infeasible_spec_exits_3_in_one_line(tmp_path):
    """Blade-angle margins that leave the trim's collective outside: InfeasibleError (exit 3),
    one line naming the constraint, no traceback, nothing written."""
    from twinlift.examples import path
    spec = _spec(tmp_path, f"mission: {path('paper_mission')}\nmove: {{forward_ft: 2250}}\n"
                           "constraints: {blade_angle_margin_deg: 2.5}\n")
    r = subprocess.run([str(BIN / "twinlift-optimize"), str(spec), "--out", str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == InfeasibleError.exit_code == 3, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if "infeasible" in ln]
    assert len(lines) == 1 and "blade_angle_margin_deg" in lines[0] and "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_a_spec_too_large_is_refused_before_solving(tmp_path):
    from twinlift.examples import path
    spec = _spec(tmp_path, f"mission: {path('paper_mission')}\nmove: {{forward_ft: 2250}}\n"
                           "grid: {intervals: 400, sample_s: 0.01}\nsolver: {max_wall_s: 60}\n")
    r = subprocess.run([str(BIN / "twinlift-optimize"), str(spec), "--out", str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 2, r.stderr
    assert "too large for this machine" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.slow  # 8 s: a subprocess running IPOPT to failure; the fast tier keeps the optimizer's one-line errors
def test_ipopt_failing_on_the_linear_model_exits_3_with_its_status(tmp_path):
    """2,250 ft in at most 4 x 5 s (stage 1's time bound) within 10-deg attitudes: no
    solution; IPOPT's status and the constraint furthest beyond its bound in one line."""
    from twinlift.examples import path
    spec = _spec(tmp_path, f"mission: {path('paper_mission')}\nmove: {{forward_ft: 2250}}\ngrid: {{intervals: 8}}\n"
                           "initial_guess: {kind: linear_model, duration_s: 5}\nsolver: {max_iterations: 30}\n")
    r = subprocess.run([str(BIN / "twinlift-optimize"), str(spec), "--out", str(tmp_path / "out"), "--quiet"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 3, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if "infeasible" in ln]
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert "IPOPT Maximum_Iterations_Exceeded after 30 iterations" in lines[0] and "binding: " in lines[0]
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


@pytest.mark.parametrize("mission, needle", [
    ("mission: {controller: {kind: lqr}}\n", "expected mission.controller.kind paper"),
    ("system: {rotor_model: dynamic}\nmission: {gains: {K_D: [4.5, 4.5, 20, 4.5, 4.5, 20, 4.5, 4.5, 4.5, 4.5, "
     "4.5, 4.5, 4.5, 4.5]}}\n", "expected system.rotor_model quasi_steady"),
    ("system: {cables: elastic}\n", "expected system.cables inelastic"),
])
def test_a_base_mission_the_optimizer_cannot_use_is_refused_before_the_trim(tmp_path, mission, needle):
    import twinlift as tl
    (tmp_path / "base.yaml").write_text(mission)
    spec = _spec(tmp_path, "mission: base.yaml\nmove: {forward_ft: 100}\n")
    with pytest.raises(ConfigError) as e:
        tl.optimize(spec)
    assert needle in str(e.value) and "\n" not in str(e.value) and str(e.value).startswith(str(spec))
