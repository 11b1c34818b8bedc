"""The scorecard judges the series, not the run's reputation (issue 18).

Each paper claim and project check is broken on purpose by doctoring one column of the
paper mission's flown series (a copy of it): the claim must then read "fails", while the
untouched series reads "holds". A run cut short at any time must give a scorecard without
an error in which nothing that was not flown "holds".
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from twinlift.io import results
from twinlift.analysis import scorecard

HOLDS, FAILS, NOT_REACHED = scorecard.HOLDS, scorecard.FAILS, scorecard.NOT_REACHED


def _card(run, data=None, complete=True, failure=None):
    flight = dataclasses.replace(run.flight, data=run.flight.data.copy() if data is None else data,
                                 complete=complete, failure=failure)
    return scorecard.summary(run.setup, flight, wall_seconds=0.0, trim_seconds=0.0)


def _doctor(run, edit):
    cols = results.columns()
    data = run.flight.data.copy()
    t = data[:, cols.index("t")]
    edit(lambda name: cols.index(name), data, t)
    return data


def _status(card, key):
    d = card["paper_claims"].get(key) or card["checks"][key]
    return d["status"]


# (claim or check, how to break it: edit(col, data, t) in place)
def _t_window(t, a, b):
    return (t >= a) & (t <= b)


BREAKS = {
    "vertical_tracking": lambda c, d, t: d.__setitem__((500, c("y_z4")), d[500, c("y_z4")] + 0.6),
    "separations": lambda c, d, t: d.__setitem__((3000, c("y_dx")), d[3000, c("y_dx")] + 1.5),
    "attitudes": lambda c, d, t: d.__setitem__((4000, c("phi1")), 12.0),
    "controls_within_limits": lambda c, d, t: d.__setitem__((2000, c("sat_theta0_1")), 1.0),
    "tension_follows_collective": lambda c, d, t: d.__setitem__(
        (_t_window(t, 0, 6), c("theta0_1")), d[_t_window(t, 0, 6), c("theta0_1")][::-1]),
    "tension_sums_constant": lambda c, d, t: d.__setitem__(
        (_t_window(t, 40, 60), c("T1")), d[_t_window(t, 40, 60), c("T1")] * 1.06),
    "load_aero_small": lambda c, d, t: d.__setitem__((5000, c("ax4_aero")), 0.1 * 32.174),
    "tension_difference_bound": lambda c, d, t: d.__setitem__((1000, c("T1")), d[1000, c("T2")] + 1500.0),
    "tension_difference_signs": lambda c, d, t: d.__setitem__(
        (slice(None), [c("T1"), c("T2")]), d[:, [c("T2"), c("T1")]]),
    "D_full_rank": lambda c, d, t: d.__setitem__((6000, c("rank_D")), 7.0),
    "time_step_accuracy": lambda c, d, t: d.__setitem__((slice(None), c("len_drift")), 2e-5),
    "peak_load_speed": lambda c, d, t: d.__setitem__(
        (slice(None), [c("xd4"), c("yd4")]), d[:, [c("xd4"), c("yd4")]] * 1.2),
    "tracking_overshoot": lambda c, d, t: d.__setitem__(
        (_t_window(t, 100, 112), c("x4")), d[_t_window(t, 100, 112), c("x4")] + 40.0),
    "lateral_deviation": lambda c, d, t: d.__setitem__(
        (_t_window(t, 50, 52), c("y4")), d[_t_window(t, 50, 52), c("y4")] + 30.0),
    "final_position_error": lambda c, d, t: d.__setitem__((-1, c("x4")), d[-1, c("x4")] - 10.0),
    "cable_length_residual": lambda c, d, t: d.__setitem__((10, c("len_err_3")), 1e-6),
    "D_sigma_min": lambda c, d, t: d.__setitem__((10, c("sigma_min_D")), 1e-12),
}


@pytest.fixture(scope="module")
def card0(paper_run):
    return _card(paper_run)


def test_the_untouched_series_holds_every_claim(card0):
    """The baseline the breaks are measured from: the paper mission holds every claim but
    the hold's steady state, which needs a longer mission; its load ends 1.6 ft from
    the target 6 s after the move (the project's 1-ft check fails until a hold)."""
    for key in BREAKS:
        if key != "final_position_error":
            assert _status(card0, key) == HOLDS, key
    assert 1.0 < card0["metrics"]["final_position_error_ft"] < 3.0
    assert _status(card0, "lateral_deviation_vanishes") == scorecard.NOT_REACHED


@pytest.mark.parametrize("key", sorted(BREAKS))
def test_each_claim_fails_when_the_series_breaks_it(paper_run, key):
    card = _card(paper_run, _doctor(paper_run, BREAKS[key]))
    assert _status(card, key) == FAILS, (key, card["paper_claims"].get(key) or card["checks"][key])
    assert card["all_paper_claims_hold"] is False or key in card["checks"]


def test_power_beyond_the_ratings_fails_and_below_holds(paper_run):
    """The paper's loaded hover needs about 3,500 hp per helicopter by the model's rotor,
    above the UH-60A's 2,828-hp transmission: the check fails on the real series, and holds
    when the power columns are scaled below the rating."""
    card = _card(paper_run)
    assert _status(card, "power_within_ratings") == FAILS
    assert 3300 < card["metrics"]["power_peak_hp_1"] < 4500
    data = _doctor(paper_run, lambda c, d, t: [d.__setitem__((slice(None), c(k)), d[:, c(k)] * 0.5)
                                               for k in ("P_mr_1", "P_tr_1", "P_mr_2", "P_tr_2")])
    assert _status(_card(paper_run, data), "power_within_ratings") == HOLDS


@pytest.mark.parametrize("t_cut", [0.0, 0.5, 3.0, 30.0, 105.0])
def test_a_run_cut_short_holds_nothing_it_did_not_fly(paper_run, t_cut):
    """Cut the series at t_cut (as a stopped run would be): no error, the run is
    incomplete, and no claim whose evidence lies beyond t_cut holds; the final-position
    check fails (the load is not where the mission ends)."""
    t = paper_run.flight.data[:, results.columns().index("t")]
    data = paper_run.flight.data[: int(np.searchsorted(t, t_cut)) + 1].copy()
    card = _card(paper_run, data, complete=False)
    assert card["complete"] is False
    assert card["all_paper_claims_hold"] is False
    for key, claim in card["paper_claims"].items():
        assert claim["status"] in (NOT_REACHED, FAILS, scorecard.NOT_APPLICABLE), (t_cut, key, claim)
    assert _status(card, "final_position_error") == FAILS


def test_the_text_of_an_incomplete_run_says_not_reached(paper_run):
    t = paper_run.flight.data[:, results.columns().index("t")]
    data = paper_run.flight.data[: int(np.searchsorted(t, 20.0))].copy()
    text = scorecard.text(_card(paper_run, data, complete=False))
    assert "not reached" in text and " ok " not in text


@pytest.mark.parametrize("lam", [0.02, 0.1])
def test_half_life_of_a_damped_oscillation_is_ln2_over_the_decay_rate(lam):
    """Analytic: e = A exp(-lam t) cos(w t) halves every ln 2 / lam (from its peaks)."""
    from twinlift.analysis.scorecard import half_life
    t = np.arange(0.0, 120.0, 0.0125)
    e = 2.0 * np.exp(-lam * t) * np.cos(0.45 * t)
    assert half_life(t, e, 0.0) == pytest.approx(np.log(2) / lam, rel=0.01)


def test_half_life_without_oscillation_growth_and_no_swing():
    """A swing that dies out without oscillating: the time to fall below half of its
    largest value (exactly ln 2 / lam for exp(-lam t)); growth: inf; under 0.05 ft: nan."""
    from twinlift.analysis.scorecard import half_life
    t = np.arange(0.0, 60.0, 0.0125)
    assert half_life(t, np.exp(-0.2 * t), 0.0) == pytest.approx(np.log(2) / 0.2, abs=0.0125)
    assert half_life(t, 0.1 * np.exp(0.05 * t) * np.cos(t), 0.0) == float("inf")
    assert np.isnan(half_life(t, 0.04 * np.cos(t), 0.0))


def test_lateral_deviation_vanishes_holds_after_the_hold_and_fails_when_broken():
    """The one claim the 112-s mission cannot judge: with the 30-s hold
    (examples/paper_mission_hold.yaml) the cross-track error ends below 1 ft and the claim
    holds; a load doctored 2 ft sideways at the end makes it fail."""
    from conftest import EX
    from twinlift import Mission
    run = Mission.from_yaml(EX / "paper_mission_hold.yaml", ["output.figures=false"]).run()
    card = _card(run)
    assert _status(card, "lateral_deviation_vanishes") == HOLDS
    assert card["paper_claims"]["lateral_deviation_vanishes"]["value"] < 1.0
    broken = _card(run, _doctor(run, lambda c, d, t: d.__setitem__((slice(-80, None), c("y4")),
                                                                    d[-80:, c("y4")] + 2.0)))
    assert _status(broken, "lateral_deviation_vanishes") == FAILS


def test_the_scorecard_is_its_registry_and_a_new_claim_is_one_entry(paper_run, monkeypatch):
    """summary.json lists the registered claims and checks in their order, each entry made of
    its rule's quote and unit; a claim registered in a test (one @claim
    function) is scored and counted by the verdict without any other change."""
    card = _card(paper_run)
    assert list(card["paper_claims"]) == list(scorecard.CLAIMS)
    assert set(card["checks"]) == set(scorecard.CHECKS)      # all four apply to inelastic cables
    for key, rule in scorecard.CLAIMS.items():
        entry = card["paper_claims"][key]
        assert entry["quote"] == rule.quote and entry["unit"] == rule.unit and rule.quote.endswith(".")
        assert entry["reason"]                               # the rule's, or the Verdict's own
    monkeypatch.setattr(scorecard, "CLAIMS", dict(scorecard.CLAIMS))

    @scorecard.claim("load_below_helicopters", quote="(a test's claim)", unit="ft", limit="> 0",
                     reason="the load hangs below both helicopters")
    def _below(e):
        gap = float(np.min(e.s["z4"] - np.maximum(e.s["z1"], e.s["z2"])))   # z down
        return scorecard.Verdict(gap, e.whole_mission(gap > 0))
    card = _card(paper_run)
    new = card["paper_claims"]["load_below_helicopters"]
    assert new["status"] == HOLDS and new["value"] > 50 and new["limit"] == "> 0"   # two cable legs below
    total = len(scorecard.CLAIMS) - sum(v["status"] == scorecard.NOT_APPLICABLE for v in card["paper_claims"].values())
    assert scorecard.verdict(card).startswith(f"{total - 1} of {total} of the paper's claims hold")
    with pytest.raises(ValueError):
        scorecard.claim("attitudes", quote="again", unit="deg")(_below)
