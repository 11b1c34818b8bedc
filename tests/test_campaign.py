"""Campaigns (twinlift.campaign, twinlift-campaign): the file, the samples, the folder, and
real dask.distributed clusters: the embedded default and a scheduler with two workers
started as separate processes, a worker killed mid-campaign, a campaign killed with SIGKILL
and resumed, Ctrl-C, a failing sample, throughput.

The fast tier checks the campaign file, sampling, the folder, the journal and the report
without a cluster, and flies one small campaign on the embedded cluster (about 20 s with a
warm compile cache). The slow tier (`-m slow`) starts processes and signals them (about 3
minutes).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from twinlift import ConfigError, Interrupted, Mission, OutputError
from twinlift.campaign import Campaign, journal, report, sampling, worker
from twinlift.campaign.spec import parse

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "examples" / "paper_mission.yaml"
PY = sys.executable
#: the paper's mission cut to its lift (10 s): a sample flies in about 0.05 s
LIFT_SET = {"mission.end_time_s": 10,
            "mission.segments": [{"channel": "height", "start_s": 0, "duration_s": 6, "target_ft": 25}]}
#: a load mass whose trim needs the collective beyond its limit (29 deg)
HEAVY = 1200.0


def _small_campaign() -> dict:
    """6 samples of the lift: a grid of load mass (the heaviest does not trim) x attitude
    bound (3 deg stops the run), with a steady wind drawn for each point."""
    return {"mission": str(PAPER), "seed": 11, "set": dict(LIFT_SET),
            "grid": [{"name": "m4", "values": [700.0, 760.0, HEAVY]},
                     {"name": "mission.failure.max_attitude_deg", "values": [45, 3]}],
            "vary": [{"name": "atmosphere.wind.speed_kt", "distribution": "uniform", "low": 0, "high": 8},
                     {"name": "atmosphere.wind.from_deg", "distribution": "uniform", "low": 0, "high": 360}]}


def _results_only(df: pd.DataFrame) -> pd.DataFrame:
    """The columns two runs of the same samples must agree on (not where or how fast)."""
    drop = [c for c in (*worker.NON_RESULTS, "notices") if c in df.columns]
    return df.drop(columns=drop).sort_values("sample").reset_index(drop=True)


def _write(tmp_path, name, d) -> Path:
    p = tmp_path / name
    import yaml
    p.write_text(yaml.safe_dump(d, sort_keys=False))
    return p


# ======================================================================== the campaign file

@pytest.mark.parametrize("doc,expected", [
    ({"samples": 3}, "<c>: mission: missing (required); expected a string"),
    ({"mission": "m.yaml", "samples": 3, "vary": [{"name": "m4", "distribution": "normal", "mean": 1}]},
     "<c>: vary[0]: expected std or std_pct (one of them) with distribution 'normal'"),
    ({"mission": "m.yaml", "samples": 3, "vary": [{"name": "m4", "distribution": "uniform", "low": 1}]},
     "<c>: vary[0].high: missing (required by distribution 'uniform')"),
    ({"mission": "m.yaml", "samples": 3, "vary": [{"name": "m4", "distribution": "uniform", "low": 1, "high": 2,
                                                    "mean": 3}]},
     "<c>: vary[0].mean: not used by distribution 'uniform' (it takes high, low)"),
    ({"mission": "m.yaml", "samples": 3, "vary": [{"name": "m44", "distribution": "sequence"}]},
     "<c>: vary[0].name: unknown name 'm44' (did you mean 'm4'?)"),
    ({"mission": "m.yaml", "samples": 3, "grid": [{"name": "m4", "values": [1, 2]}]},
     "<c>: samples: not used with grid"),
    ({"mission": "m.yaml", "grid": [{"name": "m4", "values": [1, 2]}],
      "vary": [{"name": "m4", "distribution": "sequence"}]},
     "<c>: vary[0].name: 'm4' is given twice (also at grid[0])"),
    ({"mission": "m.yaml", "samples": 3, "methd": "lhs"}, "<c>: methd: unknown key (did you mean 'method'?)"),
    ({"mission": "m.yaml", "samples": 0}, "<c>: samples: expected a number >= 1, got 0"),
    ({"mission": "m.yaml"}, "<c>: samples: missing (required)"),
    ({"mission": "m.yaml", "samples": 2, "method": "sobol"}, "<c>: method: expected one of 'random' or 'lhs'"),
    ({"mission": "m.yaml", "samples": 2, "vary": [{"name": "m4", "distribution": "lognormal", "mean": -1,
                                                    "std": 1}]},
     "<c>: vary[0].mean: expected a number > 0"),
])
def test_campaign_file_errors_are_one_line(doc, expected):
    with pytest.raises(ConfigError) as e:
        parse(doc, "<c>")
    msg = str(e.value)
    assert "\n" not in msg
    assert msg.startswith(expected), msg


def test_campaign_file_from_yaml_names_the_file(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("mission: m.yaml\nsamples: 2\nvary:\n  - {name: m4, distribution: normal, mean: 800, std: x}\n")
    with pytest.raises(ConfigError, match=r"c\.yaml: vary\[0\]\.std: expected a number, got 'x'"):
        Campaign.from_yaml(p)
    p.write_text("mission: nowhere.yaml\nsamples: 2\n")
    with pytest.raises(ConfigError, match=r"c\.yaml: mission: .*nowhere\.yaml: no such file"):
        Campaign.from_yaml(p).validate()


# ======================================================================== sampling

def test_grid_is_full_factorial_first_name_slowest():
    spec = parse({"mission": "m.yaml", "grid": [{"name": "m4", "values": [1, 2]},
                                                {"name": "rho", "values": [0.001, 0.002, 0.003]}]}, "<c>")
    s = sampling.draw(spec)
    assert [(d["m4"], d["rho"]) for d in s] == [(1, 0.001), (1, 0.002), (1, 0.003), (2, 0.001), (2, 0.002),
                                                (2, 0.003)]


def test_draws_are_reproducible_and_follow_their_distributions():
    vary = [{"name": "m4", "distribution": "normal", "mean": 800, "std_pct": 10},
            {"name": "atmosphere.wind.speed_kt", "distribution": "uniform", "low": 0, "high": 30},
            {"name": "l1", "distribution": "lognormal", "mean": 40, "std": 4},
            {"name": "mission.integrator", "distribution": "choice", "values": ["paper", "rk4"], "weights": [3, 1]},
            {"name": "atmosphere.turbulence.seed", "distribution": "sequence", "start": 5},
            {"name": "rho", "distribution": "constant", "value": 0.002}]
    spec = parse({"mission": "m.yaml", "samples": 4000, "seed": 7, "vary": vary}, "<c>")
    a, b = sampling.draw(spec), sampling.draw(spec)
    assert a == b
    m4 = np.array([d["m4"] for d in a])
    assert abs(m4.mean() - 800) < 5 and abs(m4.std() - 80) < 4
    w = np.array([d["atmosphere.wind.speed_kt"] for d in a])
    assert w.min() >= 0 and w.max() <= 30 and abs(w.mean() - 15) < 0.6
    ln = np.array([d["l1"] for d in a])
    assert ln.min() > 0 and abs(ln.mean() - 40) < 0.3 and abs(ln.std() - 4) < 0.3
    share = np.mean([d["mission.integrator"] == "rk4" for d in a])
    assert abs(share - 0.25) < 0.03
    assert [d["atmosphere.turbulence.seed"] for d in a[:3]] == [5, 6, 7]
    assert all(d["rho"] == 0.002 for d in a)
    # a name's draws do not change when a name is added after it
    spec2 = parse({"mission": "m.yaml", "samples": 4000, "seed": 7,
                   "vary": vary + [{"name": "m1", "distribution": "uniform", "low": 400, "high": 500}]}, "<c>")
    assert [d["m4"] for d in sampling.draw(spec2)] == list(m4)
    # another seed, other draws
    spec3 = parse({"mission": "m.yaml", "samples": 4000, "seed": 8, "vary": vary}, "<c>")
    assert [d["m4"] for d in sampling.draw(spec3)] != list(m4)


def test_latin_hypercube_fills_every_stratum_once_and_truncation_holds():
    n = 50
    spec = parse({"mission": "m.yaml", "samples": n, "seed": 1, "method": "lhs",
                  "vary": [{"name": "atmosphere.wind.speed_kt", "distribution": "uniform", "low": 0, "high": 10},
                           {"name": "m4", "distribution": "normal", "mean": 800, "std": 100, "low": 700,
                            "high": 850, "decimals": 1}]}, "<c>")
    s = sampling.draw(spec)
    strata = sorted(int(d["atmosphere.wind.speed_kt"] / 10 * n) for d in s)
    assert strata == list(range(n))
    m4 = [d["m4"] for d in s]
    assert min(m4) >= 700 and max(m4) <= 850
    assert all(round(x, 1) == x for x in m4)


# ======================================================================== validation before flying

def test_every_sample_is_validated_before_anything_flies(tmp_path):
    c = Campaign.from_dict({"mission": str(PAPER), "set": LIFT_SET,
                            "grid": [{"name": "m4", "values": [700, 760, -5]}]}, source="camp.yaml")
    with pytest.raises(ConfigError) as e:
        c.run(tmp_path / "out", progress=False)
    msg = str(e.value)
    assert msg.startswith("camp.yaml: sample 2: ") and "m4" in msg and "\n" not in msg, msg
    assert not (tmp_path / "out").exists()  # nothing was started


def test_cli_exit_status_2_for_bad_input(tmp_path):
    from twinlift.cli import campaign as cli
    bad = _write(tmp_path, "bad.yaml", {"mission": str(PAPER), "grid": [{"name": "atmosphere.wind.sped_kt",
                                                                          "values": [1]}]})
    assert cli.main([str(bad), "--out", str(tmp_path / "o")]) == 2
    assert cli.main([str(tmp_path / "none.yaml"), "--out", str(tmp_path / "o")]) == 2
    good = _write(tmp_path, "good.yaml", {"mission": str(PAPER), "samples": 2})
    assert cli.main([str(good), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "mine.txt").write_text("x")
    assert cli.main([str(good), "--out", str(tmp_path / "full")]) == 2
    assert (tmp_path / "full" / "mine.txt").read_text() == "x"


def test_dry_run_prints_the_set_items(tmp_path, capsys):
    from twinlift.cli import campaign as cli
    good = _write(tmp_path, "good.yaml", _small_campaign())
    assert cli.main([str(good), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "6 samples" in out and "--set m4=1200.0" in out


@pytest.mark.parametrize("name,size", [("campaign_envelope", 63), ("campaign_monte_carlo", 200)])
def test_example_campaigns_load_and_every_sample_validates(name, size):
    c = Campaign.from_yaml(ROOT / "examples" / f"{name}.yaml")
    assert c.size == size and c.mission_path.resolve() == PAPER.resolve()
    assert c.validate()  # every sample's mission is valid; one representative per structure
    if name == "campaign_monte_carlo":
        policies = [s["mission.heading.policy"] for s in c.samples]
        assert policies.count("paper") == policies.count("blended") == 100  # Latin hypercube: balanced
        assert max(s["m4"] for s in c.samples) <= 900


# ======================================================================== the folder and the journal

def _header(c):
    return {"fingerprint": c.fingerprint(), "samples": c.size, "campaign_file": c.source}


def test_folder_is_locked_refused_when_full_and_resume_checks_the_campaign(tmp_path):
    c = Campaign.from_dict(_small_campaign(), source="c.yaml")
    out = tmp_path / "out"
    with journal.CampaignFolder(out) as f:
        f.open_journal(_header(c))
        f.record({"sample": 0, "complete": True, "x": 1.0})
        with pytest.raises(OutputError, match=r"is in use by process \d+"):
            journal.CampaignFolder(out, resume=True).__enter__()
    with pytest.raises(ConfigError, match="holds a campaign; use --resume to continue it, --overwrite"):
        journal.CampaignFolder(out).__enter__()
    with pytest.raises(ConfigError, match="exclude each other"):
        journal.CampaignFolder(out, resume=True, overwrite=True).__enter__()
    # a line cut by a kill is dropped; the rows before it are kept
    with open(out / journal.JOURNAL, "ab") as fh:
        fh.write(b'{"type":"sample","row":{"sample":1,"compl')
    with journal.CampaignFolder(out, resume=True) as f:
        done = f.open_journal(_header(c))
        assert list(done) == [0]
    assert (out / journal.JOURNAL).read_bytes().endswith(b"\n")
    # another campaign (here: another seed) is refused
    d = _small_campaign()
    d["seed"] = 12
    c2 = Campaign.from_dict(d, source="c.yaml")
    with journal.CampaignFolder(out, resume=True) as f:
        with pytest.raises(ConfigError, match="--resume: the campaign file differs from that of the campaign in"):
            f.open_journal(_header(c2))
    # overwrite removes the campaign's files only
    (out / "notes.txt").write_text("mine")
    with journal.CampaignFolder(out, overwrite=True) as f:
        assert f.open_journal(_header(c2)) == {}
    assert (out / "notes.txt").read_text() == "mine"


def test_overwrite_removes_only_what_a_campaign_wrote(tmp_path):
    """--overwrite never deletes a file twinlift did not write: a folder with no journal is
    refused, and an overwrite that is not committed (it failed, it was interrupted) leaves
    the old campaign as it was, apart from a killed campaign's temporary files
    (tests/test_nothing_lost.py has the commit)."""
    out = tmp_path / "mine"
    out.mkdir()
    mine = [journal.RUNS, journal.SUMMARY, "fig_histograms.png", ".summary.txt.tmp-12345"]
    for n in mine:
        (out / n).write_text("the user's")
    with pytest.raises(ConfigError, match="holds no twinlift campaign"):
        journal.CampaignFolder(out, overwrite=True).__enter__()
    assert sorted(p.name for p in out.iterdir()) == sorted(mine)      # nothing removed, no lock left
    (out / ".summary.txt.tmp-12345").unlink()
    (out / journal.JOURNAL).write_text("")                               # not a journal twinlift wrote
    with pytest.raises(ConfigError, match="holds no twinlift campaign"):
        journal.CampaignFolder(out, overwrite=True).__enter__()
    (out / journal.JOURNAL).write_text(json.dumps({"type": "header", "format": journal.FORMAT}) + "\n")
    with pytest.raises(OutputError, match="runs.parquet exists and is not a file this campaign wrote"):
        journal.CampaignFolder(out, overwrite=True).__enter__()          # the user's runs.parquet
    for n in (journal.RUNS, journal.SUMMARY):
        (out / n).unlink()
    (out / ".runs.parquet.tmp-999999").write_text("a killed campaign's")   # its temporary file goes
    (out / ".notes.tmp-1").write_text("the user's")                         # a look-alike stays
    with journal.CampaignFolder(out, overwrite=True):
        pass
    assert sorted(p.name for p in out.iterdir() if p.name != journal.LOCK) == [
        ".journal.jsonl", ".notes.tmp-1", "fig_histograms.png"]


def test_report_of_synthetic_rows():
    rows = [{"sample": i, "m4": 700.0 + i, "mission.integrator": ["paper", "rk4"][i % 2], "complete": i != 2,
             "failure_kind": "attitude" if i == 2 else "", "failure_cause": "", "failure_time_s": 4.0 if i == 2 else
             float("nan"), "flown_s": 10.0, "overshoot_ft": 1.0 + i, "claim.attitudes": "holds", "worker": "w"}
            for i in range(5)]
    df = report.runs_frame(rows[::-1], ["m4", "mission.integrator"])
    assert list(df["sample"]) == [0, 1, 2, 3, 4]
    assert df["m4"].dtype == float and df["complete"].dtype == "boolean"
    st = report.statistics(df, ["overshoot_ft"])
    assert st["complete"] == 4 and st["failures_by_kind"] == {"attitude": 1}
    assert st["metrics"]["overshoot_ft"]["median"] == pytest.approx(3.0)  # of 1, 2, 4, 5
    text = report.table_text(st, "c.yaml")
    assert "attitude 1 (20.0 %)" in text
    figs = report.figures(df, ["m4", "mission.integrator"], ["m4", "mission.integrator"], ["overshoot_ft"], "t")
    assert set(figs) == {"fig_histograms", "fig_vs_m4", "fig_vs_mission_integrator", "fig_envelope"}
    assert report.figure_bytes(figs["fig_envelope"])[:4] == b"\x89PNG"
    df2 = pd.read_parquet(__import__("io").BytesIO(report.parquet_bytes(df)))
    assert list(df2.columns) == list(df.columns)


def test_progress_survives_a_closed_or_full_stderr(tmp_path):
    from twinlift.campaign.execution import Progress
    closed = open(tmp_path / "x", "w")
    closed.close()
    for stream in (closed, open("/dev/full", "w")):
        bar = Progress(10, stream=stream)
        for k in range(11):
            bar(k, 0)
        bar(10, 0, final=True)
        assert bar.dead
    lines = []

    class Lines:
        def write(self, text):
            lines.append(text)

        def flush(self):
            pass

        def isatty(self):
            return False
    bar = Progress(20, stream=Lines())
    for k in range(21):
        bar(k, k // 10)
    bar(20, 2, final=True)
    assert len(lines) == 11 and "20/20 (100 %)  failed 2" in lines[-1] and "ETA 0 s" in lines[-1]


# ======================================================================== the embedded cluster

@pytest.fixture(scope="module")
def embedded(tmp_path_factory):
    """The small campaign flown on the embedded cluster (2 workers), with series."""
    out = tmp_path_factory.mktemp("campaign") / "out"
    c = Campaign.from_dict(_small_campaign(), source="small.yaml")
    calls = []
    res = c.run(out, workers=2, progress=lambda done, total, failed: calls.append((done, total, failed)),
                save_series=True)
    return c, res, out, calls


def test_embedded_campaign_writes_every_sample_once(embedded):
    c, res, out, calls = embedded
    df = pd.read_parquet(out / "runs.parquet")
    assert list(df["sample"]) == list(range(6))
    assert calls[-1] == (6, 6, 4)
    for name in ("m4", "mission.failure.max_attitude_deg", "atmosphere.wind.speed_kt", "atmosphere.wind.from_deg"):
        assert name in df.columns
    assert {"height_error_max_ft", "attitude_peak_deg", "claim.attitudes", "check.D_sigma_min", "complete",
            "failure_kind", "failure_cause", "failure_time_s", "wall_time_s", "worker"} <= set(df.columns)
    assert df["worker"].nunique() == 2
    expected = ["campaign.json", "runs.parquet", "summary.txt", "fig_histograms.png", "fig_envelope.png",
                "fig_vs_m4.png", "fig_vs_atmosphere_wind_speed_kt.png", "fig_vs_atmosphere_wind_from_deg.png",
                "fig_vs_mission_failure_max_attitude_deg.png", "samples"]
    assert sorted(f.name for f in out.iterdir() if not f.name.startswith(".")) == sorted(expected)
    lines = (out / journal.JOURNAL).read_text().splitlines()
    ids = [json.loads(x)["row"]["sample"] for x in lines[1:]]
    assert sorted(ids) == list(range(6))
    meta = json.loads((out / "campaign.json").read_text())
    assert meta["status"] == "complete" and meta["cluster"]["kind"] == "embedded"
    for k in ("twinlift", "casadi", "python", "dask", "distributed", "command"):
        assert k in meta["provenance"]
    assert meta["campaign"]["seed"] == 11 and len(meta["samples"]) == 6
    assert meta["samples"][5]["set"][-4:-2] == ["m4=1200.0", "mission.failure.max_attitude_deg=3"]
    assert meta["started"] and meta["ended"]
    s = pd.read_parquet(out / "samples" / "0.parquet")
    assert s["t"].iloc[-1] == pytest.approx(10.0) and "x4" in s.columns


def test_a_failing_sample_is_recorded_and_the_campaign_goes_on(embedded):
    _, res, out, _ = embedded
    df = res.runs.set_index("sample")
    assert list(df["complete"]) == [True, False, True, False, False, False]
    assert list(df["failure_kind"]) == ["", "attitude", "", "attitude", "trim", "trim"]
    assert "beyond failure.max_attitude_deg = 3 deg" in df.loc[1, "failure_cause"]
    assert 0 <= df.loc[1, "failure_time_s"] < 10   # in wind the trim itself may pitch beyond 3 deg
    assert "the trim needs controls outside the limits: theta01" in df.loc[4, "failure_cause"]
    assert np.isnan(df.loc[4, "failure_time_s"])
    assert res.stats["failures_by_kind"] == {"attitude": 2, "trim": 2}
    text = (out / "summary.txt").read_text()
    assert "6 samples, 2 complete (33.3 %), 4 stopped (66.7 %)" in text
    assert "attitude 2 (33.3 %)" in text and "trim 2 (33.3 %)" in text


def test_each_sample_alone_gives_the_same_metrics(embedded):
    c, res, _, _ = embedded
    assert report.metric_names(res.runs)
    for i in (0, 3):
        row = res.runs.set_index("sample").loc[i]
        run = Mission.from_yaml(PAPER, c.overrides(i)).run()
        assert bool(row["complete"]) == run.complete
        for k, v in run.summary["metrics"].items():
            if v is None or (isinstance(v, float) and np.isnan(v)):
                assert np.isnan(row[k]), k                  # not measured, in both
            else:
                assert row[k] == pytest.approx(v, rel=1e-9, abs=1e-12), k
    # and through the --set items twinlift-sim takes
    run = Mission.from_yaml(PAPER, c.set_items(2)).run()
    row = res.runs.set_index("sample").loc[2]
    assert row["height_error_max_ft"] == pytest.approx(run.summary["metrics"]["height_error_max_ft"], rel=1e-9)


# ======================================================================== slow: processes and signals

def _free_env():
    return {**os.environ, "PYTHONUNBUFFERED": "1"}


@pytest.mark.slow
def test_external_scheduler_and_two_workers_give_identical_runs(embedded, tmp_path):
    c, res, _, _ = embedded
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([PY, "-m", "distributed.cli.dask_scheduler", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sched_file)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, env=_free_env())]
    try:
        t0 = time.time()
        while not sched_file.exists() and time.time() - t0 < 60:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        for _ in range(2):
            procs.append(subprocess.Popen([PY, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                                           "--nworkers", "1", "--no-dashboard"], stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL, env=_free_env()))
        from distributed import Client
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=120)
        res2 = c.run(tmp_path / "out", scheduler=address, progress=False)
    finally:
        for p in procs[::-1]:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
    assert res2.cluster["kind"] == "external" and res2.cluster["scheduler"] == address
    df1, df2 = _results_only(res.runs), _results_only(pd.read_parquet(tmp_path / "out" / "runs.parquet"))
    pd.testing.assert_frame_equal(df1, df2, check_exact=True, check_dtype=False)
    assert res2.runs["worker"].nunique() == 2


def _paper_campaign(tmp_path, samples=12, name="mc.yaml") -> Path:
    """The paper's mission (112 s, about 0.5 s a sample), the load mass varied by 1 %."""
    return _write(tmp_path, name, {"mission": str(PAPER), "samples": samples, "seed": 2,
                                   "vary": [{"name": "m4", "distribution": "normal", "mean": 734.59, "std_pct": 1}]})


def _journal_ids(out: Path) -> list[int]:
    lines = (out / journal.JOURNAL).read_text().splitlines()
    return [json.loads(x)["row"]["sample"] for x in lines[1:] if x.strip()]


def _wait_journal(out: Path, n: int, proc, timeout=240):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if proc.poll() is not None:
            raise AssertionError(f"the campaign ended early ({proc.returncode}): {proc.stderr.read()}")
        try:
            if len(_journal_ids(out)) >= n:
                return
        except (OSError, ValueError):
            pass
        time.sleep(0.05)
    proc.kill()
    raise AssertionError("the campaign did not get going")


@pytest.mark.slow
def test_killed_with_sigkill_and_resumed_every_sample_exactly_once(tmp_path):
    camp = _paper_campaign(tmp_path, samples=16)
    out = tmp_path / "out"
    proc = subprocess.Popen([PY, "-m", "twinlift.cli.campaign", str(camp), "--out", str(out), "--workers", "2",
                             "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_free_env())
    _wait_journal(out, 4, proc)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    before = (out / journal.JOURNAL).read_text().splitlines()
    done_before = _journal_ids(out)
    assert 4 <= len(done_before) < 16
    # the kernel released the lock: the folder can be resumed (not "in use")
    r = subprocess.run([PY, "-m", "twinlift.cli.campaign", str(camp), "--out", str(out), "--workers", "2",
                        "--resume", "--quiet"], capture_output=True, text=True, env=_free_env(), timeout=600)
    assert r.returncode == 0, r.stderr
    ids = _journal_ids(out)
    assert sorted(ids) == list(range(16)) and len(ids) == 16       # every sample, exactly once
    after = (out / journal.JOURNAL).read_text().splitlines()
    assert after[:len(before)] == before                           # those done before: not flown again
    df = pd.read_parquet(out / "runs.parquet")
    assert list(df["sample"]) == list(range(16)) and df["complete"].all()
    # a campaign file that changed is refused with one line
    camp.write_text(camp.read_text().replace("seed: 2", "seed: 3"))
    r = subprocess.run([PY, "-m", "twinlift.cli.campaign", str(camp), "--out", str(out), "--resume"],
                       capture_output=True, text=True, env=_free_env(), timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines()[-1].endswith("use --overwrite to start this one again")


@pytest.mark.slow
def test_ctrl_c_stops_cleanly_writes_what_is_done_and_exits_130(tmp_path):
    camp = _paper_campaign(tmp_path, samples=40)
    out = tmp_path / "out"
    proc = subprocess.Popen([PY, "-m", "twinlift.cli.campaign", str(camp), "--out", str(out), "--workers", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_free_env(),
                            start_new_session=True)
    _wait_journal(out, 3, proc)
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in a terminal does: the whole process group
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("twinlift-campaign: interrupted by SIGINT: ") and "--resume continues" in last
    df = pd.read_parquet(out / "runs.parquet")
    assert 3 <= len(df) < 40 and sorted(df["sample"]) == sorted(_journal_ids(out))
    assert json.loads((out / "campaign.json").read_text())["status"] == "interrupted"
    time.sleep(1.0)
    import psutil
    assert not [p for p in psutil.process_iter(["cmdline"]) if str(out) in " ".join(p.info["cmdline"] or [])]


@pytest.mark.slow
def test_a_killed_worker_has_its_sample_flown_elsewhere(tmp_path):
    import psutil
    me = psutil.Process()
    killed = []

    def kill_one_worker(done, total, failed):
        if done >= 2 and not killed:
            workers = [p for p in me.children(recursive=True) if "spawn_main" in " ".join(p.cmdline())]
            assert workers
            workers[0].send_signal(signal.SIGKILL)
            killed.append(workers[0].pid)

    c = Campaign.from_yaml(_paper_campaign(tmp_path, samples=10))
    res = c.run(tmp_path / "out", workers=2, progress=kill_one_worker)
    assert killed
    df = res.runs
    assert list(df["sample"]) == list(range(10)) and df["complete"].all(), df[["failure_kind", "failure_cause"]]
    assert df["worker"].nunique() == 3          # the two workers, then the one that replaced the killed one
    assert sorted(_journal_ids(tmp_path / "out")) == list(range(10))


@pytest.mark.slow
def test_throughput_benchmark_flies_every_sample_and_reports_its_ratios():
    """The throughput figures of docs/campaigns.md come from benchmark_throughput
    (scripts/benchmark.py, section campaign). Speed is not asserted here (a figure of a
    shared machine, measured by the benchmark, never a timed test): this checks that it
    flies every sample with 1 and 2 workers and reports consistent ratios."""
    from twinlift.campaign.bench import benchmark_throughput
    lines = []
    r = benchmark_throughput(PAPER, samples=8, line=lambda *a: lines.append(a))
    w1, w2 = r["workers"][1], r["workers"][2]
    assert w1["complete"] == 8 and w2["complete"] == 8
    for w in (w1, w2):   # each rate is the samples over the execution time
        assert w["samples_per_min"] == pytest.approx(8 * 60.0 / w["execution_s"])
    assert r["speedup"] == pytest.approx(w2["samples_per_min"] / w1["samples_per_min"])
    assert r["pct_of_ideal"] == pytest.approx(100.0 * w2["samples_per_min"] / r["ideal_per_min"]), lines
    assert lines


@pytest.mark.slow
def test_interrupt_from_python_raises_interrupted_and_resume_finishes(tmp_path):
    """The Python API: SIGINT (as Ctrl-C) stops cleanly with twinlift.Interrupted; resume finishes."""
    c = Campaign.from_yaml(_paper_campaign(tmp_path, samples=12))

    sent = []

    def interrupt(done, total, failed):
        if done >= 3 and not sent:
            sent.append(done)
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(Interrupted) as e:
        c.run(tmp_path / "out", workers=2, progress=interrupt)
    assert e.value.exit_code == 130
    n = len(pd.read_parquet(tmp_path / "out" / "runs.parquet"))
    assert 3 <= n < 12
    res = c.run(tmp_path / "out", workers=2, resume=True, progress=False)
    assert list(res.runs["sample"]) == list(range(12))
    assert sorted(_journal_ids(tmp_path / "out")) == list(range(12))


@pytest.mark.parametrize("nx,ny", [(1, 1), (2, 1), (1, 3), (9, 7)])
def test_the_envelope_figure_is_drawn_inside_its_bounds_with_units_on_its_axes(nx, ny):
    """Small grids once cut the legend off at the right edge: every text of the figure (the
    legend with three failure kinds, the axis labels, the title, the cells) lies inside the
    figure once drawn; the axes name the varied keys with their units."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    kinds = ["", "saturation", "attitude", "non_finite"]
    rows = [{"sample": k, "m4": 600.0 + 50 * i, "atmosphere.wind.speed_kt": 5.0 * j, "complete": (i + j) % 4 == 0,
             "failure_kind": kinds[(i + j) % 4], "failure_cause": "", "flown_s": 10.0, "overshoot_ft": 1.0,
             "failure_time_s": float("nan") if (i + j) % 4 == 0 else 4.2}
            for k, (i, j) in enumerate((i, j) for i in range(nx) for j in range(ny))]
    df = report.runs_frame(rows, ["m4", "atmosphere.wind.speed_kt"])
    f = report.fig_envelope(df, ["m4", "atmosphere.wind.speed_kt"], "overshoot_ft", "campaign_envelope")
    FigureCanvasAgg(f)
    renderer = f.canvas.get_renderer()
    f.draw(renderer)
    box = f.bbox
    ax = f.axes[0]
    assert ax.get_xlabel() == "m4 (slug)" and ax.get_ylabel() == "atmosphere.wind.speed_kt (kt)"
    texts = [ax.xaxis.label, ax.yaxis.label, ax.title, *ax.texts, *ax.get_xticklabels(), *ax.get_yticklabels()]
    (legend,) = f.legends
    assert len(legend.get_texts()) == 1 + len({r["failure_kind"] for r in rows} - {""})
    for artist in [legend, *texts]:
        e = artist.get_window_extent(renderer)
        assert box.x0 - 0.5 <= e.x0 and e.x1 <= box.x1 + 0.5 and box.y0 - 0.5 <= e.y0 and e.y1 <= box.y1 + 0.5, \
            (artist, e, box)
