"""Events (mission.events: engine_failure, cable_break, release; twinlift.flight.events).

Independent references:
- the load released: a free body, its vertical acceleration is g (standard gravity, 32.174
  ft/s^2) within 0.15 % while the drag is small (its speed under 10 ft/s), and exactly (to the
  integrator's error) g plus its own aerodynamic specific force (Newton's second law for the
  load alone); the load cables' tensions are zero from the release on;
- one engine out with the other at its limit: the rotor speed's derivative against the shaft
  torque balance done by hand from docs/engines.md's numbers (J = 1.10 x 4 (1,490 + 2 x 1.25 x
  86.7) slug ft^2, one T700 at 1,560 shp at sea level, 50 hp of accessories), with the rotors'
  power read from the series: omega' = (550 (1,560 - 50) - P_rotor) / (J omega);
- before an event, and with the event input at rest, the run is the run without events bit
  for bit (the component multiplies by 1.0); events recompile nothing (the compile log);
- the schedule and the merged list against their definitions (time order, the first step at or
  after the event's time, the events a stopped flight did not reach left out).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from twinlift import Mission, compiled
from twinlift.errors import ConfigError, FailureKind
from twinlift.flight import events
from twinlift.io import plots

ROOT = Path(__file__).resolve().parents[1]
G = 32.174            # ft/s^2, standard gravity (twinlift/data/parameters.yaml g)
ELASTIC = {f"{n}{i}": v for i in (1, 2, 3, 4) for n, v in (("k", 200000.0), ("c", 2000.0))}  # examples/elastic_cables.yaml
# docs/engines.md "Numbers and sources": the drive train's inertia and one engine's rating
J = 1.10 * 4 * (1490.0 + 2 * 1.25 * 86.7)   # slug ft^2 (docs: "J = 7,510 slug ft^2")
ONE_ENGINE_HP, ACCESSORY_HP = 1560.0, 50.0


def _engine_hover(events_=(), end=1.6):
    """A hover of the paper's formation with the rotor speed a state and m4 = 450 slug, with a
    2-ft lift so the state moves."""
    return Mission.from_dict({"system": {"engines": {"model": "t700"}, "parameters": {"m4": 450.0}},
                              "mission": {"end_time_s": end,
                                          "segments": [{"channel": "height", "start_s": 0.0, "duration_s": end,
                                                        "target_ft": 2.0}],
                                          "events": list(events_)}})


@pytest.fixture(scope="module")
def engine_runs():
    base = _engine_hover().run()
    failed = _engine_hover([{"kind": "engine_failure", "time_s": 1.0, "helicopter": 1, "engine": 2}]).run()
    return base, failed


def test_engine_failure_recorded_and_nothing_changes_before_it(engine_runs):
    base, failed = engine_runs
    assert base.complete and failed.complete
    assert failed.summary["events"] == [{"kind": "engine_failure", "time_s": 1.0, "helicopter": 1, "engine": 2,
                                         "source": "mission.events[0]"}]
    assert base.summary["events"] == []
    a, b = base.series, failed.series
    before = a.t.values < 1.0
    # the same columns (the event state added last), bit for bit before the event
    common = list(a.columns)
    assert list(b.columns) == common + ["engines_out_1", "engines_out_2", "cable_intact_1", "cable_intact_2",
                                        "cable_intact_3", "cable_intact_4"]
    assert np.array_equal(a[common].values[before], b[common].values[before])
    assert np.array_equal(b.engines_out_1.values, np.where(before, 0.0, 1.0))
    assert np.all(b.engines_out_2.values == 0.0) and np.all(b.cable_intact_3.values == 1.0)
    assert np.all(b.P_avail_1.values[~before] == ONE_ENGINE_HP)   # one T700 at sea level, below 2,828
    assert np.all(b.P_avail_2.values == 2828.0)


def test_engine_failure_rotor_speed_follows_the_torque_balance():
    """In hover (the controls at their trim until the rotor slows), engine 2 of helicopter 1
    failing at 0.5 s: over each of the next 10 steps the rotor speed's change over dt against
    the torque balance by hand at the mean of the step's two ends (the integrator is Heun's,
    docs: the rows hold the rotors' power at each step's start; as the law starts to move
    the controls within the steps the agreement drops to 0.2 % after 0.5 s)."""
    run = Mission.from_dict({"system": {"engines": {"model": "t700"}, "parameters": {"m4": 450.0}},
                             "mission": {"end_time_s": 1.0, "events": [{"kind": "engine_failure", "time_s": 0.5,
                                                                        "helicopter": 1, "engine": 2}]}}).run()
    s = run.series
    dt = float(s.t.values[1] - s.t.values[0])
    om, p_rotor = s.omega_mr_1.values, (s.P_mr_1.values + s.P_tr_1.values) * 550.0   # ft lb/s
    assert np.all(om[s.t.values <= 0.5] == 27.0)          # in balance at the nominal speed until then
    k = np.flatnonzero(s.t.values >= 0.5)[:10]
    measured = (om[k + 1] - om[k]) / dt
    by_hand = [(550.0 * (ONE_ENGINE_HP - ACCESSORY_HP) - p_rotor[j]) / (J * om[j]) for j in (k, k + 1)]
    by_hand = 0.5 * (by_hand[0] + by_hand[1])
    assert np.all(by_hand < -3.0)                         # a deficit of about 1,100 hp: it falls fast
    np.testing.assert_allclose(measured, by_hand, rtol=1e-3)
    assert om[-1] < 27.0 - 1.0                            # helicopter 1's rotor slows by > 1 rad/s in 0.5 s
    assert abs(s.omega_mr_2.values[-1] - 27.0) < 1e-3     # helicopter 2's holds


def test_events_recompile_nothing(engine_runs):
    """Another event time and engine: the same compiled step (the compile log is empty)."""
    misses = len(compiled.LOG.misses)
    m = _engine_hover([{"kind": "engine_failure", "time_s": 0.3, "helicopter": 2, "engine": 1}], end=0.5)
    run = m.run()
    assert len(compiled.LOG.misses) == misses
    assert run.summary["events"][0]["helicopter"] == 2
    assert np.all(run.series.P_avail_2.values[run.series.t.values >= 0.3] == ONE_ENGINE_HP)


@pytest.mark.slow  # compiles an elastic step with events (about 13 s); the fast tier keeps the engine failure's torque balance and the schedule
def test_release_the_load_falls_freely():
    m = Mission.from_dict({"system": {"cables": "elastic", "parameters": ELASTIC},
                           "mission": {"end_time_s": 1.2, "time_step_s": 0.0025, "integrator": "rk4",
                                       # the bar bounces on its cables when the load goes: slack allowed
                                       "failure": {"min_tension_lb": -1},
                                       "events": [{"kind": "release", "time_s": 0.5}]}})
    run = m.run()
    assert run.complete, run.summary["stopped"]
    assert run.summary["events"] == [{"kind": "release", "time_s": 0.5, "cables": [3, 4],
                                      "source": "mission.events[0]"}]
    s = run.series
    t, dt = s.t.values, 0.0025
    after = t >= 0.5
    assert np.all(s.T3.values[after] == 0.0) and np.all(s.T4.values[after] == 0.0)
    assert np.all(s.T3.values[~after] > 10000.0)
    assert np.all(s.cable_intact_3.values == np.where(after, 0.0, 1.0))
    # the vertical acceleration (z down), central differences, from 0.01 s after the release
    k = np.flatnonzero((t >= 0.51) & (t <= 1.15))
    acc = {c: (s[c].values[k + 1] - 2 * s[c].values[k] + s[c].values[k - 1]) / dt ** 2 for c in ("x4", "y4", "z4")}
    slow = s.zd4.values[k] < 10.0                          # the first 0.3 s: drag small
    assert slow.sum() > 100
    np.testing.assert_allclose(acc["z4"][slow], G, rtol=1.5e-3)
    # Newton for the load alone: gravity plus its own aerodynamic force, nothing else
    np.testing.assert_allclose(acc["z4"], G + s.az4_aero.values[k], atol=2e-4)
    np.testing.assert_allclose(acc["x4"], s.ax4_aero.values[k], atol=2e-4)
    np.testing.assert_allclose(acc["y4"], s.ay4_aero.values[k], atol=2e-4)


@pytest.mark.slow  # compiles the elastic step with events and flies the example (about 12 s fresh); the fast tier keeps the engine failure on the shared runs and the schedule
def test_cable_break_example_stops_named_with_finite_series():
    run = Mission.from_yaml(ROOT / "examples" / "cable_break.yaml").run()
    st = run.summary["stopped"]
    assert not run.complete and st["kind"] in {k.value for k in FailureKind}
    assert st["time_s"] > 5.0
    assert "it followed cable_break (cable 1) at 5.00 s" in st["cause"]
    assert run.summary["events"] == [{"kind": "cable_break", "time_s": 5.0, "cables": [1],
                                      "source": "mission.events[0]"}]
    s = run.series
    assert np.all(np.isfinite(s.values))
    assert np.all(s.T1.values[s.t.values >= 5.0] == 0.0) and np.all(s.T1.values[s.t.values < 5.0] > 10000.0)


@pytest.mark.slow  # the must-show example flown and its files written (about 10 s); the fast tier keeps the engine failure on the shared runs
def test_engine_failure_example(tmp_path):
    """The must-show case: the paper's mission, m4 = 450 slug, an engine of helicopter 1 failing
    at 40 s (examples/engine_failure.yaml): recorded, helicopter 1's rotor slows, the run stops
    with a named kind (rotor_speed) or completes; the figure of rotor speeds and power."""
    run = Mission.from_yaml(ROOT / "examples" / "engine_failure.yaml").run()
    assert run.summary["events"][0] == {"kind": "engine_failure", "time_s": 40.0, "helicopter": 1, "engine": 1,
                                        "source": "mission.events[0]"}
    s = run.series
    om1 = s.omega_mr_1.values
    at = np.flatnonzero(s.t.values >= 40.0)[0]
    assert om1[-1] < om1[at] - 2.0 and np.all(np.diff(om1[at:]) < 0)
    if not run.complete:
        assert run.summary["stopped"]["kind"] == FailureKind.ROTOR_SPEED
        assert "it followed engine_failure (helicopter 1, engine 1) at 40.00 s" in run.summary["stopped"]["cause"]
    figs = run.figures()
    assert plots.DRIVE_FIGURE in figs
    names = plots.save({plots.DRIVE_FIGURE: figs[plots.DRIVE_FIGURE]}, tmp_path)
    assert (tmp_path / names[0]).stat().st_size > 10_000
    # the files of the run (twinlift-sim's route): the figure beside the paper's eight
    written = [p.name for p in run.save(tmp_path / "run", formats=["parquet"])]
    assert f"{plots.DRIVE_FIGURE}.png" in written and "fig05_load_x.png" in written
    assert (tmp_path / "run" / f"{plots.DRIVE_FIGURE}.png").stat().st_size > 10_000


# ---------------------------------------------------------------- the schedule and the list

class _E:
    def __init__(self, kind, time_s, **kw):
        self.kind, self.time_s = kind, time_s
        self.helicopter, self.engine, self.cable = kw.get("helicopter"), kw.get("engine"), kw.get("cable")

    def targets(self):
        from twinlift.config.schema import Event
        return Event(kind=self.kind, time_s=self.time_s, helicopter=self.helicopter, engine=self.engine,
                     cable=self.cable).targets()


def test_schedule_inputs_and_record():
    dt = 0.0125
    sch = events.Schedule([_E("release", 0.03), _E("engine_failure", 0.025, helicopter=2, engine=1)], dt)
    v = sch.inputs(np.arange(5))
    i = {n: k for k, n in enumerate(events.signals.EVENT_INPUTS)}
    # 0.025 s is step 2 exactly; 0.03 s acts from the next step that starts after it: step 3 (0.0375 s)
    assert v[i["engine_2_1"]].tolist() == [1, 1, 0, 0, 0]
    assert v[i["cable_3"]].tolist() == v[i["cable_4"]].tolist() == [1, 1, 1, 0, 0]
    assert v[i["engine_1_1"]].tolist() == v[i["cable_1"]].tolist() == [1] * 5
    cols = events.Schedule.columns(v)
    assert cols[1].tolist() == [0, 0, 1, 1, 1] and cols[4].tolist() == [1, 1, 1, 0, 0]
    rec = sch.record(5)
    assert [e["kind"] for e in rec] == ["engine_failure", "release"]
    assert rec[1]["time_s"] == pytest.approx(0.0375) and rec[1]["requested_time_s"] == 0.03
    assert "requested_time_s" not in rec[0]
    assert [e["kind"] for e in sch.record(3)] == ["engine_failure"]   # the release was not reached


def test_merge():
    a = [{"kind": "engine_failure", "time_s": 40.0}]
    b = [{"kind": "lift_off", "time_s": 3.5}, {"kind": "touchdown", "time_s": 40.0}]
    assert [e["kind"] for e in events.merge(a, b)] == ["lift_off", "engine_failure", "touchdown"]
    assert events.merge() == []
    for bad in ([{"kind": "x"}], [{"time_s": 1.0}], [{"kind": "x", "time_s": math.nan}], ["x"]):
        with pytest.raises(ConfigError, match="events: expected dicts with kind"):
            events.merge(bad)


def test_replay_page_data_has_the_events(engine_runs):
    """The replay's data (twinlift.io.view.build) carries summary.json's events with a label
    the page shows (the page itself: docs/view.md, checked by hand in Chromium)."""
    from twinlift.io import view
    _, run = engine_runs
    data = view.build(run.series, run.summary, cfg=run.mission.config)
    assert data["events"] == [{"kind": "engine_failure", "time_s": 1.0, "label": "engine_failure, helicopter 1 engine 2"}]
    bad = dict(run.summary, events=[{"kind": "x"}])
    with pytest.raises(ConfigError, match="summary.json: events: expected a list"):
        view.build(run.series, bad, cfg=run.mission.config)
    assert "events: engine_failure at t = 1.000 s" in run.text()
