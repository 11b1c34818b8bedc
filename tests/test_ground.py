"""The load on the ground (issue 31, its ground part): the contact (twinlift.model.contact),
the trim of a load resting on the ground on slack cables (trim.load_on_ground), pick-up and
set-down under the paper's law (twinlift.control.ground_phases), lift-off, touchdown and the
snatch ratio (twinlift.analysis.phases).

Independent references: the statics of the resting load (the four corners carry its weight,
Hooke's law gives their set; the bar hangs on c1, c2 with half its weight each, the slack
bridle carries nothing); Coulomb's law for a sliding load; the damped two-body spring-mass
estimate of the snatch (a load at rest picked up by a cable whose top moves at v: a peak
dynamic tension v sqrt(k mu) times the damped overshoot, mu the reduced mass) and its
proportionality to v; the ground-off plant's functions do not depend on the ground's numbers.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import yaml

from twinlift import Mission
from twinlift.analysis import phases
from twinlift.model import contact, equations, params, system
from twinlift.model.structure import Plant, Structure

from test_view import browser  # noqa: F401 - the browser fixture (skips without Chromium)

EX = Path(__file__).resolve().parents[1] / "examples"
DOC = yaml.safe_load((EX / "pickup_setdown.yaml").read_text())


def _mission(segments=None, end=None, kind="paper", **trim):
    d = copy.deepcopy(DOC)
    d.pop("output")
    if kind != "paper":
        d["mission"]["controller"] = {"kind": kind}
    if segments is not None:
        d["mission"]["segments"] = segments
    if end is not None:
        d["mission"]["end_time_s"] = end
    d["trim"].update(trim)
    return Mission.from_dict(d, "pickup_setdown.yaml", base_dir=EX)


def test_the_load_rests_on_the_ground_with_its_weight_on_the_corners_and_none_on_the_cables():
    m = _mission()
    tr = m.trim()
    P, a = m.parameters, m.aero
    W = P["m4"] * P["g"]
    F, M, N, n_down, h = (np.array(v).ravel() for v in contact.function()(tr.x, a[system.AERO.slice("ground")]))
    assert N[0] == pytest.approx(W, rel=1e-9)                     # the ground carries the weight
    assert np.abs(F[:2]).max() < 1e-9 and np.abs(M).max() < 1e-6 * W  # at rest: no friction, no moment
    assert n_down[0] == 4
    G = system.aero_tables(a)[3]
    assert h[0] == pytest.approx(-W / (4 * G["stiffness"]), rel=1e-9)  # Hooke: each corner sets by W / 4k
    assert tr.T[2] == 0 and tr.T[3] == 0                           # the bridle is slack
    assert tr.T[0] == pytest.approx(P["m3"] * P["g"] / 2, rel=1e-9)  # c1, c2 carry half the bar each
    assert tr.T[1] == pytest.approx(P["m3"] * P["g"] / 2, rel=1e-9)
    assert tr.residual < 1e-6                                      # all 48 derivatives: at rest
    # the slack: each bridle cable 1 ft short of its unstretched length
    pts = np.array(equations.fn("points")(tr.x[:24], params.vector(P, "elastic")))
    for i, col in ((3, 2), (4, 3)):
        gap = P[f"l{i}"] - np.linalg.norm(pts[:, col] - pts[:, 4])
        assert gap == pytest.approx(1.0, abs=1e-9)


def test_a_sliding_load_feels_coulomb_friction_against_its_slip():
    m = _mission()
    x = m.trim().x.copy()
    V = np.array([6.0, -8.0])                      # 10 ft/s, 50 slip speeds: Coulomb within 2e-4
    x[24 + 18:24 + 20] = V
    F, _, N, _, _ = (np.array(v).ravel() for v in contact.function()(x, m.aero[system.AERO.slice("ground")]))
    mu = system.aero_tables(m.aero)[3]["friction"]
    assert np.linalg.norm(F[:2]) == pytest.approx(mu * N[0], rel=1e-3)
    assert np.dot(F[:2], V) / (np.linalg.norm(F[:2]) * 10.0) == pytest.approx(-1.0, abs=1e-12)


def test_without_the_ground_the_plant_does_not_see_the_grounds_numbers():
    """The option off: the functions are the paper's (their names and keys unchanged, no
    dependence on the data vector's ground block); on: they depend on it."""
    assert Plant().key() == "cables=inelastic" and "ground" not in Structure().name()
    sl = system.AERO.slice("ground")
    for ground, expect in ((False, 0), (True, 1)):
        f = system.functions(Plant("elastic", ground=ground))["accel"]
        x, u, z = ca.SX.sym("x", 48), ca.SX.sym("u", 8), ca.SX.sym("z", f.size1_in(2))
        p, a = ca.SX.sym("p", system.NP), ca.SX.sym("a", system.NA)
        acc = f(x, u, z, p, a, ca.SX.sym("rho"), ca.SX.sym("air", f.size1_in(6)))[0]
        nnz = ca.jacobian(acc, a[sl.start:sl.stop]).nnz()
        assert (nnz > 0) == bool(expect)


def test_the_phases_need_a_change_that_lasts():
    t = np.arange(0, 3, 0.01)
    ph = np.ones_like(t)
    ph[100:105] = 0                   # a 0.05-s hop: not a lift-off
    ph[150:] = 0                      # lift-off at 1.5 s
    ph[250:] = 1                      # touchdown at 2.5 s, to the end (shorter than the dwell: the end counts)
    tr = phases.transitions(t, ph)
    assert [(round(a, 6), c) for a, _, c in tr] == [(1.5, 0), (2.5, 1)]


def _snatch(duration_s, kind="paper"):
    """Fly a 3-ft lift of the hooks over duration_s on 1 ft of slack under the law `kind`;
    (measured, estimated) dynamic bridle overshoot over the weight (lb, vertical) and the
    top's speed (ft/s)."""
    m = _mission([{"channel": "height", "start_s": 0.5, "duration_s": duration_s, "target_ft": 3}],
                 end=1.5 + duration_s, kind=kind)
    run = m.run()
    assert run.complete, run.failure
    ev = [e for e in run.summary["events"] if e["kind"] == "lift_off"]
    assert len(ev) == 1
    s = run.series
    P = m.parameters
    k = int(np.searchsorted(s["t"].to_numpy(), ev[0]["time_s"]))
    v = -0.5 * (s["zd1"].iloc[k] + s["zd2"].iloc[k]) + s["zd4"].iloc[k]    # top relative to the load
    L, l3 = P["L"], P["l3"]
    cos_a = math.sqrt(l3 ** 2 - (L / 2) ** 2) / l3                       # the bridle's angle (symmetric)
    k12, k34 = P["k1"] + P["k2"], (P["k3"] + P["k4"]) * cos_a ** 2      # vertical stiffnesses
    k_eff = 1 / (1 / k12 + 1 / k34)
    tau = P["c1"] / P["k1"]                                              # the same c / k in every cable
    assert all(P[f"c{i}"] / P[f"k{i}"] == pytest.approx(tau) for i in (1, 2, 3, 4))
    M = P["m1"] + P["m2"] + P["m3"]
    mu = P["m4"] * M / (P["m4"] + M)
    zeta = tau * k_eff / (2 * math.sqrt(k_eff * mu))
    r = math.sqrt(1 - zeta ** 2)
    overshoot = math.exp(-zeta / r * math.atan2(r, zeta))
    est = v * math.sqrt(k_eff * mu) * overshoot
    end = int(np.searchsorted(s["t"].to_numpy(), ev[0]["time_s"] + 1.0))
    meas = ((s["T3"] + s["T4"]).iloc[k:end].max()) * cos_a - P["m4"] * P["g"]
    return meas, est, v, run


@pytest.mark.slow  # two pick-ups flown per law (about 15 s on a quiet machine, 30 s fresh); the fast tier keeps the contact at rest, the friction, the phases and the replay's data
@pytest.mark.parametrize("kind", ["paper", "robust"])
def test_the_snatch_peak_is_the_damped_spring_mass_estimate_and_grows_with_the_lift_rate(kind):
    """Reference: a load at rest lifted by a Kelvin-Voigt cable (k_eff: c1 || c2 in series with
    the bridle's vertical stiffness (k3 + k4) cos^2 a) whose top moves at v relative to it; the
    tension reaches the weight as the load leaves the ground at rest, then the relative motion
    is a damped oscillator of the reduced mass mu = m4 M / (m4 + M) (M: the helicopters and the
    bar, their thrust held over the 0.2-s snatch): peak - weight = v sqrt(k_eff mu) exp(-zeta /
    sqrt(1 - zeta^2) atan(sqrt(1 - zeta^2) / zeta)). Measured: 4,396 lb against 4,460 (v = 0.67
    ft/s) and 11,422 against 11,429 (1.72 ft/s). Tolerance 5 %: the law does respond within the
    snatch (its model feels the growing tension), the bar's 30 slug sit between the cables and
    their angles change. Two lift rates: the overshoot scales with v. Under both laws with
    ground phases (paper, robust)."""
    meas_slow, est_slow, v_slow, run = _snatch(6.0, kind)
    meas_fast, est_fast, v_fast, _ = _snatch(3.0, kind)
    assert v_fast > 1.5 * v_slow > 0.3
    assert meas_slow == pytest.approx(est_slow, rel=0.05)
    assert meas_fast == pytest.approx(est_fast, rel=0.05)
    assert meas_fast / meas_slow == pytest.approx(v_fast / v_slow, rel=0.05)
    ev = run.summary["events"][0]
    assert ev["snatch_ratio"] == pytest.approx(ev["peak_bridle_tension_lb"] / ev["static_bridle_tension_lb"])
    assert run.summary["metrics"]["snatch_ratio"] == ev["snatch_ratio"] > 1


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["paper", "robust"])
def test_the_example_picks_up_carries_1500_ft_and_sets_down(kind):
    """Issue 31's must-show, under both laws with ground phases: lift-off and touchdown listed
    with times, the load back on the ground within 0.3 ft, the cables at rest carrying under
    10 % of its weight, the snatch ratio reported; the load 1,500 ft from where it started."""
    m = Mission.from_yaml(EX / "pickup_setdown.yaml")
    if kind != "paper":
        m = m.with_overrides({"mission.controller.kind": kind})
    run = m.run()
    assert run.complete, run.failure
    kinds = [e["kind"] for e in run.summary["events"]]
    assert kinds == ["lift_off", "touchdown"]
    times = [e["time_s"] for e in run.summary["events"]]
    assert times == sorted(times) and 1 < times[0] < 12 < times[1]
    met = run.summary["metrics"]
    s = run.series
    P = m.parameters
    W = P["m4"] * P["g"]
    L, l3 = P["L"], P["l3"]
    cos_a = math.sqrt(l3 ** 2 - (L / 2) ** 2) / l3
    assert (s["T3"].iloc[-1] + s["T4"].iloc[-1]) * cos_a < 0.1 * W
    assert s["contact_N"].iloc[-1] > 0.9 * W
    assert abs(met["final_load_bottom_ft"]) < 0.3
    assert s["phase"].iloc[-1] == 1
    assert s["x4"].iloc[-1] == pytest.approx(1500, abs=10)
    assert met["snatch_ratio"] > 1


@pytest.mark.slow
def test_the_robust_law_holds_over_the_resting_load_without_winding_up():
    """kind robust's ground phases (control.robust): after a set-down short of the target
    the load's integrals are frozen and the pair holds over the load where it lies. Reference:
    the geometry of the resting state over the last 90 s of a 96-s hold: the bridle slack (it
    brushes taut for under 2 % of the time, under 5 % of the weight: measured 0.5 s, 579 lb),
    the load not dragged (x4 within 0.01 ft), the pair's offset from the load its trim's
    (x4 - xbar, y4 - ybar within 0.5 ft at the end: measured 0.18 and 0.02 ft) and the pair
    still (xbar within 0.2 ft, ybar 0.6 ft: measured 0.13, 0.52). Measured without the phases
    (the law before them): the pair crept 3.6 ft forward (2.7 ft over these 90 s, ending 3.65
    ft off its hold) and the bridle was taut for 53 s of them."""
    m = Mission.from_yaml(EX / "pickup_setdown.yaml").with_overrides(
        {"mission.controller.kind": "robust", "mission.end_time_s": 200})
    run = m.run()
    assert run.complete, run.failure
    s = run.series
    t = s["t"].to_numpy()
    td = [e["time_s"] for e in run.summary["events"] if e["kind"] == "touchdown"][0]
    late = t > td + 6
    assert late.sum() > 0.4 * len(t)
    bridle = (s["T3"] + s["T4"])[late].to_numpy()
    W = m.parameters["m4"] * m.parameters["g"]
    assert (bridle > 0).mean() < 0.02 and bridle.max() < 0.05 * W
    assert np.ptp(s["x4"][late].to_numpy()) < 0.01
    for off in ("x4_minus_xbar", "y4_minus_ybar"):
        assert abs(s[f"y_{off}"].iloc[-1] - s[f"yc_{off}"].iloc[-1]) < 0.5
    assert np.ptp(s["y_xbar"][late].to_numpy()) < 0.2 and np.ptp(s["y_ybar"][late].to_numpy()) < 0.6


def test_lqr_is_refused_on_the_ground_in_one_line_and_a_custom_law_must_read_the_phase_signal():
    """lqr has no ground phases (designed about an airborne trim): refused by the schema (the
    mission file) and before it flies (with_controller). A custom law is accepted only if its
    controls or states depend on c.carried (the ground phases' signal); robust's do."""
    from twinlift.control.interface import Controller
    from twinlift.errors import ConfigError
    d = copy.deepcopy(DOC)
    d["mission"]["controller"] = {"kind": "lqr"}
    with pytest.raises(ConfigError, match=r"^pickup_setdown.yaml: trim.load_on_ground: expected "
                                          r"mission.controller.kind: paper, robust or custom .* got lqr \(designed "
                                          r"about one airborne trim") as exc:
        Mission.from_dict(d, "pickup_setdown.yaml", base_dir=EX)
    assert "\n" not in str(exc.value)
    m = _mission()
    with pytest.raises(ConfigError, match=r"^pickup_setdown.yaml: trim.load_on_ground: expected a law with "
                                          r"ground phases .* got lqr") as exc:
        m.with_controller("lqr").prepare()
    assert "\n" not in str(exc.value)
    # kind python: its function is not given the phase signal (the file and the Python route)
    d["mission"]["controller"] = {"kind": "python", "law": "custom_law.py:build", "rate_hz": 20}
    with pytest.raises(ConfigError, match=r"^pickup_setdown.yaml: trim.load_on_ground: expected "
                                          r"mission.controller.kind: paper, robust or custom .* got python") as exc:
        Mission.from_dict(d, "pickup_setdown.yaml", base_dir=EX)
    from twinlift.control import PythonController
    with pytest.raises(ConfigError, match=r"^pickup_setdown.yaml: trim.load_on_ground: expected a law with "
                                          r"ground phases .* got python") as exc:
        m.with_controller(PythonController(lambda c: {}, parameters={})).prepare()
    assert "\n" not in str(exc.value)

    def blind(c):                       # the SAS alone: never looks at the phase
        return {"u": c.u_sas.vector}

    def aware(c):                       # e.g. no correction at all while the bridle is slack
        return {"u": c.u_sas.vector + c.carried * 0.001}

    with pytest.raises(ConfigError, match=r"^pickup_setdown.yaml: trim.load_on_ground: the law .*blind does not "
                                          r"read c.carried") as exc:
        m.with_controller(Controller(blind, source="blind")).prepare()
    assert "\n" not in str(exc.value)
    assert Controller(aware, source="aware").reads_carried and not Controller(blind, source="blind").reads_carried
    assert m.with_controller("robust").controller.reads_carried



@pytest.fixture(scope="module")
def ground_folder(tmp_path_factory):
    m = _mission([{"channel": "height", "start_s": 0.5, "duration_s": 3.0, "target_ft": 3}], end=5.0)
    out = tmp_path_factory.mktemp("ground") / "run"
    m.run().save(out, figures=False)
    return out


@pytest.mark.slow  # the ground's step compiled and a pick-up flown (about 13 s fresh, with the two tests below); the fast tier keeps the contact, the friction, the phases and the refusals
def test_the_replay_has_the_phase_and_the_events(ground_folder):
    """The page's data carry the phase of each frame (the series' column at the step at or
    before it), the phase names and the events; the ground is drawn at system.ground's height."""
    from twinlift.io import view
    data = view.from_folder(ground_folder)
    assert data["phases"] == ["airborne", "on_ground"]
    assert [e["kind"] for e in data["events"]] == ["lift_off"]
    assert data["ground"]["y"] == 0.0
    t = view.decode(data["arrays"]["t"])
    ph = view.decode(data["arrays"]["phase"])
    lift = data["events"][0]["time_s"]
    assert np.all(ph[t < lift - 0.05] == 1) and np.all(ph[t > lift + 0.3] == 0)
    assert "contact_N" in [c["key"] for c in data["channels"]]


@pytest.mark.slow  # flies the ground's pick-up (ground_folder, above)
@pytest.mark.browser
def test_the_replay_page_names_the_phase(browser, ground_folder, tmp_path):
    from test_view import Opened
    from twinlift.io import view
    page = tmp_path / "page.html"
    view.write_html(view.from_folder(ground_folder), page)
    o = Opened(browser, page)
    try:
        assert "load on_ground" in o.page.locator("#time").inner_text()
        o.page.locator("#slider").focus()
        o.page.keyboard.press("End")
        text = o.page.locator("#time").inner_text()
        assert "load airborne (lift_off at" in text, text
        assert o.errors == [] and o.blocked == []
    finally:
        o.close()


@pytest.mark.slow  # flies the ground's step (compiled with the replay's pick-up above)
def test_unequal_helicopters_pick_up_with_the_power_checked_per_helicopter():
    """Helicopter 2 lighter (m2 430 slug, 13,835 lb, against 16,400) and on a heavier,
    stiffer cable (k2 1.5 k1; the model's cables are massless: a heavier cable is its
    stiffness). References: the bar hangs on c1, c2 with half its weight each whatever the
    helicopters weigh (its symmetry); each helicopter's rotor carries its weight plus its
    cable's pull, so in hover the heavier one needs more power, by a ratio between 1 (profile
    power alone) and the thrusts' ratio to the 3/2 (induced power alone, momentum theory)."""
    d = copy.deepcopy(DOC)
    d.pop("output")
    d["system"]["parameters"].update({"m2": 430.0, "k2": 300000.0})
    d["mission"].update({"end_time_s": 5.0, "segments": [
        {"channel": "height", "start_s": 0.5, "duration_s": 3.0, "target_ft": 3}]})
    m = Mission.from_dict(d, "unequal.yaml", base_dir=EX)
    P = m.parameters
    tr = m.trim()
    assert tr.residual < 1e-6
    assert tr.T[0] == pytest.approx(P["m3"] * P["g"] / 2, rel=1e-9)
    assert tr.T[1] == pytest.approx(P["m3"] * P["g"] / 2, rel=1e-9)
    run = m.run()
    assert run.complete, run.failure
    s = run.series
    p1 = (s["P_mr_1"] + s["P_tr_1"]).iloc[0]
    p2 = (s["P_mr_2"] + s["P_tr_2"]).iloc[0]
    thrust_ratio = (P["m1"] * P["g"] + tr.T[0]) / (P["m2"] * P["g"] + tr.T[1])
    assert 1.0 < p1 / p2 < thrust_ratio ** 1.5
    chk = run.summary["checks"]["power_within_ratings"]
    assert chk["per_helicopter_hp"][0] > chk["per_helicopter_hp"][1]
    assert chk["value"] == pytest.approx(max(chk["per_helicopter_hp"]))
    assert [e["kind"] for e in run.summary["events"]] == ["lift_off"]


def test_a_step_the_contact_cannot_hold_is_refused_before_it_flies():
    """At dt = 0.005 s RK4's |R| of the slide-and-roll mode (-635 1/s) is 1.77: refused in one
    line naming the key and the largest step that holds (which then flies: its |R| <= 1)."""
    from twinlift.errors import ConfigError
    m = _mission().with_overrides({"mission.time_step_s": 0.005})
    with pytest.raises(ConfigError, match=r"^pickup_setdown.yaml: mission.time_step_s: the load's contact .* "
                                          r"at most about 0.0041 s") as exc:
        m.prepare()
    assert "\n" not in str(exc.value)
    P, G = m.parameters, system.aero_tables(m.aero)[3]
    lam = contact.resting_modes(P["m4"], (P["Ixx4"], P["Iyy4"], P["Izz4"]), G, g=P["g"])
    assert contact.amplification(lam, 0.0041, "rk4").max() <= 1 + 1e-9
    assert contact.amplification(lam, 0.0025, "rk4").max() <= 1 + 1e-9    # the example's step
    assert np.abs(lam).max() * 0.0025 < 2.785                              # RK4's real-axis limit


def test_the_grounds_numbers_are_inputs_not_structure():
    """A new ground height, stiffness or friction is a number of the data vector: the same
    structure (the compile cache's key), another data vector."""
    m = _mission()
    other = m.with_overrides({"system.ground": {"height_ft": 12.5, "contact": {"stiffness": 400000, "friction": 0.3}}})
    assert other.structure.key() == m.structure.key() and other.structure.name() == m.structure.name()
    G = system.aero_tables(other.aero)[3]
    assert (G["height"], G["stiffness"], G["friction"]) == (12.5, 400000, 0.3)
    assert m.structure.plant.ground and "ground=True" in m.structure.key()
