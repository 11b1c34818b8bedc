"""Interrupted runs keep what was flown, flagged, with only complete files (SIGINT -> 130,
SIGTERM -> 143); an interrupt before the flight (trim, compilation) is one line, no
traceback; result files are written under temporary names and renamed when complete."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from twinlift.flight import mission
from twinlift.io import results
from twinlift.errors import Interrupted
from twinlift.cli import sim

BIN = Path(sys.executable).parent
LONG = "mission:\n  end_time_s: 3000\noutput:\n  figures: true\n"


def _start(tmp_path, text, env=None):
    (tmp_path / "mission.yaml").write_text(text)
    # a session of its own: a signal to its process group is what Ctrl-C in a terminal (or a
    # job controller stopping the job) does, and reaches the CSV writer's child too
    return subprocess.Popen([str(BIN / "twinlift-sim"), "mission.yaml", "--out", "out"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, **(env or {})}, start_new_session=True)


def _wait_flying(proc, timeout=240):
    """Read stderr until the 'flying' line: the trim is done and rows are being written."""
    t0 = time.time()
    seen = []
    while time.time() - t0 < timeout:
        line = proc.stderr.readline()
        if not line:
            break
        seen.append(line)
        if "trimmed" in line and "flying" in line:
            return seen
    proc.kill()
    raise AssertionError("no 'flying' message: " + "".join(seen))


@pytest.mark.slow
@pytest.mark.parametrize("sig,code,name,group", [(signal.SIGINT, 130, "SIGINT", True),
                                                 (signal.SIGTERM, 143, "SIGTERM", True),
                                                 (signal.SIGTERM, 143, "SIGTERM", False)],
                         ids=["ctrl-c-group", "sigterm-group", "sigterm-process"])
def test_interrupt_mid_flight_keeps_complete_files(tmp_path, sig, code, name, group):
    proc = _start(tmp_path, LONG)
    _wait_flying(proc)
    time.sleep(1.0)
    if group:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    out_text, err_rest = proc.communicate(timeout=120)
    assert proc.returncode == code, err_rest
    assert "Traceback" not in err_rest
    last = err_rest.strip().splitlines()[-1]
    assert last.startswith(f"twinlift-sim: interrupted by {name} at t = ")
    assert last.endswith("s; results so far are in out (summary.json: complete = false)")
    files = sorted(p.name for p in (tmp_path / "out").iterdir() if p.name != ".twinlift-files.json")
    assert not [f for f in files if "partial" in f or f.startswith(".")], files
    assert not [p for p in tmp_path.iterdir() if "partial" in p.name or p.name.endswith("lock")]
    assert {"timeseries.csv", "trim.json", "summary.json"} <= set(files)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["complete"] is False
    assert summary["stopped"]["kind"] == "interrupted"
    assert summary["stopped"]["cause"] == f"interrupted by {name}"
    json.loads((tmp_path / "out" / "trim.json").read_text())
    csv = results.read_csv(tmp_path / "out" / "timeseries.csv")
    n = csv["t"].size
    assert 0 < n < 3000 / summary["mission"]["time_step_s"]          # stopped early ...
    assert n == summary["steps"] + 1      # ... a row per step flown, and the state it stopped in
    assert np.allclose(np.diff(csv["t"]), summary["mission"]["time_step_s"])
    assert np.all(np.isfinite(csv["x4"]))
    text = (tmp_path / "out" / "timeseries.csv").read_text()
    assert text.endswith("\n") and len(text.splitlines()) == n + 1    # no half-written row
    for f in files:
        if f.endswith(".png"):
            assert (tmp_path / "out" / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert set(summary["files"]) == set(files)


@pytest.mark.slow
def test_ctrl_c_during_compilation(tmp_path):
    """An empty compile cache: the step takes many seconds to compile; Ctrl-C then is one line."""
    cache = tmp_path / "cache"
    proc = _start(tmp_path, "mission:\n  end_time_s: 1\n", env={"TWINLIFT_CACHE": str(cache)})
    time.sleep(3.0)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "Traceback" not in err
    assert err == ("twinlift-sim: interrupted by SIGINT before flying (in the trim or set-up); "
                   "nothing written, the output folder is as it was\n")
    assert not (tmp_path / "out").exists()
    # no half-built files: what is in the cache is complete, each entry beside its record
    # (the serialized functions built before the compile, a library if one finished)
    leftovers = sorted(p.name for p in cache.rglob("*")) if cache.exists() else []
    assert not [n for n in leftovers if n.startswith(".")], leftovers
    locks = [n for n in leftovers if n.endswith(".lock")]  # a build's advisory lock: empty
    assert all((cache / n).stat().st_size == 0 for n in locks), locks
    entries = [n for n in leftovers if not n.endswith((".json", ".lock"))]
    assert all(n.endswith((".so", ".casadi")) and f"{n}.json" in leftovers for n in entries), leftovers


@pytest.mark.parametrize("code,name", [(130, "SIGINT"), (143, "SIGTERM")])
def test_interrupt_before_flying_in_process(tmp_path, monkeypatch, capsys, code, name):
    def prepare(self, *a, **k):
        raise Interrupted(f"interrupted by {name}", name)
    monkeypatch.setattr(mission.Mission, "prepare", prepare)
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 1\n")
    before = signal.getsignal(signal.SIGINT)
    rc = sim.main(["m.yaml", "--out", "out"])
    cap = capsys.readouterr()
    assert rc == code
    assert cap.err == (f"twinlift-sim: interrupted by {name} before flying (in the trim or set-up); "
                       "nothing written, the output folder is as it was\n")
    assert not (tmp_path / "out").exists()
    assert signal.getsignal(signal.SIGINT) is before      # the caller's handlers are back


def test_sigterm_handler_raises_before_flying(tmp_path, monkeypatch, capsys):
    """The real signal, delivered while setting up (in-process)."""
    def prepare(self, *a, **k):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)
        raise AssertionError("SIGTERM did not interrupt")
    monkeypatch.setattr(mission.Mission, "prepare", prepare)
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 1\n")
    assert sim.main(["m.yaml", "--out", "out"]) == 143
    assert "before flying" in capsys.readouterr().err


# ---------------------------------------------------------------- writers

def test_csv_writer_abort_and_close(tmp_path):
    cols = results.columns()
    w = results.CsvWriter(tmp_path / "timeseries.csv")
    w.write(np.zeros((3, len(cols))))
    w.abort()
    assert list(tmp_path.iterdir()) == []                              # an aborted file goes
    w = results.CsvWriter(tmp_path / "timeseries.csv")
    w.write(np.ones((2, len(cols))))
    w.close()
    assert [p.name for p in tmp_path.iterdir()] == ["timeseries.csv"]
    assert results.read_csv(tmp_path / "timeseries.csv")["t"].tolist() == [1.0, 1.0]


def test_existing_results_need_overwrite(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 0.5\noutput:\n  figures: false\n")
    assert sim.main(["m.yaml", "--out", "out", "--quiet"]) == 0
    first = (tmp_path / "out" / "summary.json").read_text()
    capsys.readouterr()
    assert sim.main(["m.yaml", "--out", "out", "--quiet"]) == 2
    assert "exists and is not empty; use --overwrite" in capsys.readouterr().err
    assert (tmp_path / "out" / "summary.json").read_text() == first
    assert sim.main(["m.yaml", "--out", "out", "--quiet", "--overwrite"]) == 0
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["complete"] is True


def test_signal_after_the_flight_is_reported(tmp_path, monkeypatch, capsys):
    """SIGTERM (a real signal, in-process) while the finished results are being written:
    the files are completed, the run says so in one line and exits 143, not 0."""
    from twinlift.io import outdir
    commit = outdir.OutputFolder.commit

    def commit_after_a_signal(self, *a, **k):
        os.kill(os.getpid(), signal.SIGTERM)
        return commit(self, *a, **k)
    monkeypatch.setattr(outdir.OutputFolder, "commit", commit_after_a_signal)
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 1\n  segments: []\noutput:\n  figures: false\n")
    assert sim.main(["m.yaml", "--out", "out"]) == 143
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err == ("twinlift-sim: interrupted by SIGTERM after the flight; the results were completed and are in "
                   "out (summary.json: complete = true)")
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["complete"] is True


def test_an_interrupt_swallowed_during_set_up_still_stops_the_run(tmp_path, monkeypatch, capsys):
    """CasADi's argument conversion catches exceptions raised inside it, so a Ctrl-C while the
    step's graph is built can be swallowed (seen in about one cold compile in three). The run
    must still stop before flying, at the next checkpoint of the compile or at the latest
    before the flight, with the same one line and exit 130."""
    from twinlift import notices
    calls = []

    def prepare(self, *a, **k):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)
        except BaseException:   # what the conversion code does with it
            pass
        calls.append("swallowed")
        notices.checkpoint()    # the compile's next step
        calls.append("not stopped")
        raise AssertionError("the swallowed interrupt was not raised again")
    monkeypatch.setattr(mission.Mission, "prepare", prepare)
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 1\n")
    assert sim.main(["m.yaml", "--out", "out"]) == 130
    assert calls == ["swallowed"]
    assert capsys.readouterr().err.endswith("interrupted by SIGINT before flying (in the trim or set-up); "
                                            "nothing written, the output folder is as it was\n")
    assert notices.installed("checkpoint") is None              # the hook is put back
    assert not (tmp_path / "out").exists()


def test_an_interrupt_swallowed_for_good_stops_the_run_before_flying(tmp_path, monkeypatch, capsys):
    """The same, with no checkpoint after the swallowed signal (the set-up returns normally):
    the run stops at flying(), nothing is written."""
    def prepare(self, *a, **k):
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
        except BaseException:
            pass
        return orig(self, *a, **k)
    orig = mission.Mission.prepare
    monkeypatch.setattr(mission.Mission, "prepare", prepare)
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 1\n  segments: []\n")
    assert sim.main(["m.yaml", "--out", "out"]) == 143
    assert "interrupted by SIGTERM before flying" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
