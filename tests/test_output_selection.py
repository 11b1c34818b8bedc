"""output.columns, output.rate_hz, output.precision (issue 29): what of a run's series the
files hold. The reference is the run's own series in memory (every step, every column,
float64): the files must be exactly its rows 0, k, 2k, ... plus its last row, its chosen
columns, and its values rounded to float32 when asked; the run (scorecard, Run.series)
keeps every step."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from conftest import BIN, EX, LIFT

# 1.0125 s at 0.0125 s: 81 steps, rows 0 ... 81; at 10 Hz (every 8th step) the last row
# (81) is off the grid, so it must be written on its own
SHORT = ["mission.end_time_s=1.0125",
         "mission.segments=[{channel: height, start_s: 0, duration_s: 1, target_ft: 2}]"]


def _expected_rows(n: int, k: int) -> np.ndarray:
    return np.array(sorted(set(range(0, n, k)) | {n - 1}))


@pytest.fixture(scope="module")
def short_run():
    from twinlift import Mission
    m = Mission.from_yaml(EX / "paper_mission.yaml",
                          SHORT + ["output.rate_hz=10", "output.columns=[state, tensions, T1, x4]"])
    return m.run()


def test_the_files_hold_every_kth_row_and_the_last(short_run, tmp_path):
    from twinlift.io import results
    run = short_run
    assert run.data.shape[0] == 82 and run.series.shape[0] == 82   # the run keeps every step
    run.save(tmp_path / "r", figures=False)
    csv = results.read_csv(tmp_path / "r" / "timeseries.csv")
    names = ["t"] + list(results.STATE_COLS) + ["T1", "T2", "T3", "T4"]   # series order, t first
    assert list(csv) == names
    rows = _expected_rows(82, 8)
    assert rows[-1] == 81 and rows[-2] == 80
    full = run.data
    for n in names:
        k = run.flight.columns.index(n)
        assert np.array_equal(csv[n], full[rows, k]), n   # repr() round-trips float64 exactly
    import pandas as pd
    df = pd.read_parquet(tmp_path / "r" / "timeseries.parquet")
    assert list(df.columns) == names and len(df) == len(rows)
    assert np.array_equal(df["x4"].to_numpy(), full[rows, run.flight.columns.index("x4")])
    assert df.attrs["units"]["T1"] == "lb"


@pytest.mark.parametrize("background", [False, True])
def test_a_stream_in_chunks_of_any_size_writes_what_the_whole_series_selects(tmp_path, background):
    """The CSV writer sees the flight chunk by chunk: its selection of a stream must be the
    selection of the whole (the grid counts rows across chunks; a held last row is written
    at close and dropped when a row follows; an empty block keeps it held). background: the
    child process fed by the sender thread, as twinlift-sim writes."""
    from twinlift.io import results
    names = results.columns()
    rng = np.random.default_rng(3)
    data = rng.normal(size=(203, len(names)))
    data[:, 0] = np.arange(203) * 0.0125
    for stride in (1, 3, 8, 203, 500):
        sel = results.Selection(names, ("t", "x4", "T3"), stride)
        w = results.CsvWriter(tmp_path / f"s{stride}.csv", background=background, select=sel)
        start = 0
        for size in (1, 7, 8, 0, 50, 1, 64, 72, 0):   # sums to 203, an empty block last
            w.write(data[start:start + size])
            start += size
        assert start == 203
        w.close()
        got = np.loadtxt(tmp_path / f"s{stride}.csv", delimiter=",", skiprows=1, ndmin=2)
        idx = [names.index(n) for n in ("t", "x4", "T3")]
        want = data[_expected_rows(203, stride)][:, idx]
        assert np.array_equal(got, want), stride
        again = results.Selection(names, ("t", "x4", "T3"), stride).apply(data)
        assert np.array_equal(again, want)


def test_float32_files_hold_the_float32_of_each_value(tmp_path):
    from twinlift.io import results
    import pyarrow.parquet as pq
    names = results.columns()
    data = np.random.default_rng(5).normal(scale=1e3, size=(40, len(names)))
    sel = results.Selection(names, None, 1, "float32")
    w = results.CsvWriter(tmp_path / "a.csv", background=True, select=sel)   # the child process too
    w.write(data[:17])
    w.write(data[17:])
    w.close()
    back = np.loadtxt(tmp_path / "a.csv", delimiter=",", skiprows=1, dtype=np.float32)
    assert np.array_equal(back, data.astype(np.float32))      # 9 digits round-trip binary32
    results.write_parquet(tmp_path / "a.parquet", data, select=sel)
    t = pq.read_table(tmp_path / "a.parquet")
    assert str(t.schema.field("x4").type) == "float"
    assert np.array_equal(t.column("x4").to_numpy(), data[:, names.index("x4")].astype(np.float32))


def test_the_paper_mission_at_10_hz_has_1121_rows(paper_run):
    """112 s at 80 Hz: 8,961 rows; every 8th from t = 0 to t = 112 s: 1,121."""
    from twinlift.io import results
    sel = results.Selection.of(paper_run.mission.with_overrides({"output.rate_hz": 10}).config.output,
                               paper_run.flight.columns, paper_run.setup.dt)
    out = sel.apply(paper_run.data)
    assert paper_run.data.shape[0] == 8961 and out.shape[0] == 1121
    assert out[-1, 0] == pytest.approx(112.0) and np.allclose(np.diff(out[:, 0]), 0.1)


@pytest.mark.parametrize("setting, message", [
    ("output.columns=[state, tensoins]",
     "output.columns[1]: expected a group (time, state, tensions, controls, commands, outputs, "
     "output_commands, flapping, sas, outer, load_aero, health, saturation, air, power, drive, "
     "measured, events, ground) or a column name of the series (did you mean 'tensions'?), got 'tensoins'"),
    ("output.columns=[omega_mr_1]",
     "output.columns[0]: expected a column this mission's series has: 'omega_mr_1' is written only "
     "with system.engines (model other than none)"),
    ("output.columns=[measured]",
     "output.columns[0]: expected a column this mission's series has: 'measured' is written only "
     "with mission.sensors"),
    ("output.columns=[cable_intact_3]",
     "output.columns[0]: expected a column this mission's series has: 'cable_intact_3' is written only "
     "with mission.events"),
    ("output.columns=[contact_N]",
     "output.columns[0]: expected a column this mission's series has: 'contact_N' is written only "
     "with system.ground"),
    ("output.rate_hz=30",
     "output.rate_hz: with mission.time_step_s = 0.0125 s: expected a rate that divides the step rate 80 Hz"),
    ("output.rate_hz=0", "output.rate_hz: expected a number > 0"),
    ("output.precision=float16", "output.precision: expected one of"),
])
def test_bad_output_keys_are_refused_in_one_line(setting, message):
    from twinlift import ConfigError, Mission
    with pytest.raises(ConfigError) as e:
        Mission.from_yaml(EX / "paper_mission.yaml", [setting])
    assert message in str(e.value)
    assert "\n" not in str(e.value)


@pytest.mark.slow
def test_the_command_line_at_10_hz(tmp_path):
    """twinlift-sim --set output.rate_hz=10: the streamed CSV and the Parquet file have the
    10-Hz rows of the lift; the scorecard is the full-rate run's."""
    import json
    out = tmp_path / "o"
    r = subprocess.run([str(BIN / "twinlift-sim"), str(EX / "paper_mission.yaml"), "--no-figures", "--quiet",
                        "--out", str(out), "--set", "output.rate_hz=10"] + sum((["--set", s] for s in LIFT), []),
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lines = (out / "timeseries.csv").read_text().splitlines()
    assert len(lines) == 1 + 101     # header, t = 0, 0.1, ..., 10 s
    import pandas as pd
    assert len(pd.read_parquet(out / "timeseries.parquet")) == 101
    assert json.loads((out / "summary.json").read_text())["complete"] is True


def test_docs_mission_md_names_the_keys_and_every_group():
    """docs/mission.md's rows of the three keys: the groups the output.columns row names are
    those of signals.SERIES_GROUPS, the precision row's words the schema's Literal."""
    import re
    import typing

    from conftest import ROOT
    from twinlift import signals
    from twinlift.config import schema
    rows = {m.group(1): m.group(2) for m in re.finditer(r"^\| `([\w.]+)` \| (.*?) \|[^|]*\|$",
                                                        (ROOT / "docs" / "mission.md").read_text(), re.M)}
    groups = re.findall(r"`([a-z_]+)`", rows["output.columns"].split("or column names")[0])
    assert groups == list(signals.SERIES_GROUPS)
    assert "output.rate_hz" in rows
    words = set(re.findall(r"`(float\d+)`", rows["output.precision"]))
    assert words == set(typing.get_args(schema.Output.model_fields["precision"].annotation))


def test_figures_drawn_by_two_processes_are_the_same_files(short_run, tmp_path):
    """plots.save_paper_figures with a second (forked) process writes the same bytes as one
    process does, in FIGURE_NAMES' order; a folder it cannot write is one OutputError."""
    from twinlift import OutputError
    from twinlift.io import plots
    series = {c: short_run.data[:, k] for k, c in enumerate(short_run.flight.columns)}
    got = {}
    for n in (1, 2):
        d = tmp_path / f"p{n}"
        d.mkdir()
        got[n] = plots.save_paper_figures(series, d, "png", 60, title="t", processes=n)
    assert got[1] == got[2] == plots.file_names("png")
    for name in got[1]:
        assert (tmp_path / "p1" / name).read_bytes() == (tmp_path / "p2" / name).read_bytes(), name
    with pytest.raises(OutputError, match="writing the figure failed"):
        plots.save_paper_figures(series, tmp_path / "missing", "png", 60, processes=2)


def test_units_of_any_subset_of_the_columns():
    """output.columns may keep a later column of an optional group alone (phase, P_avail_1,
    cable_intact_3, measured_r4): its unit is the full series', and nothing else is named."""
    from twinlift.io import results
    full = results.column_units(True, True, True, True)
    for name in ("phase", "P_avail_1", "cable_intact_3", "measured_r4"):
        assert results.units_of(["t", name]) == {"t": full["t"], name: full[name]}
    assert results.units_of(results.columns()) == results.column_units()


def test_a_csv_whose_sender_fails_is_an_output_error_and_no_file(tmp_path, monkeypatch):
    """A failure while the sender thread hands a block to the writer process (here a
    MemoryError on the second block) is reported as one OutputError, and the partial file
    is removed: a CSV cut short is never reported as written."""
    from twinlift.errors import OutputError
    from twinlift.io import results
    names = results.columns()
    data = np.zeros((40, len(names)))
    w = results.CsvWriter(tmp_path / "c.csv", background=True)
    real, calls = w._conn.send, []

    def send(obj):
        calls.append(obj)
        if len(calls) == 2:
            raise MemoryError("test")
        return real(obj)

    monkeypatch.setattr(w._conn, "send", send)
    with pytest.raises(OutputError, match=r"c.csv: writing failed") as exc:
        try:
            for k in range(4):
                w.write(data[10 * k:10 * k + 10])
            w.close()
        except BaseException:
            w.abort()            # as twinlift-sim does on any failure while writing
            raise
    assert "\n" not in str(exc.value) and "MemoryError" in str(exc.value)
    assert not (tmp_path / "c.csv").exists()
    assert w._proc is None and w._sender is None   # the writer process and the thread are gone
