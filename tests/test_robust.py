"""kind robust (issue 28, twinlift.control.robust) against independent checks: the final-value
theorem on the closed loop linearized exactly at the trim (linear.linearize_step) against the
nonlinear step; the law with its additions switched off is the paper's law; its numbers are
inputs of the compiled step; the must-show cases (slow tier) fly."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from conftest import EX, ROOT, max_series_diff

sys.path.insert(0, str(ROOT / "scripts"))

DEG = np.pi / 180


@pytest.mark.slow  # compiles kind robust's step (about 20 s fresh); the fast tier keeps its parameter checks
def test_robust_with_its_additions_off_is_the_papers_law_and_its_numbers_compile_nothing(lift):
    """Observer gain 0 and no load integral, but the pair's integrals (which the robust law
    replaces by the load's) given back as the load's: the robust law's v and Eq. 57 are
    then the paper's, so its 10-s lift is the paper's run (within 1e-9 in every column; a
    second formulation of Eqs. 57-58 through the interface). Other numbers (the observer on)
    fly another run and compile nothing (the compile log)."""
    from twinlift import compiled
    paper = lift.run()
    robust = lift.with_overrides(["mission.controller.kind=robust"])
    off = robust.with_overrides(["mission.controller.parameters={dob_gain: 0, load_ki: 0}",
                                 "mission.gains={K_I: [0, 0, 0.1, 0.0005, 0.001, 0.1, 0, 0, 0, 0, 0, 0, 0, 0]}"])
    # the pair's K_I of Table 3 (0.0005, 0.001 on xbar, ybar) is what the robust law drops;
    # with it dropped from the paper's gains too, both laws are the same
    paper0 = lift.with_overrides(["mission.gains={K_I: [0, 0, 0.1, 0.0005, 0.001, 0.1, 0, 0, 0, 0, 0, 0, 0, 0]}"]).run()
    run_off = off.run()
    assert max_series_diff(run_off.series, paper0.series) <= 1e-9
    assert max_series_diff(paper0.series, paper.series) > 0.0     # the pair's integral does act
    misses = len(compiled.LOG.misses)
    on = robust.run()
    assert len(compiled.LOG.misses) == misses                    # a number is an input
    assert on.complete and max_series_diff(on.series, run_off.series) > 1e-4
    other = robust.with_overrides(["mission.controller.parameters={dob_bandwidth_rad_s: 4.0, load_ki: 0.01}"]).run()
    assert len(compiled.LOG.misses) == misses
    assert max_series_diff(other.series, on.series) > 1e-6


def test_robust_parameters_are_checked(lift):
    from twinlift.errors import ConfigError
    with pytest.raises(ConfigError, match="dob_bandwith_rad_s.*did you mean 'dob_bandwidth_rad_s'"):
        lift.with_overrides(["mission.controller.kind=robust",
                             "mission.controller.parameters={dob_bandwith_rad_s: 1}"]).controller
    with pytest.raises(ConfigError, match="load_ki: expected a number >= 0"):
        lift.with_overrides(["mission.controller.kind=robust", "mission.controller.parameters={load_ki: -1}"]).controller


def _final_value(lin, d):
    """The final-value theorem on the discrete closed loop s+ = Phi s + Gamma d, dy = C s + D d,
    for a constant d from rest: dy(inf) = lim (z - 1) Y(z) = G(1) d, evaluated on the modes of
    Phi off z = 1; the neutral modes (z = 1: the bar's spin, the load's yaw, integrals no
    control reads) must not be driven into the outputs, else there is no final value.
    Returns (dy_ss, the largest output drift per step of the neutral modes)."""
    lam, V = np.linalg.eig(lin.Phi)
    W = np.linalg.inv(V)
    neutral = np.abs(lam - 1.0) < 1e-6
    drive = W @ (lin.Gamma @ d)
    s_ss = V[:, ~neutral] @ (drive[~neutral] / (1.0 - lam[~neutral]))
    drift = np.abs(lin.C @ (V[:, neutral] @ drive[neutral])).max() if neutral.any() else 0.0
    return (lin.C @ s_ss + lin.D @ d).real, float(drift)


def _nonlinear(lin, d, seconds, ramp_s=20.0, mean_s=10.0, end_s=None):
    """The nonlinear step (the one linearized) from the trim under d ramped in smoothly over
    ramp_s (a cosine: the lightly damped cable modes near 6 rad/s are not rung), then held;
    the outputs' change from the trim averaged over the mean_s before end_s (default: the end)."""
    import casadi as ca
    K = int(round(seconds / lin.dt))
    t = np.arange(K) * lin.dt
    w = np.where(t < ramp_s, 0.5 - 0.5 * np.cos(np.pi * t / ramp_s), 1.0)
    _, Y = lin.step.mapaccum("k", K)(lin.s0, ca.DM(np.outer(d, w)))
    Y = np.array(Y)
    y0 = np.array(lin.step(lin.s0, np.zeros(len(d)))[1]).ravel()
    n = int(round(mean_s / lin.dt))
    e = K if end_s is None else int(round(end_s / lin.dt))
    return Y[:, e - n:e].mean(axis=1) - y0


@pytest.mark.slow
def test_robust_steady_state_error_is_the_final_value_theorems():
    """A constant actuator offset (0.2 deg of tail-rotor collective and 0.1 deg of lateral
    cyclic on helicopter 1, 0.1 deg of collective on helicopter 2) on the hovering pair. The
    final-value theorem on the robust law's closed loop linearized at the trim predicts: the
    integrated channels, the load's x, y (the law's load integral) and height (z4's K_I),
    settle with zero error; the headings, which no integral holds, settle off their trim by
    a predicted nonzero angle; no neutral mode is driven (a final value exists). The
    nonlinear step under the same offset converges to those values: the load within 2e-3 ft
    of its target, the headings within 5 % of the predicted angle. The paper's law under the
    same offset has no final value: its neutral heading mode is driven (Table 3 only damps
    the headings) and the headings drift on."""
    from twinlift import Mission, linear, signals
    hover = Mission.from_yaml(EX / "paper_mission.yaml", ["mission.segments=[]", "mission.end_time_s=1"])
    d = np.zeros(signals.NU)
    for n, v in (("theta0TR_1", 0.2), ("A1s_1", 0.1), ("theta0_2", 0.1)):
        d[signals.CONTROLS.index(n)] = v * DEG
    out = list(linear.OUTPUT_NAMES)
    ix = {n: out.index(n) for n in ("xbar", "ybar", "z4", "x4_minus_xbar", "y4_minus_ybar", "psi1", "psi2")}

    lin = linear.linearize_step(hover.with_controller("robust").prepare())
    y_ss, drift = _final_value(lin, d)
    assert drift < 1e-8      # per step (rounding of the eigenvectors): < 2e-4 over the 240 s below
    load_pred = np.array([y_ss[ix["xbar"]] + y_ss[ix["x4_minus_xbar"]], y_ss[ix["ybar"]] + y_ss[ix["y4_minus_ybar"]],
                          y_ss[ix["z4"]]])
    assert np.abs(load_pred).max() < 1e-6                         # integrated: zero error (ft; eigenvector rounding)
    psi_pred = y_ss[[ix["psi1"], ix["psi2"]]]
    assert np.abs(psi_pred).min() > 1e-4                          # not integrated: an error, predicted
    y_nl = _nonlinear(lin, d, 240.0)
    load_nl = np.array([y_nl[ix["xbar"]] + y_nl[ix["x4_minus_xbar"]], y_nl[ix["ybar"]] + y_nl[ix["y4_minus_ybar"]],
                        y_nl[ix["z4"]]])
    assert np.abs(load_nl).max() < 2e-3, load_nl
    psi_nl = y_nl[[ix["psi1"], ix["psi2"]]]
    assert np.abs(psi_nl - psi_pred).max() < 0.05 * np.abs(psi_pred).min(), (psi_nl, psi_pred)

    lin_p = linear.linearize_step(hover.prepare())
    _, drift_p = _final_value(lin_p, d)
    assert drift_p > 1e-6                                         # per step: a ramp, no final value
    early, late = (_nonlinear(lin_p, d, 120.0, end_s=e)[[ix["psi1"], ix["psi2"]]] for e in (60.0, 120.0))
    assert np.all(np.abs(late) > 1.5 * np.abs(early)), (early, late)   # still turning: no final value


@pytest.mark.slow
@pytest.mark.parametrize("case", ["headwind20_hold", "cw15_moderate_s1", "load_plus15", "cw25_moderate"])
def test_a_must_show_case_flies_with_kind_robust(case):
    """Issue 28's must-show cases (scripts/robust_table.py CASES, the table of
    docs/controllers.md): kind robust flies them to the end, and in the steady 20-kt headwind
    the load ends within 2 ft of its target after the 30-s hold. The paper's law stops in
    the three others (checked too, so the cases stay ones where it matters)."""
    import robust_table
    r = robust_table.fly(case, "robust")
    assert r["complete"], r.get("stop")
    if robust_table.CASES[case][3] == "within 2 ft":
        assert r["final_error_ft"] < 2.0
    else:
        assert not robust_table.fly(case, "paper")["complete"]
