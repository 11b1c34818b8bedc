"""Run-time failures (twinlift.flight.monitor) and trim failures, forced on purpose.

A run that leaves the conditions the model is valid for stops at the first offending step
with exit status 4 and one line naming the time and the cause; timeseries.csv (up to and
including that step), trim.json and summary.json ("complete": false, "stopped": {...}) are
written. A failed trim exits with status 3, reports each equation's residual, the controls
at or beyond their limits and what to try, and writes nothing.

The missions are short and use the default plant configuration (compiled once, cached);
only the elastic-cable case needs a second one.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from twinlift.io import results
from twinlift.cli import sim

BIN = Path(sys.executable).parent
HOLD = "mission:\n  end_time_s: 2\noutput:\n  figures: false\n"
MOVE = """\
mission:
  end_time_s: 4
  segments:
    - {channel: ybar, start_s: 0, duration_s: 4, target_ft: 100}
    - {channel: xbar, start_s: 0, duration_s: 4, target_ft: 100}
output:
  figures: false
"""
#: the stop of an envelope failure names the saturation that preceded it, if any (issue 13)
SATURATED_FIRST = r"(; the controls had been saturated since t = \S+ s \(\w+ at its (upper|lower) limit first\))?"
LINE = re.compile(r"^twinlift-sim: run stopped at t = (?P<t>\d+\.\d{4}) s: (?P<cause>.+); results up to "
                  r"then are in out \(summary\.json: complete = false\)$")


def _strict_json(path: Path):
    def no_constants(name):
        raise AssertionError(f"{path.name}: {name} is not JSON")
    return json.loads(path.read_text(), parse_constant=no_constants)


def fly(tmp_path, monkeypatch, capsys, text, sets):
    monkeypatch.chdir(tmp_path)
    Path("mission.yaml").write_text(text)
    argv = ["mission.yaml", "--out", "out", "--quiet", "--no-figures"]
    for s in sets:
        argv += ["--set", s]
    rc = sim.main(argv)
    return rc, capsys.readouterr()


def check_stopped(tmp_path, rc, cap, kind, cause_pattern):
    """Exit 4, one line (time + cause), the three files, the flag, the CSV ending at the stop."""
    assert "Traceback" not in cap.err
    lines = [x for x in cap.err.splitlines() if not x.startswith("twinlift-sim: warning: ")]
    assert len(lines) == 1, cap.err
    m = LINE.match(lines[0])
    assert m, lines[0]
    assert re.fullmatch(cause_pattern, m["cause"]), m["cause"]
    assert rc == 4
    out = tmp_path / "out"
    assert sorted(p.name for p in out.iterdir()) == [".twinlift-files.json", "summary.json", "timeseries.csv",
                                                     "timeseries.parquet", "trim.json"]
    summary = _strict_json(out / "summary.json")
    _strict_json(out / "trim.json")
    assert summary["complete"] is False
    stopped = summary["stopped"]
    assert stopped["kind"] == kind
    assert stopped["cause"] == m["cause"]
    t_stop = float(m["t"])
    assert stopped["time_s"] == pytest.approx(t_stop, abs=1e-4)
    state = stopped["last_good_state_internal_units"]
    assert len(state) == 48 and all(isinstance(v, float) and math.isfinite(v) for v in state.values())
    assert stopped["last_good_time_s"] <= stopped["time_s"]
    csv = results.read_csv(out / "timeseries.csv")
    assert csv["t"][-1] == pytest.approx(stopped["time_s"], abs=1e-9)  # ends at the stop ...
    dt = summary["mission"]["time_step_s"]
    assert np.allclose(np.diff(csv["t"]), dt) if csv["t"].size > 1 else True  # ... with no gap
    assert summary["steps"] == csv["t"].size
    return summary, csv


def test_cable_length_residual(tmp_path, monkeypatch, capsys):
    rc, cap = fly(tmp_path, monkeypatch, capsys, HOLD, ["mission.failure.max_length_error_ft=1e-30"])
    check_stopped(tmp_path, rc, cap, "length_error",
                  r"cable-length residual \S+ ft \(cable [1-4]\) above failure\.max_length_error_ft = 1e-30 ft")


def test_rank_loss_of_D(tmp_path, monkeypatch, capsys):
    rc, cap = fly(tmp_path, monkeypatch, capsys, HOLD, ["mission.failure.min_singular_value=1e6"])
    summary, csv = check_stopped(tmp_path, rc, cap, "rank",
                                 r"D lost rank: smallest singular value \S+ below "
                                 r"failure\.min_singular_value = 1e\+06")
    assert csv["sigma_min_D"][-1] < 1e6


def test_saturation_held_too_long(tmp_path, monkeypatch, capsys):
    """Tight tail-rotor limits (the trim, 28.8 deg, is inside) and 0.25 s of saturation allowed."""
    rc, cap = fly(tmp_path, monkeypatch, capsys, MOVE,
                  ["system.limits_deg.theta0TR=[-12, 29.2]", "mission.failure.max_saturation_s=0.25"])
    summary, csv = check_stopped(tmp_path, rc, cap, "saturation",
                                 r"controls saturated for \S+ s, longer than failure\.max_saturation_s = "
                                 r"0\.25 s \(.*at its (upper|lower) limit.*\)")
    sat = np.any([csv[f"sat_{c}"] != 0 for c in results.CONTROL_COLS], axis=0)
    dt = summary["mission"]["time_step_s"]
    n = int(round(0.25 / dt)) + 1
    assert sat[-n:].all()                     # saturated over the last 0.25 s ...
    assert csv["t"][-1] > 0.25 - 1e-9         # ... and it took that long to stop


def test_attitude_beyond_envelope(tmp_path, monkeypatch, capsys):
    rc, cap = fly(tmp_path, monkeypatch, capsys, MOVE, ["mission.failure.max_attitude_deg=8"])
    summary, csv = check_stopped(tmp_path, rc, cap, "attitude",
                                 r"(roll phi|pitch theta)[12] of helicopter [12] = \S+ deg beyond "
                                 r"failure\.max_attitude_deg = 8 deg \(outside the model's envelope\)"
                                 + SATURATED_FIRST)
    att = np.max([np.abs(csv[k]) for k in ("phi1", "theta1", "phi2", "theta2")], axis=0)
    assert att[-1] > 8 and np.all(att[:-1] <= 8)   # the first step beyond, not later
    assert csv["t"][-1] > 0.1


def test_speed_beyond_envelope(tmp_path, monkeypatch, capsys):
    rc, cap = fly(tmp_path, monkeypatch, capsys, MOVE, ["mission.failure.max_airspeed_kt=10"])
    summary, csv = check_stopped(tmp_path, rc, cap, "airspeed",
                                 r"helicopter [12] speed \S+ kt beyond failure\.max_airspeed_kt = 10 kt "
                                 r"\(outside the model's envelope\)" + SATURATED_FIRST)
    kt = 1.6878098571
    v = np.max([np.sqrt(csv[f"xd{i}"] ** 2 + csv[f"yd{i}"] ** 2 + csv[f"zd{i}"] ** 2) for i in (1, 2)],
               axis=0) / kt
    assert v[-1] > 10 and np.all(v[:-1] <= 10)
    assert csv["t"][-1] > 0.5


def _prepared(text: str, tmp_path):
    from twinlift import Mission
    (tmp_path / "m.yaml").write_text(text)
    return Mission.from_yaml(tmp_path / "m.yaml").prepare()


def test_non_finite_state(tmp_path):
    """A load with (almost) no roll inertia blows the closed loop up within a few steps. The
    value lies outside the parameters' validated range, so it is put into the prepared
    set-up directly: the run-time check must still catch what validation cannot foresee."""
    from twinlift.flight.fly import fly as fly_setup
    from twinlift import signals
    setup = _prepared(HOLD, tmp_path)
    setup.plant_parameters[signals.PARAMS.index("Ixx4")] = 1e-30
    flight = fly_setup(setup)
    assert not flight.complete and flight.failure.kind == "non_finite"
    assert re.fullmatch(r"non-finite state or control \(the closed loop diverged\): .+", flight.failure.cause)
    states = flight.data[:, 1:1 + signals.NX]
    assert not np.all(np.isfinite(states[-1]))                # the offending step is kept ...
    assert np.all(np.isfinite(states[:-1]))                   # ... and it is the first one
    assert flight.data[-1, 0] > 0


def test_non_finite_D_of_the_controller_model(tmp_path):
    """A controller model with a weightless helicopter: D is not finite (used to crash in the SVD)."""
    from twinlift.flight.fly import fly as fly_setup
    from twinlift import signals
    setup = _prepared(HOLD, tmp_path)
    setup.controller_parameters[signals.PARAMS.index("m1")] = 1e-308
    flight = fly_setup(setup)
    assert flight.failure.kind == "non_finite" and flight.failure.cause.endswith("D")


@pytest.mark.slow
def test_elastic_cable_goes_slack(tmp_path, monkeypatch, capsys):
    """Elastic cables with a tension bound no cable meets (the model assumes taut cables)."""
    rc, cap = fly(tmp_path, monkeypatch, capsys, HOLD,
                  ["system.cables=elastic", "mission.failure.min_tension_lb=1e9"])
    summary, csv = check_stopped(tmp_path, rc, cap, "slack",
                                 r"cable [1-4] went slack: tension \S+ lb at or below failure\.min_tension_lb = "
                                 r"1e\+09 lb \(the elastic model assumes taut cables\)")
    assert min(csv[f"T{i}"][-1] for i in (1, 2, 3, 4)) <= 1e9


@pytest.mark.slow
def test_run_failure_through_the_console_script(tmp_path):
    (tmp_path / "mission.yaml").write_text(HOLD)
    r = subprocess.run([str(BIN / "twinlift-sim"), "mission.yaml", "--out", "out", "--quiet",
                        "--set", "mission.failure.min_singular_value=1e6"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 4
    assert "Traceback" not in r.stderr
    assert LINE.match(r.stderr.strip().splitlines()[-1])
    assert "[INCOMPLETE]" in r.stdout
    assert _strict_json(tmp_path / "out" / "summary.json")["complete"] is False


# ---------------------------------------------------------------- trim failures

def test_trim_failure_reports_and_writes_nothing(tmp_path, monkeypatch, capsys):
    """The helicopters cannot lift a 32-million-pound load: the report names each residual
    and the controls at limits, and the folder (--overwrite) is left exactly as it was: its
    files were not written by twinlift, so they are never touched (issue 11, defect 1)."""
    out = tmp_path / "out"
    out.mkdir()
    for name in ("timeseries.csv", "summary.json", "trim.json"):
        (out / name).write_text("stale\n")
    monkeypatch.chdir(tmp_path)
    Path("mission.yaml").write_text(HOLD)
    rc = sim.main(["mission.yaml", "--out", "out", "--overwrite", "--set", "m4=9e4"])
    cap = capsys.readouterr()
    assert rc == 3
    assert "Traceback" not in cap.err
    lines = cap.err.splitlines()
    assert lines[0].startswith("twinlift-sim: mission.yaml: the trim failed: ")
    assert next(ln for ln in lines if ln.startswith("  controls (deg): theta01 = "))
    limits = next(ln for ln in lines if ln.startswith("  at or beyond their limits: "))
    assert re.search(r"theta01 = \S+ deg \(limits 13, 29\)", limits)
    tries = next(ln for ln in lines if ln.startswith("  try: "))
    assert "lighter load" in tries
    assert cap.out == ""
    assert sorted(p.name for p in out.iterdir()) == ["summary.json", "timeseries.csv", "trim.json"]
    assert all((out / n).read_text() == "stale\n" for n in ("timeseries.csv", "summary.json", "trim.json"))


def test_unconverged_trim_reports_each_residual():
    """A trim that does not converge (air 1e-9 slug/ft^3: no lift at any pitch) names the
    residual of each of its twelve equations."""
    from twinlift.model import params
    from twinlift.model.structure import Structure
    from twinlift.flight import trim
    from twinlift.errors import TrimError
    with pytest.raises(TrimError) as err:
        trim.trim(Structure(), params.defaults(), 1e-9)
    res = next(ln for ln in err.value.report().splitlines() if ln.startswith("  residual of each equation"))
    for eq in ("xdd1", "ydd1", "zdd1", "pd1", "qd1", "rd1", "xdd2", "ydd2", "zdd2", "pd2", "qd2", "rd2"):
        assert re.search(rf"\b{eq} = \S+", res), eq


def test_trim_failure_leaves_no_folder(tmp_path, monkeypatch, capsys):
    rc, cap = fly(tmp_path, monkeypatch, capsys, HOLD, ["m4=9e4"])
    assert rc == 3
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_trim_failure_console_scripts(tmp_path):
    (tmp_path / "mission.yaml").write_text(HOLD)
    for cmd in (["twinlift-sim", "mission.yaml", "--out", "out"], ["twinlift-trim", "mission.yaml"]):
        r = subprocess.run([str(BIN / cmd[0]), *cmd[1:], "--set", "m4=9e4"], cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 3, r.stderr
        assert "Traceback" not in r.stderr
        assert r.stderr.startswith(f"{cmd[0]}: mission.yaml: the trim failed: ")
        assert "controls (deg)" in r.stderr and "at or beyond their limits" in r.stderr
        assert "  try: " in r.stderr
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------- the checks' registry

def _chunk(n=10, cables="inelastic", **limits):
    """A hand-made chunk of n calm steps at the trim of nothing (all zeros, D of rank 8), and
    a monitor over a stand-in setup: the checks read only these fields."""
    from types import SimpleNamespace

    from twinlift import signals
    from twinlift.config.schema import Failure
    from twinlift.flight.monitor import Monitor
    from twinlift.model.structure import Plant, Structure
    setup = SimpleNamespace(cfg=SimpleNamespace(mission=SimpleNamespace(failure=Failure(**limits))),
                            gains={"K_P": np.ones(signals.NY)}, trim=SimpleNamespace(x=np.zeros(signals.NX)),
                            structure=Structure(Plant(cables)), dt=0.0125)
    out = {"u": np.zeros((signals.NU, n)), "sigma_min": np.ones(n), "length_error": np.zeros((4, n)),
           "T": np.full((4, n), 5000.0), "power": np.full((4, n), 550.0 * 100), "saturated": np.zeros((signals.NU, n))}
    return Monitor(setup), np.arange(n) * 0.0125, np.zeros((signals.NX, n)), out, np.zeros((signals.NY, n))


def test_every_failure_kind_has_one_check_tried_in_the_kinds_order():
    """The registry of flight/monitor.py has one check per FailureKind (the enum is the
    vocabulary of summary.json stopped.kind and of a campaign row's failure_kind), and a
    FailureKind reads as its plain string in comparisons, f-strings and JSON."""
    from twinlift.errors import FailureKind
    from twinlift.flight import monitor
    assert list(monitor.CHECKS) == list(FailureKind)
    assert FailureKind.POWER == "power" and f"{FailureKind.RANK}" == "rank" and str(FailureKind.SLACK) == "slack"
    assert json.dumps({"kind": FailureKind.HEADING}) == '{"kind": "heading"}'
    with pytest.raises(ValueError):
        monitor.check(FailureKind.RANK)(lambda c: None)  # a second check of one kind


def test_the_first_failing_step_wins_and_on_one_step_the_earlier_kind():
    """Power beyond its bound from step 6, roll beyond 45 deg from step 4: the attitude stops
    the chunk (earlier step); both from step 4: attitude again (it comes before power in
    FailureKind); nothing beyond its bound: no stop. The causes are the monitor's lines."""
    from twinlift import signals
    mon, t, X, out, yc = _chunk(max_power_hp=500)
    assert mon.check(t, X, out, yc) == (None, None, None)
    out["power"][0, 6:] = 550.0 * 600
    X[signals.ATTITUDES[0], 4:] = np.radians(50.0)
    k, cause, kind = mon.check(t, X, out, yc)
    assert (k, kind) == (4, "attitude") and "failure.max_attitude_deg = 45 deg" in cause
    out["power"][0, 4:] = 550.0 * 600
    assert mon.check(t, X, out, yc)[::2] == (4, "attitude")
    X[signals.ATTITUDES[0], :] = 0.0
    k, cause, kind = mon.check(t, X, out, yc)
    assert (k, kind) == (4, "power") and cause.startswith("helicopter 1 needs 700 hp, beyond failure.max_power_hp")


def test_a_saturation_run_carries_across_chunks():
    """A control held at its upper limit over two chunks of 5 steps of 0.0125 s, with
    max_saturation_s = 0.08 s: the first chunk (0.0625 s saturated) does not stop; the second
    stops at its 2nd step, the run's 7th (7 x 0.0125 = 0.0875 s > 0.08 s), naming the control."""
    mon, t, X, out, yc = _chunk(n=5, max_saturation_s=0.08)
    out["saturated"][0, :] = 1.0
    assert mon.check(t, X, out, yc)[0] is None                 # 5 steps: 0.0625 s
    k, cause, kind = mon.check(t + 5 * 0.0125, X, out, yc)
    assert (k, kind) == (1, "saturation")                       # step 7 of the run: 0.0875 s
    assert "controls saturated for 0.0875 s" in cause and "theta0_1 at its upper limit" in cause
