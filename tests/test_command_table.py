"""mission.commands: a command history from a file (twinlift.command_table).

References: the same quintics as segments (Eq. 62), evaluated by twinlift.commands, flown
by the same compiled step (a run within 1e-9 of the segments' run); polynomials that the
interpolants reproduce by construction (a quintic Hermite piece is any polynomial of
degree <= 5 given its ends' values and two derivatives; a C2 cubic spline whose breaks
are the rows is any C2 piecewise cubic with those breaks); the checks' one-line messages.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from conftest import BIN
from twinlift import ConfigError, Mission, compiled
from twinlift.control import commands
from twinlift.control.command_table import CommandTable, quintic_hermite, write_csv

#: a short mission with both kinds of segment: a lift, then part of the paper's move
SHORT = {"mission": {"end_time_s": 20.0,
                     "segments": [{"channel": "height", "start_s": 0, "duration_s": 6, "target_ft": 25},
                                  {"channel": "xbar", "start_s": 6, "duration_s": 14, "target_ft": 300}]}}


def _doc(extra=None, **mission):
    d = {"mission": dict(SHORT["mission"])}
    d["mission"].update(mission)
    if extra:
        d.update(extra)
    return d


def _table_of_segments(path, t, rates=True):
    segs = Mission.from_dict(_doc()).segments()
    cols = {}
    for ch in ("xbar", "height"):
        x, v, a, _ = commands.channel_commands(t, segs, ch)
        cols[f"{ch}_ft"] = x
        if rates:
            cols[f"{ch}_fps"], cols[f"{ch}_fps2"] = v, a
    write_csv(path, t, cols)
    return {k: None for k in cols}


def test_the_quintic_as_a_table_flies_the_segments_run(tmp_path):
    """The segments' quintics sampled at the step times with their rates: the same run."""
    ref = Mission.from_dict(_doc()).run()
    t = np.arange(0, 1601) * 0.0125
    cols = _table_of_segments(tmp_path / "cmd.csv", t)
    m = Mission.from_dict(_doc(segments=[], commands={"file": "cmd.csv", "columns": cols}), base_dir=tmp_path)
    run = m.run()
    assert run.complete and ref.complete
    a, b = ref.flight.data, run.flight.data
    assert a.shape == b.shape
    assert np.max(np.abs(a - b)) <= 1e-9


def test_a_table_from_a_yaml_file_is_relative_to_it(tmp_path):
    t = np.arange(0, 1601) * 0.0125
    (tmp_path / "sub").mkdir()
    cols = _table_of_segments(tmp_path / "sub" / "cmd.csv", t)
    import yaml
    (tmp_path / "sub" / "m.yaml").write_text(yaml.safe_dump(_doc(segments=[], commands={"file": "cmd.csv",
                                                                                          "columns": cols})))
    m = Mission.from_yaml(tmp_path / "sub" / "m.yaml")
    assert set(m.command_table.channels) == {"xbar", "height"}


def test_changing_the_file_recompiles_nothing(tmp_path):
    t = np.arange(0, 1601) * 0.0125
    cols = _table_of_segments(tmp_path / "cmd.csv", t)
    doc = _doc(segments=[], commands={"file": "cmd.csv", "columns": cols})
    Mission.from_dict(doc, base_dir=tmp_path).prepare()
    x = 1.2 * commands.channel_commands(t, Mission.from_dict(_doc()).segments(), "xbar")[0]
    write_csv(tmp_path / "cmd.csv", t, {"xbar_ft": x, "height_ft": np.zeros_like(t)})
    misses = len(compiled.LOG.misses)
    run = Mission.from_dict(_doc(segments=[], commands={"file": "cmd.csv", "columns": {"xbar_ft": None,
                                                                                       "height_ft": None}}),
                            base_dir=tmp_path).run()
    assert len(compiled.LOG.misses) == misses
    assert run.complete
    assert run.series["xbar_c"].iloc[-1] - run.series["xbar_c"].iloc[0] == pytest.approx(360.0, abs=1e-9)


def test_a_table_beside_segments_adds_its_channels(tmp_path):
    """xbar from the file, height from its segment: the run of both segments."""
    ref = Mission.from_dict(_doc()).run()
    t = np.arange(0, 1601) * 0.0125
    segs = Mission.from_dict(_doc()).segments()
    x, v, a, _ = commands.channel_commands(t, segs, "xbar")
    write_csv(tmp_path / "x.csv", t, {"xbar_ft": x, "xbar_fps": v, "xbar_fps2": a})
    m = Mission.from_dict(_doc(segments=[SHORT["mission"]["segments"][0]],
                               commands={"file": "x.csv", "columns": {"xbar_ft": None, "xbar_fps": None,
                                                                      "xbar_fps2": None}}), base_dir=tmp_path)
    assert np.max(np.abs(m.run().flight.data - ref.flight.data)) <= 1e-9


def test_quintic_hermite_reproduces_polynomials_of_degree_five():
    rng = np.random.default_rng(3)
    c = rng.normal(size=6)
    p = np.polynomial.Polynomial(c)
    t = np.sort(rng.uniform(-2, 3, 9))
    pp = quintic_hermite(t, p(t), p.deriv(1)(t), p.deriv(2)(t))
    s = np.linspace(t[0], t[-1], 400)[:-1]  # at the last row itself the piece beyond it (degree 2) answers
    for k in range(4):
        assert np.max(np.abs(pp(s, k) - p.deriv(k)(s))) <= 1e-9 * max(1.0, np.max(np.abs(p.deriv(k)(s))))
    for k in range(3):  # at the rows: the given numbers themselves
        assert np.max(np.abs(pp(t, k) - p.deriv(k)(t))) <= 1e-12 * np.max(np.abs(p.deriv(k)(t)))


def test_the_spline_reproduces_a_c2_piecewise_cubic_with_breaks_at_rows():
    """Jerk constant on each of 7 intervals from rest (the optimizer's commands): the file's
    values alone, with ends at rest, give the same curve, rates and accelerations."""
    from twinlift.optimal.profile import Profile
    rng = np.random.default_rng(5)
    w = rng.normal(size=7) * 1e3
    from twinlift.optimal.profile import end_map
    M = end_map(7)
    w -= np.linalg.pinv(M) @ (M @ w - np.array([120.0, 0.0, 0.0]))
    prof = Profile(30.0, {"xbar": w}, {"xbar": 120.0})
    rows = prof.rows(3, 0.0, 30.0)
    x = prof.at(rows, "xbar")[0]
    tab = CommandTable.from_arrays(rows, {"xbar": x}, ends="rest")
    s = np.linspace(0, 29.999, 997)
    ref = prof.at(s, "xbar")
    got = tab.channel(s, "xbar")
    for k in range(3):
        assert np.max(np.abs(got[k] - ref[k])) <= 1e-9 * max(1.0, np.max(np.abs(ref[k])))


def test_a_quintic_without_rates_is_within_the_splines_accuracy(tmp_path):
    """Without rate columns the cubic spline smooths the quintics' jerk steps: the run stays
    within 1e-3 ft of the segments' (the figure docs/mission.md gives)."""
    ref = Mission.from_dict(_doc()).run()
    t = np.arange(0, 1601) * 0.0125
    cols = _table_of_segments(tmp_path / "cmd.csv", t, rates=False)
    run = Mission.from_dict(_doc(segments=[], commands={"file": "cmd.csv", "columns": cols}), base_dir=tmp_path).run()
    for c in ("x4", "y4", "z4"):
        assert np.max(np.abs(run.series[c] - ref.series[c])) < 1e-3


@pytest.mark.parametrize("setup, columns, extra, message", [
    (None, {"xbar_ft": None}, {}, r"mission\.commands\.file: expected an existing file, got '.*nowhere\.csv' \(not found\)"),
    ("t_s,xbar_ft\n0,0\n10,1\n30,2\n", {"xbar_fx": None}, {},
     r"mission\.commands\.columns\.xbar_fx: expected a channel key .*did you mean 'xbar_ft'"),
    ("t_s,xbar_ft\n0,0\n10,1\n30,2\n", {"xbar_ft": "x"}, {},
     r"mission\.commands\.columns: expected a column 'x' in '.*cmd\.csv', got the columns t_s, xbar_ft"),
    ("t_s,xbar_ft\n0,0\n10,one\n30,2\n", {"xbar_ft": None}, {},
     r"expected finite numbers in column 'xbar_ft' of '.*cmd\.csv', got 'one' at row 2"),
    ("t_s,xbar_ft\n0,0\n10,nan\n30,2\n", {"xbar_ft": None}, {}, r"expected finite numbers in column 'xbar_ft'"),
    ("t_s,xbar_ft\n0,0\n10,1\n10,2\n30,3\n", {"xbar_ft": None}, {},
     r"mission\.commands\.time_column: expected strictly increasing times in column 't_s' of '.*cmd\.csv', "
     r"got 10 s after 10 s at row 3"),
    ("t_s,xbar_ft\n1,0\n10,1\n30,2\n", {"xbar_ft": None}, {}, r"expected the first time at or before 0 s"),
    ("t_s,xbar_ft\n0,0\n10,1\n19.5,2\n", {"xbar_ft": None}, {},
     r"mission\.commands\.file: expected times up to mission\.end_time_s = 20 s in '.*cmd\.csv' \(a history "
     r"shorter than the mission\), got the last at 19\.5 s"),
    ("t_s,xbar_ft\n0,0\n30,2\n", {"xbar_fps": None, "xbar_fps2": None}, {},
     r"mission\.commands\.columns: expected at least one channel key"),
    ("t_s,xbar_ft\n0,0\n30,2\n", {"xbar_ft": None, "xbar_fps": None}, {},
     r"mission\.commands\.columns\.xbar_fps: expected both rates xbar_fps and xbar_fps2 of xbar_ft"),
    ("t_s,xbar_ft\n0,0\n30,2\n", {"xbar_ft": None}, {"segments": [{"channel": "xbar", "start_s": 0, "duration_s": 5,
                                                                     "target_ft": 1}]},
     r"mission\.segments\[0\]: expected no 'xbar' segment: mission\.commands gives that channel"),
    ("\x00\x01garbage", {"xbar_ft": None}, {}, r"mission\.commands\.(file|columns): expected"),
])
def test_bad_command_files_are_one_line_errors(tmp_path, setup, columns, extra, message):
    name = "nowhere.csv" if setup is None else "cmd.csv"
    if setup is not None:
        (tmp_path / name).write_text(setup)
    doc = _doc(segments=[], commands={"file": name, "columns": columns})
    doc["mission"].update(extra)
    with pytest.raises(ConfigError, match=message) as err:
        Mission.from_dict(doc, "m.yaml", base_dir=tmp_path)
    assert "\n" not in str(err.value) and str(err.value).startswith("m.yaml: mission.")


def test_a_parquet_table(tmp_path):
    import pandas as pd
    t = np.linspace(0, 20, 81)
    pd.DataFrame({"time": t, "h": 10 * np.sin(np.pi * t / 40) ** 2}).to_parquet(tmp_path / "c.parquet")
    m = Mission.from_dict(_doc(segments=[], commands={"file": "c.parquet", "time_column": "time",
                                                      "columns": {"height_ft": "h"}}), base_dir=tmp_path)
    d, v, a, _ = m.command_table.channel(np.array([10.0]), "height")
    assert d[0] == pytest.approx(5.0, rel=1e-3)


@pytest.mark.slow
def test_twinlift_sim_refuses_a_missing_commands_file(tmp_path):
    import yaml
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(_doc(segments=[], commands={"file": "gone.csv",
                                                                                "columns": {"xbar_ft": None}})))
    r = subprocess.run([str(BIN / "twinlift-sim"), str(tmp_path / "m.yaml"), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "mission.commands.file: expected an existing file" in r.stderr
    assert not (tmp_path / "o").exists()

