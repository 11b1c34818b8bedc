"""Nothing lost in campaigns and replays (issue 27): one test per defect of the adversarial
pass, numbered as in the issue. Folders are compared byte for byte (sha256 of every file)
before and after; refusals are one line on stderr with a non-zero exit status.

The fast tier builds folders with the tools' own writers (twinlift-sim's OutputFolder,
the campaign's CampaignFolder without a cluster); the slow tier runs twinlift-campaign as
a child process against an unreachable scheduler, a live non-Dask service and Ctrl-C.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import BIN, EX
from twinlift import OutputError
from twinlift.campaign import journal

#: the issue's c3.yaml: a 3-s climb of 5 ft, figures off
C3 = "mission: {end_time_s: 3, segments: [{channel: height, start_s: 0, duration_s: 3, target_ft: 5}]}\n" \
     "output: {figures: false}\n"
PAPER = EX / "paper_mission.yaml"
#: the paper's mission cut to its lift (10 s): a sample flies in about 0.05 s
LIFT_SET = {"mission.end_time_s": 10,
            "mission.segments": [{"channel": "height", "start_s": 0, "duration_s": 6, "target_ft": 25}]}


def snapshot(folder: Path) -> dict:
    """{relative path: sha256} of every file below folder (the campaign's lock file too)."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def tool(prog, *args, cwd, timeout=300, env=None):
    r = subprocess.run([str(BIN / prog), *map(str, args)], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout, env={**os.environ, **(env or {})})
    return r.returncode, r.stdout, r.stderr


def one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ": warning: " not in ln and ": notice: " not in ln]
    assert len(lines) == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    return lines[0]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A complete twinlift-sim results folder of c3.yaml (its own record of files)."""
    d = tmp_path_factory.mktemp("nl")
    (d / "c3.yaml").write_text(C3)
    rc, _, err = tool("twinlift-sim", "c3.yaml", "--out", "r", "--quiet", cwd=d)
    assert rc == 0, err
    return d / "r"


# ---------------------------------------------------------------- 1. view into a run's files

@pytest.mark.parametrize("name", [  # two names in the fast tier, the rest in the slow one (2 s each)
    "summary.json", "timeseries.csv", *(pytest.param(n, marks=pytest.mark.slow) for n in
                                        ("trim.json", "timeseries.parquet", ".twinlift-files.json", "notes.txt"))])
def test_1_view_never_writes_over_a_runs_files(results, name):
    before = snapshot(results)
    rc, out, err = tool("twinlift-view", results, "--out", results / name, cwd=results.parent)
    assert rc == 5, err
    assert "expected a page name ending in .html" in one_line(err)
    assert snapshot(results) == before
    assert tool("twinlift-view", results, "--out", "/dev/null/x.html", cwd=results.parent)[0] == 5
    assert snapshot(results) == before


def test_1_view_adds_a_page_to_the_record_and_the_run_still_reads(results, tmp_path):
    import shutil
    r = tmp_path / "r"
    shutil.copytree(results, r)
    (r / "notes.html").write_text("the user's notes")
    before = snapshot(r)
    rc, _, err = tool("twinlift-view", r, "--out", r / "notes.html", cwd=tmp_path)   # a user's page
    assert rc == 5 and "is not a file twinlift wrote" in one_line(err)
    assert snapshot(r) == before
    assert tool("twinlift-view", r, "--out", r / "replay.html", cwd=tmp_path)[0] == 0
    after = snapshot(r)
    assert {k: v for k, v in after.items() if k != "replay.html"}.keys() == before.keys()
    assert {k: v for k, v in after.items() if k not in ("replay.html", ".twinlift-files.json")} == {
        k: v for k, v in before.items() if k != ".twinlift-files.json"}
    assert "replay.html" in json.loads((r / ".twinlift-files.json").read_text())["files"]
    assert tool("twinlift-view", r, cwd=tmp_path)[0] == 0                               # the run still reads


# ---------------------------------------------------------------- 3. Run.view

def test_3_run_view_never_replaces_a_users_file(tmp_path):
    from twinlift import Mission
    (tmp_path / "c3.yaml").write_text(C3)
    run = Mission.from_yaml(tmp_path / "c3.yaml").run()
    notes = tmp_path / "notes.html"
    notes.write_text("my notes")
    with pytest.raises(OutputError, match="exists and is not a replay page twinlift wrote"):
        run.view(notes)
    assert notes.read_text() == "my notes"
    csv = tmp_path / "data.csv"
    csv.write_text("a,b\n")
    with pytest.raises(OutputError, match="ending in .html"):
        run.view(csv)
    assert csv.read_text() == "a,b\n"
    page = run.view(tmp_path / "page.html")
    assert run.view(page) == page            # its own page: replaced


# ---------------------------------------------------------------- 4. modes' files

@pytest.mark.parametrize("option,name", [("--mat", "lin"), ("--figure", "modes.png")])
def test_4_modes_never_replace_a_users_file(tmp_path, option, name):
    target = tmp_path / ("lin_outer.mat" if option == "--mat" else name)
    target.write_bytes(b"the user's")
    rc, _, err = tool("twinlift-modes", PAPER, "--loops", "outer", option, tmp_path / name, cwd=tmp_path)
    assert rc == 5, err
    assert f"{target} exists; move it away" in one_line(err)
    assert target.read_bytes() == b"the user's"


# ---------------------------------------------------------------- 2, 4. a campaign's --overwrite

def _campaign(folder: Path, tag: str, series=(), overwrite=False, commit=True):
    """A campaign written with the campaign's own folder writer (no cluster): its journal,
    runs.parquet, campaign.json, summary.txt, a figure, and the series of `series`."""
    f = journal.CampaignFolder(folder, overwrite=overwrite)
    with f:
        f.open_journal({"fingerprint": {"campaign": tag}, "samples": 6})
        for i in range(6):
            digest = f.write_series(i, f"{tag} series {i}".encode()) if i in series else None
            f.record({"sample": i, "complete": True, "tag": tag}, digest)
        for n in (journal.RUNS, journal.SUMMARY, "fig_histograms.png", journal.META):
            f.write(n, f"{tag} {n}".encode())
        if commit:
            f.commit()
    return f


def test_4_overwrite_is_written_aside_and_removes_only_the_old_campaigns_files(tmp_path):
    c = tmp_path / "c"
    _campaign(c, "old", series=(0, 1))
    (c / "samples" / "3.parquet").write_bytes(b"the user's series")   # no journal line lists it
    (c / "fig_mine.png").write_bytes(b"the user's figure")
    (c / "notes.txt").write_text("the user's notes")
    before = snapshot(c)
    # an overwrite that stops before commit (a failure, an interrupt): nothing changes
    _campaign(c, "new", series=(0, 3), overwrite=True, commit=False)
    assert snapshot(c) == before
    assert not list(tmp_path.glob(".c.campaign-partial-*"))
    # the user's samples/3.parquet is in the way of the new campaign's: refused, all kept
    with pytest.raises(OutputError, match="samples/3.parquet exists and is not a file the old campaign wrote"):
        _campaign(c, "new", series=(0, 3), overwrite=True)
    assert snapshot(c) == before
    # a complete overwrite: the old campaign's files replaced, the user's kept byte for byte
    _campaign(c, "new", series=(2,), overwrite=True)
    after = snapshot(c)
    for n in ("samples/3.parquet", "fig_mine.png", "notes.txt"):
        assert after[n] == before[n]
    assert "samples/0.parquet" not in after and "samples/1.parquet" not in after   # the old series went
    assert (c / "samples" / "2.parquet").read_bytes() == b"new series 2"
    assert (c / journal.RUNS).read_bytes() == b"new runs.parquet"
    assert json.loads((c / journal.JOURNAL).read_text().splitlines()[1])["row"]["tag"] == "new"


def test_4_a_changed_campaign_file_is_not_the_campaigns(tmp_path):
    c = tmp_path / "c"
    _campaign(c, "old")
    (c / journal.SUMMARY).write_text("edited by the user")
    before = snapshot(c)
    with pytest.raises(OutputError, match="summary.txt exists and is not a file this campaign wrote"):
        _campaign(c, "new", overwrite=True)
    assert snapshot(c) == before


# ---------------------------------------------------------------- slow: the command line

def _small(tmp_path) -> Path:
    import yaml
    p = tmp_path / "small.yaml"
    p.write_text(yaml.safe_dump({"mission": str(PAPER), "samples": 6, "seed": 1, "set": dict(LIFT_SET),
                                 "vary": [{"name": "m4", "distribution": "uniform", "low": 650, "high": 750}]}))
    return p


@pytest.fixture(scope="module")
def complete_campaign(tmp_path_factory):
    d = tmp_path_factory.mktemp("camp")
    camp = _small(d)
    rc, _, err = tool("twinlift-campaign", camp, "--out", d / "c", "--quiet", "--workers", "2", cwd=d)
    assert rc == 0, err
    assert json.loads((d / "c" / journal.META).read_text())["status"] == "complete"
    return d / "c", camp


def _copy(complete_campaign, tmp_path) -> tuple[Path, Path]:
    import shutil
    c, camp = complete_campaign
    shutil.copytree(c, tmp_path / "c")
    return tmp_path / "c", camp


def _no_children_left(text: str) -> None:
    import psutil
    time.sleep(1.0)
    assert not [p for p in psutil.process_iter(["cmdline"]) if text in " ".join(p.info["cmdline"] or [])]


@pytest.mark.slow
def test_2_a_failing_overwrite_keeps_a_complete_campaign_byte_identical(complete_campaign, tmp_path):
    c, camp = _copy(complete_campaign, tmp_path)
    before = snapshot(c)
    t0 = time.time()
    rc, _, err = tool("twinlift-campaign", camp, "--out", c, "--overwrite", "--scheduler", "tcp://127.0.0.1:1",
                      "--quiet", cwd=tmp_path, timeout=120)
    assert time.time() - t0 < 90
    assert rc == 2 and "--scheduler tcp://127.0.0.1:1: cannot connect" in one_line(err)
    assert snapshot(c) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c"]      # no staging folder left
    _no_children_left(str(c))


@pytest.mark.slow
@pytest.mark.parametrize("delay_s, samples", [
    (1.5, 40), (3.0, 40), (4.5, 40),   # starting the cluster (a Ctrl-C then is kept pending until it stands)
    (8.0, 400)])   # starting the cluster; warming up
def test_2_an_overwrite_interrupted_before_any_sample_keeps_the_campaign(complete_campaign, tmp_path, delay_s, samples):
    import yaml
    c, _ = _copy(complete_campaign, tmp_path)
    # samples of the paper's 112-s mission: 40 could all finish within 8 s on a warm cache, so the later
    # interrupt has 400
    camp = tmp_path / "big.yaml"
    camp.write_text(yaml.safe_dump({"mission": str(PAPER), "samples": samples, "seed": 2,
                                    "vary": [{"name": "m4", "distribution": "uniform", "low": 700, "high": 760}]}))
    before = snapshot(c)
    proc = subprocess.Popen([str(BIN / "twinlift-campaign"), str(camp), "--out", str(c), "--overwrite", "--quiet",
                             "--workers", "2"], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    time.sleep(delay_s)
    os.killpg(proc.pid, signal.SIGINT)       # Ctrl-C: the whole process group
    _, err = proc.communicate(timeout=90)
    assert proc.returncode == 130, err
    line = one_line(err)
    assert line.startswith("twinlift-campaign: interrupted"), err
    assert "keeps the campaign in" in line or "samples flown" not in line
    assert snapshot(c) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.yaml", "c"]
    _no_children_left(str(c))


# ---------------------------------------------------------------- 5, 7, 10. the cluster's arguments

def _campaign_cli(tmp_path, *args):
    return tool("twinlift-campaign", _small(tmp_path), "--out", tmp_path / "c", "--quiet", *args, cwd=tmp_path,
                timeout=120)


@pytest.mark.parametrize("args,words", [
    (("--workers", "10000"), "--workers 10000: expected at most"),
    (("--scheduler", "garbage"), "--scheduler garbage: expected the address of a Dask scheduler"),
    (("--scheduler", "http://127.0.0.1:1"), "--scheduler http://127.0.0.1:1: expected the address"),
    (("--scheduler", "tcp://127.0.0.1:99999"), "expected the address of a Dask scheduler"),
])
def test_7_10_absurd_workers_and_malformed_addresses_are_refused_at_once(tmp_path, args, words):
    from twinlift.campaign import execution
    t0 = time.time()
    rc, out, err = _campaign_cli(tmp_path, *args)
    assert rc == 2, err
    assert words in one_line(err)
    assert not (tmp_path / "c").exists()            # refused before any folder is made
    assert time.time() - t0 < 60                    # no 40-s stall in Client.__del__
    assert execution.max_workers() == execution.MAX_WORKERS_PER_CORE * execution.default_workers()
    execution.check_workers(execution.max_workers())   # the stated limit itself is accepted


class _FakeClient:
    def __init__(self, lists):
        self.lists = iter(lists)

    def scheduler_info(self):
        return {"workers": {a: {} for a in next(self.lists)}}


def test_6_the_watchdog_trips_only_when_no_worker_lives_and_nothing_finishes():
    from twinlift.campaign.execution import Watchdog
    now = [0.0]
    clock = lambda: now[0]   # noqa: E731
    # workers that die and are replaced every 2 s: none lives 10 s -> trips once 10 s passed
    dog = Watchdog(_FakeClient([[f"w{k // 2}"] for k in range(100)]), 10.0, clock)
    trips = []
    for k in range(30):
        now[0] = float(k)
        trips.append(dog.tripped())
    assert trips.index(True) == 10 and all(trips[10:])
    # a worker flying a long sample (alive throughout): never
    now[0] = 100.0
    dog = Watchdog(_FakeClient([["w"]] * 100), 10.0, clock)
    assert not any(dog.tripped() for now[0] in map(float, range(100, 160)))
    # no worker at all, but samples keep finishing: never; when they stop, after the limit
    dog = Watchdog(_FakeClient([[]] * 100), 10.0, clock)
    for k in range(200, 230):
        now[0] = float(k)
        dog.progress()
        assert not dog.tripped()
    now[0] = 238.5
    assert not dog.tripped()
    now[0] = 240.5
    assert dog.tripped()


def _kill_the_worker(job):
    """A sample whose worker dies at once (as by an OOM killer's SIGKILL)."""
    import os
    import signal
    os.kill(os.getpid(), signal.SIGKILL)


@pytest.mark.slow
def test_6_a_cluster_whose_workers_all_died_ends_with_a_cluster_error(tmp_path):
    """A scheduler with one worker started without a nanny (`dask worker --no-nanny`: nothing
    restarts it, as when an OOM killer takes the whole group); its first sample kills it.
    collect() ends with the watchdog's ClusterError instead of waiting for ever."""
    import psutil
    from distributed import Client, LocalCluster
    from twinlift.campaign.execution import ClusterError, StopFlag, collect
    before = {p.pid for p in psutil.Process().children(recursive=True)}   # earlier tests' children in this worker
    cluster = LocalCluster(n_workers=0, dashboard_address=None)
    worker = subprocess.Popen([str(BIN / "dask"), "worker", cluster.scheduler_address, "--no-nanny", "--nthreads",
                               "1", "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    client = Client(cluster, set_as_default=False)
    got = []
    try:
        client.wait_for_workers(1, timeout=120)
        t0 = time.time()
        with StopFlag() as stop, pytest.raises(ClusterError, match="no Dask worker stayed alive for 5 s"):
            collect(client, [{"sample": i} for i in range(4)], lambda job, r: got.append(job), stop,
                    watchdog_s=5.0, task=_kill_the_worker)
        assert time.time() - t0 < 90 and got == []
    finally:
        client.close(timeout=10)
        cluster.close(timeout=10)
        worker.kill()
    worker.wait(timeout=30)   # (the `dask` command's own process ends once its worker died)
    time.sleep(1.0)
    left = [p for p in psutil.Process().children(recursive=True)
            if p.pid not in before and p.is_running() and p.status() != "zombie"]
    assert not left, left


@pytest.mark.slow
def test_5_a_live_service_that_is_not_dask_is_refused_within_the_deadline(tmp_path):
    """An HTTP server (it answers nothing Dask understands) and a service that sends bytes and
    closes (the old code tried to allocate 3 EiB): one line, exit 2, no folder, no process."""
    http = subprocess.Popen([sys.executable, "-u", "-m", "http.server", "0", "--bind", "127.0.0.1"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    closer = socket.socket()
    closer.bind(("127.0.0.1", 0))
    closer.listen(50)

    def serve():
        while True:
            try:
                c, _ = closer.accept()
            except OSError:
                return
            with c:
                c.sendall(b"\xff" * 64)
    import threading
    threading.Thread(target=serve, daemon=True).start()
    try:
        port = int(http.stdout.readline().split("port ")[1].split()[0])
        for addr in (f"tcp://127.0.0.1:{port}", f"tcp://127.0.0.1:{closer.getsockname()[1]}"):
            t0 = time.time()
            rc, _, err = _campaign_cli(tmp_path, "--scheduler", addr)
            assert time.time() - t0 < 90
            assert rc == 2 and f"--scheduler {addr}: " in one_line(err)
            assert not (tmp_path / "c").exists()
            _no_children_left(addr)
    finally:
        http.kill()
        closer.close()


# ---------------------------------------------------------------- 11, 12. names and values at validation

@pytest.mark.parametrize("name", ["rho", "weight", "Ixx", "Iyy", "Izz", "Ixz"])
def test_11_uh60_entries_the_twin_lift_model_ignores_are_refused_with_the_reason(tmp_path, name):
    from twinlift import config
    from twinlift.errors import ConfigError
    from twinlift.vocabulary import NOT_IN_TWIN_LIFT
    (tmp_path / "m.yaml").write_text(C3 + f"system: {{aero: {{uh60: {{{name}: 0}}}}}}\n")
    with pytest.raises(ConfigError) as e:
        config.load(tmp_path / "m.yaml")
    assert f"system.aero.uh60.{name}: not used by the twin-lift model" in str(e.value)
    assert NOT_IN_TWIN_LIFT[name] in str(e.value)


def test_11_the_refused_uh60_entries_change_nothing_in_the_model():
    """The second formulation: the twin-lift system's functions evaluated with each refused
    entry changed (even to 0 or negative) give bit-identical derivatives, while an entry
    the model uses (g, the blade-weight coning's) changes them: the list is what the
    equations ignore, no more."""
    import numpy as np
    from twinlift import signals
    from twinlift.aero import uh60
    from twinlift.model import params, system
    from twinlift.model.structure import Plant
    from twinlift.vocabulary import NOT_IN_TWIN_LIFT
    from twinlift.flight import trim
    from twinlift.model.structure import Structure
    f = system.functions(Plant())["xdot"]
    tr = trim.trim(Structure(), params.defaults(), 0.0023769)     # the paper's hover (Eq. 59)
    rng = np.random.default_rng(3)
    x = np.asarray(tr.x, float).ravel() + rng.normal(0, 1e-3, signals.NX)   # near it, off the trim
    u = np.asarray(tr.u, float).ravel() + np.radians(rng.normal(0, 0.5, np.size(tr.u)))
    p = params.vector(params.defaults())
    ref = [np.array(v) for v in f(x, u, p, system.aero_vector(), 0.0023769, system.still_air())]
    assert all(np.all(np.isfinite(r)) for r in ref)
    for name, value in [*((n, 0.0) for n in NOT_IN_TWIN_LIFT), ("weight", -16400.0)]:
        a = system.aero_vector(uh60.load_params({name: value}))
        got = [np.array(v) for v in f(x, u, p, a, 0.0023769, system.still_air())]
        assert all(np.array_equal(r, g) for r, g in zip(ref, got)), name
    a = system.aero_vector(uh60.load_params({"g": 20.0}))
    got = np.array(f(x, u, p, a, 0.0023769, system.still_air())[0])
    assert not np.array_equal(ref[0], got)


@pytest.mark.parametrize("item,words", [
    ("mission.route.waypoints[0].speed_kt=1e-300", "expected a number >= 0.5"),
    ("mission.route.max_accel_fps2=1e-300", "expected a number >= 0.01"),
])
def test_12_route_speeds_and_accelerations_are_bounded_at_validation(tmp_path, item, words):
    (tmp_path / "r.yaml").write_text("mission: {end_time_s: 3, route: {waypoints: [{x_ft: 10, y_ft: 0}]}}\n"
                                     "output: {figures: false}\n")
    rc, out, err = tool("twinlift-sim", "r.yaml", "--out", "o", "--set", item, cwd=tmp_path)
    assert rc == 2 and words in one_line(err)
    assert not (tmp_path / "o").exists() and out == ""


# ---------------------------------------------------------------- 13. stdout full

@pytest.mark.parametrize("prog,args", [("twinlift-equations", ["--all"]), ("twinlift-equations", []),
                                       ("twinlift-sim", ["c3.yaml", "--out", "r", "--quiet"])])
def test_13_a_full_stdout_is_one_line_after_the_results_are_safe(tmp_path, prog, args):
    (tmp_path / "c3.yaml").write_text(C3)
    with open("/dev/full", "w") as full:
        r = subprocess.run([str(BIN / prog), *args], cwd=tmp_path, stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=300)
    assert r.returncode == 5, r.stderr
    assert one_line(r.stderr) == f"{prog}: stdout: cannot write the output (no space left on the device); " \
                                 "the files the command wrote are complete"
    if prog == "twinlift-sim":
        assert json.loads((tmp_path / "r" / "summary.json").read_text())["complete"]


# ---------------------------------------------------------------- 8. routes: the current leg

def test_8_the_indexed_commands_equal_the_plain_sum_bit_for_bit_and_touch_one_leg():
    """A 2,000-leg channel: ChannelPlan gives the plain sum of every segment's quintic
    (Eq. 62) bit for bit, and a chunk of 400 steps evaluates the quintic of the legs moving
    in it only (the plain sum evaluated every leg for every chunk)."""
    import numpy as np
    from twinlift.control import commands
    from twinlift.control.commands import ChannelPlan, Segment
    rng = np.random.default_rng(7)
    dur = rng.uniform(0.05, 0.2, 2_000)
    gaps = rng.choice([0.0, 0.03], 2_000)
    t0 = np.cumsum(np.concatenate([[1.0], (dur + gaps)[:-1]]))
    segs = [Segment("xbar", float(a), float(d), float(c)) for a, d, c in zip(t0, dur, rng.normal(0, 5, 2_000))]
    segs.append(Segment("ybar", 0.0, 5.0, 3.0))
    t = np.arange(0, 25_600) * 0.0125   # 320 s: past the last leg's end (about 270 s)
    plan = ChannelPlan(segs, "xbar")
    assert plan.indexed
    plain = [np.zeros_like(t) for _ in range(4)]
    for s in segs:
        if s.channel == "xbar":
            for k, v in enumerate(commands.quintic(t, s.t0, s.duration)):
                plain[k] += s.change * v
    got = plan(t)
    for k in range(4):
        assert np.array_equal(got[k], plain[k]), k
    calls = []
    real = commands.quintic
    try:
        commands.quintic = lambda tt, *a: calls.append(np.size(tt)) or real(tt, *a)
        chunk = t[10_000:10_400]
        plan(chunk)
    finally:
        commands.quintic = real
    assert len(calls) <= 2 and sum(calls) <= 800   # the last leg that ended and the moving one, vectorized
    overlapping = [Segment("xbar", 0.0, 2.0, 1.0), Segment("xbar", 1.0, 2.0, 1.0)]
    assert not ChannelPlan(overlapping, "xbar").indexed   # summed plainly
    assert np.array_equal(ChannelPlan(overlapping, "xbar")(t[:800])[0],
                          real(t[:800], 0.0, 2.0)[0] * 1.0 + real(t[:800], 1.0, 2.0)[0] * 1.0)


# ---------------------------------------------------------------- 9. the replay page's size

def test_9_the_page_is_bounded_for_any_run_length():
    from twinlift.io import view
    assert view.page_fps(0.0, 112.0) == view.FPS                     # the paper's mission: every frame
    for span in (501.0, 3000.0, 12_500.0, 1e5, 1e6, 1e9):
        fps = view.page_fps(0.0, span)
        n = len(view.frame_times(0.0, span, fps))
        assert n <= view.MAX_FRAMES, span
        assert fps in view.FPS_STEPS or span > 1e6


@pytest.mark.slow
def test_9_a_3000_s_run_gives_a_page_under_10_mb_that_plays(tmp_path):
    (tmp_path / "long.yaml").write_text("mission:\n  end_time_s: 3000\noutput:\n  figures: false\n"
                                        "  formats: [parquet]\n")
    rc, _, err = tool("twinlift-sim", "long.yaml", "--out", "r", "--quiet", cwd=tmp_path, timeout=900)
    assert rc == 0, err
    rc, out, err = tool("twinlift-view", "r", cwd=tmp_path, timeout=600)
    assert rc == 0, err
    page = tmp_path / "r" / "view.html"
    assert page.stat().st_size <= 10e6
    from twinlift.io import view
    data = view.read_page(page.read_text())
    assert data["t_end"] == pytest.approx(3000.0) and data["frames"] <= view.MAX_FRAMES
    assert (tmp_path / "r" / "timeseries.parquet").is_file()         # the full series beside it


# ---------------------------------------------------------------- 10. YAML counted while parsing

def _cpu(fn, *args):
    """(result or the ConfigError raised, CPU seconds of this process): CPU time, not wall
    time, so a loaded shared machine does not fail the bound."""
    from twinlift import ConfigError
    t0 = time.process_time()
    try:
        out = fn(*args)
    except ConfigError as exc:
        out = exc
    return out, time.process_time() - t0


def test_10_yaml_under_the_size_cap_is_refused_or_read_in_about_a_second(tmp_path):
    from twinlift import ConfigError, config
    from twinlift.config import yamlio
    # the case: 199,000 numbers (597 kB, under the 1-MB cap; 17 s / 220 MB before)
    nums = tmp_path / "nums.yaml"
    nums.write_text("mission: {end_time_s: 3, xs: [" + ", ".join(str(k % 10) for k in range(199_000)) + "]}\n")
    assert nums.stat().st_size < yamlio.MAX_FILE_BYTES
    doc, cpu = _cpu(yamlio.read_yaml, nums)
    assert len(doc["mission"]["xs"]) == 199_000 and cpu < 3.0, cpu      # read: fewer than MAX_NODES values
    err, cpu = _cpu(config.load, nums)
    assert isinstance(err, ConfigError) and str(err).startswith(str(nums)) and cpu < 4.0, (err, cpu)
    # the densest file under the cap: 499,000 values in 998 kB, refused on the event count
    dense = tmp_path / "dense.yaml"
    dense.write_text("[" + ",".join("0" * 499_000) + "]\n")
    assert dense.stat().st_size < yamlio.MAX_FILE_BYTES
    err, cpu = _cpu(yamlio.read_yaml, dense)
    assert isinstance(err, ConfigError) and cpu < 1.5, (err, cpu)
    assert str(err) == (f"{dense}: YAML error: the document has more than 200,000 values (numbers, strings, "
                        "lists and mappings); a mission file needs far fewer")
    assert "alias" not in str(err)                  # no blame on aliases that are not there
    rc, _, e = tool("twinlift-trim", dense, cwd=tmp_path, timeout=60)
    assert rc == 2 and "more than 200,000 values" in one_line(e) and "alias" not in e, e
    # too deep without an alias: refused on the events too
    deep = tmp_path / "deep.yaml"
    deep.write_text("a: " + "[" * 60 + "]" * 60 + "\n")
    err, _ = _cpu(yamlio.read_yaml, deep)
    assert str(err) == f"{deep}: YAML error: nested more than 50 levels deep"


@pytest.mark.parametrize("path", sorted(EX.glob("*.yaml")), ids=lambda p: p.name)
def test_10_libyaml_reads_every_example_as_the_python_parser_does(path):
    """A second formulation: the pure-Python parser (the loader before this change) reads
    every example mission to the same document as libyaml's."""
    from twinlift.config import yamlio
    if yamlio._CLoader is None:
        pytest.skip("PyYAML without libyaml: the Python parser is the only one")
    text = path.read_text()
    assert yamlio._load(yamlio._CLoader, text, str(path)) == yamlio._load(yamlio._Loader, text, str(path))


# ---------------------------------------------------------------- 14. damaged series in twinlift-view

def _damaged(results, tmp_path, how):
    """A copy of the c3 results folder with its series damaged (the CSV only: no Parquet)."""
    import shutil

    import pandas as pd
    d = tmp_path / "r"
    shutil.copytree(results, d)
    (d / "timeseries.parquet").unlink()
    csv = d / "timeseries.csv"
    if how == "cut":
        raw = csv.read_bytes()
        csv.write_bytes(raw[:len(raw) // 2])
    elif how in ("nan", "text"):
        df = pd.read_csv(csv)
        df["x4"] = float("nan") if how == "nan" else "abc"
        df.to_csv(csv, index=False)
    elif how == "stopped":
        s = json.loads((d / "summary.json").read_text())
        s["stopped"] = "yes"
        (d / "summary.json").write_text(json.dumps(s))
    return d


@pytest.mark.parametrize("how,words", [
    ("cut", ["timeseries.csv: the series ends at t = 1.", "says the run flew to 3 s: the file is cut short"]),
    ("nan", ["timeseries.csv: column x4: no finite value in its 241 rows"]),
    ("text", ["timeseries.csv: column x4: expected numbers, got text ('abc' in row 1)"]),
    ("stopped", ["summary.json: stopped: expected an object (cause, kind, time_s) or null, got str"]),
])
def test_14_view_refuses_a_damaged_series_in_one_line(results, tmp_path, how, words):
    d = _damaged(results, tmp_path, how)
    before = snapshot(d)
    rc, out, err = tool("twinlift-view", d, "--out", tmp_path / "v.html", cwd=tmp_path)
    line = one_line(err)
    assert rc == 2, err
    for w in words:
        assert w in line, line
    assert not (tmp_path / "v.html").exists() and snapshot(d) == before


def test_14_an_intact_csv_and_a_stopped_runs_last_step_are_shown(results, tmp_path):
    import pandas as pd

    from twinlift import ConfigError
    from twinlift.io import view
    d = _damaged(results, tmp_path, "none")          # the CSV alone, undamaged: shown
    rc, out, err = tool("twinlift-view", d, "--out", tmp_path / "v.html", cwd=tmp_path)
    assert rc == 0 and "t = 0.00 to 3.00 s" in out, err
    # a run that stops writes up to the step before the stop (examples/heavy_load: the
    # series ends at 4.725 s, summary flown_s 4.7375 s, step 0.0125 s): accepted; two
    # steps short is a cut file
    summ = {"flown_s": 4.7375, "mission": {"time_step_s": 0.0125}}
    view.check_series(pd.DataFrame({"t": np.arange(379) * 0.0125}), summ, "s.csv")
    with pytest.raises(ConfigError, match=r"s.csv: the series ends at t = 4.7125 s \(378 rows\) but summary.json says the run flew to 4.7375 s"):
        view.check_series(pd.DataFrame({"t": np.arange(378) * 0.0125}), summ, "s.csv")


# ---------------------------------------------------------------- 15. the cache and name lengths

@pytest.mark.parametrize("sub", ["", "/sub"])
def test_15_a_cache_that_is_a_file_is_one_line_exit_6(tmp_path, sub):
    (tmp_path / "c3.yaml").write_text(C3)
    (tmp_path / "afile").write_text("mine\n")
    rc, out, err = tool("twinlift-sim", "c3.yaml", "--out", "r", "--quiet", cwd=tmp_path,
                        env={"TWINLIFT_CACHE": str(tmp_path / "afile") + sub})
    line = one_line(err)
    assert rc == 6, err
    assert line.startswith(f"twinlift-sim: TWINLIFT_CACHE={tmp_path / 'afile'}{sub}: ")
    assert ("names a file" if not sub else f"lies below {tmp_path / 'afile'}, a file") in line
    assert (tmp_path / "afile").read_text() == "mine\n" and not (tmp_path / "r").exists()


def test_15_a_folder_name_too_long_is_one_line_and_the_longest_allowed_works(tmp_path):
    (tmp_path / "c3.yaml").write_text(C3)
    rc, out, err = tool("twinlift-sim", "c3.yaml", "--out", "a" * 300, "--quiet", cwd=tmp_path)
    assert rc == 2, err
    line = one_line(err)
    assert "a folder name of 300 bytes; this file system allows 255" in line, line
    m = int(line.rsplit("at most ", 1)[1].split()[0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c3.yaml"]        # nothing made
    rc, out, err = tool("twinlift-sim", "c3.yaml", "--out", "b" * m, "--quiet", cwd=tmp_path)
    assert rc == 0, err                                     # the stated limit itself is accepted
    assert (tmp_path / ("b" * m) / "summary.json").is_file()


# ---------------------------------------------------------------- 16. smaller ones

def test_16_elastic_k_zero_or_too_soft_names_the_stiffness(tmp_path):
    from twinlift import ConfigError
    from twinlift.flight import trim
    from twinlift.model import params
    mb = {**params.defaults(), "k2": 0.0}
    with pytest.raises(ConfigError, match=r"^system.parameters.k2: expected a positive stiffness \(lb/ft\) with "
                                          r"elastic cables .*, got 0$"):
        trim.loaded_lengths(mb, "elastic")
    mb = {**params.defaults(), "k3": 5.0}      # 16,710 lb / 5 lb/ft: thousands of ft of stretch
    with pytest.raises(ConfigError, match=r"^system.parameters.k3: 5 lb/ft stretches cable 3 \(75.89 ft unstretched\)"):
        trim.loaded_lengths(mb, "elastic")
    # the defaults stretch each cable by T/k (Eq. 29), about 1 % (data/parameters.yaml): accepted
    geo = trim.loaded_lengths(params.defaults(), "elastic")
    assert all(0 < geo[f"l{i}"] - params.defaults()[f"l{i}"] < 0.02 * params.defaults()[f"l{i}"] for i in (1, 2, 3, 4))
    (tmp_path / "k0.yaml").write_text("system: {cables: elastic, parameters: {k1: 0}}\n" + C3)
    rc, _, err = tool("twinlift-trim", "k0.yaml", cwd=tmp_path, timeout=120)
    assert rc == 2 and "system.parameters.k1: expected a positive stiffness" in one_line(err), err
    assert "l1" not in err and "nan" not in err and "inf" not in err


@pytest.mark.parametrize("kw,words", [
    ({"path": "bogus"}, "Mission.run: path: expected one of 'fused', 'steps', got 'bogus'"),
    ({"sinks": [1]}, "Mission.run: sinks[0]: expected an object with write(rows) (such as "
                     "twinlift.io.results.CsvWriter), got int 1"),
    ({"sinks": 3}, "Mission.run: sinks: expected a list of objects with write(rows), got int"),
])
def test_16_run_refuses_a_bad_path_or_sink_before_the_trim(tmp_path, monkeypatch, kw, words):
    from twinlift import ConfigError
    from twinlift.flight.mission import Mission
    (tmp_path / "c3.yaml").write_text(C3)
    m = Mission.from_yaml(tmp_path / "c3.yaml")

    def no_trim(*a, **k):
        raise AssertionError("the trim ran before the arguments were checked")
    monkeypatch.setattr(Mission, "prepare", no_trim)
    with pytest.raises(ConfigError) as exc:
        m.run(**kw)
    assert str(exc.value) == words


def test_16_the_wind_words_the_docs_offer_are_the_schemas():
    """docs/mission.md offered `shear: power` and the schema refused it: every shear and
    controller_knows word of its table validates, and the schema's words are all offered."""
    import re
    import typing

    import yaml

    from twinlift import config
    from twinlift.config import schema
    text = (Path(__file__).parents[1] / "docs" / "mission.md").read_text()
    shear = re.search(r"shear: ([a-z/]+)", text).group(1).split("/")
    knows_row = next(ln for ln in text.splitlines() if ln.startswith("| `atmosphere.controller_knows`"))
    knows = re.findall(r"`([a-z]+)`", knows_row.split("|")[2])
    assert set(shear) == set(typing.get_args(schema.Wind.model_fields["shear"].annotation))
    assert set(knows) == set(typing.get_args(schema.Atmosphere.model_fields["controller_knows"].annotation))
    base = yaml.safe_load(C3)
    for s in shear:
        for k in knows:
            config.parse({**base, "atmosphere": {"wind": {"speed_kt": 10, "shear": s}, "controller_knows": k}}, "d")


def test_16_the_page_is_written_without_pillow(results, tmp_path):
    """matplotlib needs Pillow; without it the replay still works, its tensions in a plain ramp (said)."""
    import shutil
    r = tmp_path / "r"
    shutil.copytree(results, r)
    code = ("import sys; sys.modules['PIL'] = None\n"
            "from twinlift.cli import view\n"
            f"sys.argv = ['twinlift-view', {str(r)!r}]\n"
            "view.main()\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "plain blue-to-red ramp" in p.stderr and "Traceback" not in p.stderr
    page = (r / "view.html").read_text()
    assert page.count("<html") == 1 and len(page) > 100_000


def test_16_a_run_pickles_and_an_unpickled_setup_is_refused_in_one_line(tmp_path):
    import pickle
    import twinlift
    (tmp_path / "c3.yaml").write_text(C3)
    m = twinlift.Mission.from_yaml(tmp_path / "c3.yaml")
    run = m.run()
    back = pickle.loads(pickle.dumps(run))
    assert np.array_equal(back.data, run.data) and list(back.flight.columns) == list(run.flight.columns)
    assert json.dumps(back.summary, sort_keys=True, default=str) == json.dumps(run.summary, sort_keys=True, default=str)
    assert run.setup.stepper is not None                    # pickling the Run left the live one whole
    with pytest.raises(twinlift.ConfigError, match="it was unpickled"):
        m.run(setup=back.setup)


def test_16_a_fifo_is_read_from_its_writer_and_a_silent_one_is_refused(tmp_path, monkeypatch):
    import threading
    from twinlift import ConfigError
    from twinlift.config import yamlio
    fifo = tmp_path / "m.yaml"
    os.mkfifo(fifo)

    def writer():
        time.sleep(0.5)
        with open(fifo, "w") as fh:
            fh.write(C3)
    t = threading.Thread(target=writer)
    t.start()
    assert yamlio.read_yaml(fifo)["mission"]["end_time_s"] == 3       # what the writer sent
    t.join()
    monkeypatch.setattr(yamlio, "PIPE_SILENCE_S", 1.0)
    t0 = time.monotonic()
    with pytest.raises(ConfigError, match=r"m.yaml: a pipe that gave nothing for 1 s"):
        yamlio.read_yaml(fifo)                                           # no writer: refused, not blocked
    assert time.monotonic() - t0 < 10
    with pytest.raises(ConfigError, match="not a regular file"):
        yamlio.read_yaml("/dev/null")


def test_16_a_one_step_run_says_why_it_has_no_figures(tmp_path):
    (tmp_path / "one.yaml").write_text("mission: {end_time_s: 0.0125, segments: []}\n")
    rc, out, err = tool("twinlift-sim", "one.yaml", "--out", "r", "--quiet", cwd=tmp_path)
    assert rc == 0, err
    assert "no figures: the run has 1 step(s)" in err
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert "1 step(s)" in summary["figures_skipped"] and not list((tmp_path / "r").glob("*.png"))


@pytest.mark.parametrize("prog, sig, code", [("twinlift-trim", signal.SIGINT, 130),
                                             ("twinlift-equations", signal.SIGTERM, 143)])
def test_16_a_signal_while_a_tool_starts_is_one_line(tmp_path, prog, sig, code):
    """The signal arrives once `import twinlift` has run but before the tool's main() (the
    ~0.3 s of imports that printed a 15-line traceback); a plain script keeps Python's own."""
    body = ("import os, signal, sys, time\n"
            "import twinlift\n"
            f"os.kill(os.getpid(), {int(sig)})\n"
            "time.sleep(20)\n"
            "print('not stopped')\n")
    p = subprocess.run([sys.executable, "-c", f"import sys; sys.argv[0] = {prog!r}\n" + body],
                       capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert p.returncode == code, p.stderr
    assert p.stderr.strip() == f"{prog}: interrupted by {signal.Signals(sig).name}"
    q = subprocess.run([sys.executable, "-c", body.replace(str(int(sig)), str(int(signal.SIGINT)))],
                       capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert q.returncode == -signal.SIGINT and "KeyboardInterrupt" in q.stderr   # not a twinlift tool: untouched
