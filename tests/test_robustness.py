"""Nothing lost, nothing hung (issue 11): one test per defect found by the adversarial pass
over the CLIs, numbered as in the issue. Kill tests use real signals on real child
processes; the disk-full test a file-size limit (RLIMIT_FSIZE, as `ulimit -f`).

The guarantees (README "Robustness", docs/robustness.md): the old results stay until the
new ones are complete; files twinlift did not write are never touched; a folder is used by
one run at a time; inputs are bounded; a damaged compile cache is rebuilt; every failure is
one line with its own exit status and leaves nothing that looks complete.
"""

from __future__ import annotations

import hashlib
import json
import os
import resource
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from conftest import BIN, EX
from twinlift import compiled, model, notices
from twinlift.compiled import build
from twinlift.model import params
from twinlift.errors import ConfigError

SHORT = "mission:\n  end_time_s: 1\noutput:\n  figures: false\n"
LONG = "mission:\n  end_time_s: 3000\noutput:\n  figures: false\n  formats: [csv]\n"


def sim(cwd, *args, env=None, timeout=300, **kw):
    """twinlift-sim as a child process: (returncode, stdout, stderr)."""
    r = subprocess.run([str(BIN / "twinlift-sim"), *args], cwd=cwd, capture_output=True, text=True,
                       env={**os.environ, **(env or {})}, timeout=timeout, **kw)
    return r.returncode, r.stdout, r.stderr


def start(cwd, *args, env=None, **kw):
    return subprocess.Popen([str(BIN / "twinlift-sim"), *args], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, **(env or {})},
                            start_new_session=True, **kw)


def wait_for(proc, text, timeout=240):
    t0, seen = time.time(), []
    while time.time() - t0 < timeout:
        line = proc.stderr.readline()
        if not line:
            break
        seen.append(line)
        if text in line:
            return seen
    proc.kill()
    raise AssertionError(f"no {text!r}: " + "".join(seen))


def digests(folder: Path) -> dict:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


@pytest.fixture
def mission_file(tmp_path):
    (tmp_path / "m.yaml").write_text(SHORT)
    return tmp_path


@pytest.fixture
def old_results(mission_file):
    """A folder with the results of a first, complete run (twinlift's own files)."""
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--quiet")
    assert rc == 0, err
    return mission_file / "out"


# ---------------------------------------------------------------- 1. --overwrite loses data

def test_1_failed_trim_keeps_old_results_and_user_files(old_results):
    (old_results / "notes.txt").write_text("mine\n")
    before = digests(old_results)
    rc, _, err = sim(old_results.parent, "m.yaml", "--out", "out", "--overwrite", "--set", "m4=9e4")
    assert rc == 3 and "the trim failed" in err
    assert digests(old_results) == before  # nothing of the old run was removed


def test_1_user_files_with_twinlift_names_are_never_touched(mission_file):
    out = mission_file / "out"
    out.mkdir()
    (out / "summary.json").write_text('{"mine": true}\n')
    (out / "fig05_load_x.png").write_text("my picture\n")
    before = digests(out)
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--overwrite", "--set", "m4=1e300")
    assert rc in (2, 3) and "Traceback" not in err
    assert digests(out) == before
    # a run that would write over them is refused, and touches nothing either
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--overwrite")
    assert rc == 5 and "summary.json exists and is not a file twinlift wrote" in err
    assert digests(out) == before


@pytest.mark.slow
def test_1_sigterm_during_a_cold_compile_keeps_old_results(old_results, tmp_path):
    before = digests(old_results)
    proc = start(old_results.parent, "m.yaml", "--out", "out", "--overwrite",
                 env={"TWINLIFT_CACHE": str(tmp_path / "empty-cache")})
    time.sleep(3.0)  # trimmed, compiling (a cold compile takes several seconds)
    assert proc.poll() is None
    os.killpg(proc.pid, signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143 and "nothing written, the output folder is as it was" in err
    assert digests(old_results) == before


def test_1_overwrite_replaces_only_twinlifts_files(old_results):
    (old_results / "notes.txt").write_text("mine\n")
    first = json.loads((old_results / "summary.json").read_text())
    rc, _, err = sim(old_results.parent, "m.yaml", "--out", "out", "--overwrite", "--set", "mission.end_time_s=0.5")
    assert rc == 0, err
    assert (old_results / "notes.txt").read_text() == "mine\n"
    second = json.loads((old_results / "summary.json").read_text())
    assert first["steps"] == 80 and second["steps"] == 40


# ---------------------------------------------------------------- 2. no lock on the folder

@pytest.mark.slow
def test_2_a_second_run_into_a_busy_folder_is_refused_and_a_killed_runs_lock_is_cleared(tmp_path):
    (tmp_path / "m.yaml").write_text(LONG)
    first = start(tmp_path, "m.yaml", "--out", "out")
    wait_for(first, "flying")
    rc, _, err = sim(tmp_path, "m.yaml", "--out", "out", "--overwrite")
    assert rc == 5 and err.count("\n") == 1
    assert f"is in use by process {first.pid}" in err and "twinlift-sim m.yaml --out out" in err
    os.killpg(first.pid, signal.SIGKILL)  # no chance to clean up
    first.wait(timeout=30)
    (tmp_path / "m.yaml").write_text(SHORT)
    rc, _, err = sim(tmp_path, "m.yaml", "--out", "out", "--overwrite", "--quiet")
    assert rc == 0, err  # the stale lock (and the killed run's staging folder) are gone
    assert not [p for p in tmp_path.iterdir() if "partial" in p.name or "lock" in p.name]


# ---------------------------------------------------------------- 3. YAML alias bomb

def test_3_alias_bomb_is_refused_at_once_in_constant_memory(tmp_path):
    lines = ["a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for k in range(1, 9):
        lines.append(f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]")
    lines.append("mission: {end_time_s: *a8}")
    (tmp_path / "bomb.yaml").write_text("\n".join(lines) + "\n")  # 9^9 = 387 million numbers
    assert (tmp_path / "bomb.yaml").stat().st_size < 600
    t0 = time.perf_counter()
    r = subprocess.run([str(BIN / "twinlift-trim"), "bomb.yaml"], cwd=tmp_path, capture_output=True, text=True,
                       timeout=60, preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30)))
    elapsed = time.perf_counter() - t0
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert "expands to more than 200,000 values" in r.stderr
    assert elapsed < 10  # interpreter start and imports; the refusal itself is immediate


# ---------------------------------------------------------------- 4. size bounds

def test_4_sizes_are_bounded_with_the_limit_named(tmp_path):
    from twinlift import config
    big = tmp_path / "big.yaml"
    with open(big, "w") as fh:
        fh.write("mission:\n  segments:\n")
        fh.write("    - {channel: xbar, start_s: 0, duration_s: 1, target_ft: 1}\n" * 20000)
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=r"more than a mission file may have \(1,000,000 bytes\)"):
        config.load(big)
    assert time.perf_counter() - t0 < 1.0
    many = tmp_path / "many.yaml"
    many.write_text("mission:\n  end_time_s: 20000\n  segments:\n" +
                    "".join(f"    - {{channel: xbar, start_s: {k}, duration_s: 1, target_ft: {k}}}\n"
                            for k in range(10001)))
    with pytest.raises(ConfigError, match=r"mission.segments: expected at most 10000 items, got 10001"):
        config.load(many)
    long = tmp_path / "long.yaml"
    long.write_text("output:\n  folder: " + "x" * 5000 + "\n")
    with pytest.raises(ConfigError, match="at most 4096 characters"):
        config.load(long)


# ---------------------------------------------------------------- 5. a self-checking compile cache

def _small_function():
    import casadi as ca
    x = ca.SX.sym("x", 3)
    return ca.Function("robustness_probe", [x], [ca.sin(x) * 2 + x[0]])


@pytest.mark.parametrize("damage", ["truncated", "garbled", "empty", "another function's", "no record"])
def test_5_a_damaged_cache_entry_is_rebuilt_with_a_notice(tmp_path, monkeypatch, caplog, damage):
    monkeypatch.setenv("TWINLIFT_CACHE", str(tmp_path / "cache"))
    f = _small_function()
    g = compiled.compile_function(f)
    (lib,) = (tmp_path / "cache").glob("robustness_probe_*.so")
    want = np.array(g([0.1, 0.2, 0.3])).ravel()
    data = lib.read_bytes()

    def replace(content: bytes):  # a new file under the name: this process has the old one mapped
        tmp = lib.with_name("damaged.tmp")
        tmp.write_bytes(content)
        os.replace(tmp, lib)
    if damage == "truncated":
        replace(data[:len(data) // 2])
    elif damage == "garbled":
        replace(data[:1000] + bytes(b ^ 0x5A for b in data[1000:3000]) + data[3000:])
    elif damage == "empty":
        replace(b"")
    elif damage == "another function's":
        import casadi as ca
        y = ca.SX.sym("y", 3)
        compiled.compile_function(ca.Function("other_probe", [y], [y * 3]))
        (olib,) = (tmp_path / "cache").glob("other_probe_*.so")
        replace(olib.read_bytes())
    else:
        lib.with_name(lib.name + ".json").unlink()
    caplog.set_level("WARNING", logger="twinlift")
    notices._SAID.clear()
    g2 = compiled.compile_function(f)  # would be SIGBUS, SIGSEGV or "internal error" untested
    np.testing.assert_array_equal(np.array(g2([0.1, 0.2, 0.3])).ravel(), want)
    notes = [r.getMessage() for r in caplog.records if "is not usable" in r.getMessage()]
    assert len(notes) == 1 and "\n" not in notes[0] and "rebuilding it" in notes[0]


@pytest.mark.skipif(compiled.compiler() is None, reason="needs a C compiler")
def test_5_processes_needing_the_same_library_compile_it_once(tmp_path, monkeypatch):
    """A second process that needs a library being built waits for the build's lock and then
    loads it: it compiles nothing (test workers, campaign workers, two terminals)."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("TWINLIFT_CACHE", str(cache))
    cc, flags = compiled.compiler(), compiled.default_flags()
    lib, key = compiled.library_path("lock_probe", "probe", cc, flags)
    child = textwrap.dedent("""
        import json, casadi as ca
        from twinlift import compiled
        x = ca.SX.sym("x", 3)
        g = compiled.compile_cached("lock_probe", "probe", lambda: ca.Function("lock_probe", [x], [ca.sin(x) * 2 + x[0]]))
        print(json.dumps({"hits": len(compiled.LOG.hits), "misses": len(compiled.LOG.misses),
                          "value": float(g([0.1, 0.2, 0.3])[1])}))
    """)
    env = dict(os.environ, TWINLIFT_CACHE=str(cache))
    with build.build_lock(lib):
        proc = subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, env=env)
        time.sleep(2.0)
        assert proc.poll() is None, proc.communicate()   # it waits for the lock ...
        f = _small_function()
        build.build_library(ca.Function("lock_probe", f.sx_in(), f.call(f.sx_in())), "lock_probe", cc, flags, lib, key)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    rep = json.loads(out)
    assert (rep["hits"], rep["misses"]) == (1, 0)         # ... and loads what this one built
    assert rep["value"] == pytest.approx(2 * np.sin(0.2) + 0.1, rel=1e-14)


@pytest.mark.slow
def test_5_a_truncated_step_library_is_rebuilt_by_the_cli(tmp_path):
    cache = tmp_path / "cache"
    (tmp_path / "m.yaml").write_text(SHORT)
    rc, _, err = sim(tmp_path, "m.yaml", "--out", "a", "--quiet", env={"TWINLIFT_CACHE": str(cache)})
    assert rc == 0, err
    (lib,) = [p for p in cache.glob("step_*.so")]
    lib.write_bytes(lib.read_bytes()[:4096])
    rc, _, err = sim(tmp_path, "m.yaml", "--out", "b", "--quiet", env={"TWINLIFT_CACHE": str(cache)})
    assert rc == 0, err
    assert "notice: compiled code step_" in err and "rebuilding it" in err


# ---------------------------------------------------------------- 6. NaN residuals and slack cables

@pytest.mark.parametrize("item", ["m4=1e-300", "h1=1e300", "system.parameters.Ixx1=1e-300", "rho=1e-300"])
def test_6_absurd_parameters_are_refused_before_the_trim(tmp_path, item):
    # each of these "trimmed (residual nan)" and printed bare NaN as --json: now refused at
    # validation (the parameters' plausible ranges, twinlift.model.params.RANGES), exit 2
    (tmp_path / "m.yaml").write_text(SHORT)
    r = subprocess.run([str(BIN / "twinlift-trim"), "m.yaml", "--json", "--set", item], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stdout == "" and r.stderr.count("\n") == 1, r.stderr
    assert "expected" in r.stderr and "Traceback" not in r.stderr


def test_6_a_non_finite_trim_is_a_trim_error_and_json_is_strict():
    from twinlift.io import results
    from twinlift.model.structure import Structure
    from twinlift.flight import trim
    from twinlift.errors import TrimError
    with pytest.raises(TrimError, match="not finite") as err:  # below the validated range
        trim.trim(Structure(), params.defaults(), 1e-300)
    assert "\n" not in str(err.value)
    text = results.json_text({"residual": float("nan"), "T": [float("inf"), 1.0]}, indent=None)
    assert json.loads(text) == {"residual": None, "T": [None, 1.0]} and "NaN" not in text


def test_6_a_trim_that_needs_a_slack_cable_is_refused():
    from twinlift.flight import trim
    from twinlift.errors import TrimError
    with pytest.raises(TrimError, match="slack cable: T3 = -5"):
        trim._check_tensions(np.array([12000.0, 12000.0, -5.0, 16000.0]))
    with pytest.raises(TrimError, match="slack cable"):
        trim._check_tensions(np.array([np.nan, 1.0, 1.0, 1.0]))


# ---------------------------------------------------------------- 7. an interrupt during a cold compile

def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")[:200]
    except OSError:
        return "(gone)"


def _processes_with_env(marker: str) -> list[int]:
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if marker.encode() in (d / "environ").read_bytes():
                    pids.append(int(d.name))
            except OSError:
                pass
    return pids


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_7_an_interrupted_cold_compile_leaves_no_compiler_and_no_files(tmp_path, sig):
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    cache = tmp_path / "cache"
    (tmp_path / "m.yaml").write_text(SHORT)
    marker = f"TWINLIFT_TEST_MARK={tmp_path.name}"
    proc = start(tmp_path, "m.yaml", "--out", "out",
                 env={"TWINLIFT_CACHE": str(cache), "TMPDIR": str(tmpdir), "TWINLIFT_TEST_MARK": tmp_path.name})
    time.sleep(3.5)
    assert proc.poll() is None
    proc.send_signal(sig)  # to the Python process only: the compilers are not told
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == (130 if sig == signal.SIGINT else 143), err
    # no cc1 or as left running: the killed compilers may take a moment to go on a loaded
    # machine (CI runs two test workers beside them), a process left running stays
    left = _processes_with_env(marker)
    for _ in range(50):
        if not left:
            break
        time.sleep(0.2)
        left = _processes_with_env(marker)
    assert left == [], [(pid, _cmdline(pid)) for pid in left]
    assert list(tmpdir.iterdir()) == []       # and no assembler file
    assert not [p for p in cache.rglob("*") if p.name.startswith(".build")]


# ---------------------------------------------------------------- 8. step counts

@pytest.mark.parametrize("item,words", [("mission.end_time_s=1e9", "expected at most 1,000,000 steps"),
                                        ("mission.time_step_s=1e-9", "expected at most 1,000,000 steps"),
                                        ("mission.end_time_s=1e308", "expected at most 1,000,000 steps")])
def test_8_step_counts_are_bounded_at_validation(mission_file, item, words):
    t0 = time.perf_counter()
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--set", item)
    assert rc == 2 and words in err and err.count("\n") == 1 and "MemoryError" not in err
    assert time.perf_counter() - t0 < 30  # refused before the trim and the compile
    assert not (mission_file / "out").exists()


# ---------------------------------------------------------------- 9. disk full, read-only, in the way

def test_9_file_size_limit_is_one_line_exit_5_and_nothing_complete(mission_file):
    limit = 2_000_000  # bytes: the 1-s mission's CSV (80 rows) fits, a 30-s one does not
    (mission_file / "m.yaml").write_text(SHORT.replace("end_time_s: 1", "end_time_s: 30"))

    def fsize():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--quiet", preexec_fn=fsize)
    assert rc == 5, err
    assert err.strip().splitlines()[-1].startswith("twinlift-sim: ") and "file-size limit" in err
    assert "Traceback" not in err and "internal error" not in err
    assert not (mission_file / "out").exists()  # nothing that looks complete (nor the folder)


def test_9_a_read_only_folder(mission_file):
    ro = mission_file / "ro"
    ro.mkdir()
    mounted = False
    if os.geteuid() == 0:  # root ignores permissions: a read-only bind mount instead
        ok = subprocess.run(["mount", "--bind", str(ro), str(ro)], capture_output=True).returncode == 0
        mounted = ok
        ok = ok and subprocess.run(["mount", "-o", "remount,bind,ro", str(ro)], capture_output=True).returncode == 0
        if not ok:
            if mounted:
                subprocess.run(["umount", str(ro)])
            pytest.skip("running as root without mount: cannot make a read-only folder here")
    else:
        ro.chmod(0o555)
    try:
        rc, _, err = sim(mission_file, "m.yaml", "--out", "ro/out")
    finally:
        if mounted:
            subprocess.run(["umount", str(ro)])
        ro.chmod(0o755)
    assert rc == 5 and err.count("\n") == 1, err
    assert ("read-only" in err or "permission denied" in err) and "ro/out" in err


def test_9_a_folder_in_the_way_of_a_result_file(old_results):
    (old_results / "timeseries.csv").unlink()
    (old_results / "timeseries.csv").mkdir()
    rc, _, err = sim(old_results.parent, "m.yaml", "--out", "out", "--overwrite", "--quiet")
    assert rc == 5 and "a folder named timeseries.csv is in the way" in err
    assert (old_results / "timeseries.csv").is_dir() and (old_results / "summary.json").is_file()


def test_9_a_failed_figure_keeps_the_finished_csv(tmp_path, monkeypatch, capsys):
    from twinlift.io import plots
    from twinlift.cli import sim as sim_cli
    from twinlift.errors import OutputError

    def broken(*a, **k):
        raise OutputError("fig05_load_x.png: writing the figure failed (no space left on the device)")
    monkeypatch.setattr(plots, "save", broken)
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 1\n")
    rc = sim_cli.main(["m.yaml", "--out", "out", "--quiet"])
    err = capsys.readouterr().err
    assert rc == 5 and "writing the figure failed" in err
    assert (tmp_path / "out" / "timeseries.csv").is_file()
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["complete"] and "no space left" in summary["figures_failed"]


# ---------------------------------------------------------------- 10. the progress bar

def test_10_closed_or_full_stderr_does_not_stop_the_run(mission_file):
    # stderr closed (fd 2 not open): Python's sys.stderr is None
    r = subprocess.run([str(BIN / "twinlift-sim"), "m.yaml", "--out", "a"], cwd=mission_file,
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, timeout=300,
                       preexec_fn=lambda: os.close(2))
    assert r.returncode == 0
    with open("/dev/full", "w") as full:
        r = subprocess.run([str(BIN / "twinlift-sim"), "m.yaml", "--out", "b"], cwd=mission_file,
                           stdout=subprocess.PIPE, stderr=full, text=True, timeout=300)
    assert r.returncode == 0
    for d in ("a", "b"):
        assert json.loads((mission_file / d / "summary.json").read_text())["complete"]


# ---------------------------------------------------------------- 11. leftovers of a killed run

@pytest.mark.slow
def test_11_a_killed_runs_leftovers_are_removed_by_the_next_run(tmp_path):
    (tmp_path / "m.yaml").write_text(LONG)
    proc = start(tmp_path, "m.yaml", "--out", "out")
    wait_for(proc, "flying")
    time.sleep(1.0)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert [p for p in tmp_path.iterdir() if ".partial-" in p.name]  # the staging folder stayed
    (tmp_path / "m.yaml").write_text(SHORT)
    rc, _, err = sim(tmp_path, "m.yaml", "--out", "out", "--quiet")
    assert rc == 0, err
    assert not [p for p in tmp_path.iterdir() if ".partial-" in p.name or "lock" in p.name]


# ---------------------------------------------------------------- 12. the VM fallback says so

@pytest.mark.parametrize("env,why", [({"TWINLIFT_JIT": "0"}, "TWINLIFT_JIT=0"),
                                     ({"CC": "", "PATH": "/nonexistent"}, "no C compiler found")])
def test_12_the_vm_fallback_is_one_notice(mission_file, env, why):
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--quiet", env=env)
    assert rc == 0, err
    notes = [ln for ln in err.splitlines() if "virtual machine" in ln]
    assert len(notes) == 1 and why in notes[0] and notes[0].startswith("twinlift-sim: notice: ")


# ---------------------------------------------------------------- 13. messages

def test_13_no_warnings_leak_and_set_items_are_cut_and_escaped(mission_file):
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--set", "m4=1e-300")
    assert "Warning" not in err and "warning" not in err and err.count("\n") <= 4
    huge = "mission.integrator=" + "x" * 120_000  # a command line holds at most 128 kB an argument
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--set", huge)
    assert rc == 2 and len(err) < 400 and err.count("\n") == 1
    rc, _, err = sim(mission_file, "m.yaml", "--out", "out", "--set", "mission.integrator=\x1b[31mred")
    assert rc == 2 and "\x1b" not in err and "\\x1b" in err


def test_13_out_with_dot_dot_leaves_no_stray_folder(mission_file):
    rc, _, err = sim(mission_file, "m.yaml", "--out", "a/../b", "--quiet")
    assert rc == 0, err
    assert (mission_file / "b" / "summary.json").is_file() and not (mission_file / "a").exists()


@pytest.mark.parametrize("text,words", [
    ("system:\n  limits_deg: {theta0: [-131, 29]}\n", "expected limits within [-10, 45] deg"),
    ("mission:\n  end_time_s: 1:30\n", "expected a number, got '1:30'"),
    ("mission:\n  end_time_s: 0x10\n", "expected a number, got '0x10'"),
    ("output:\n  figures: yes\n", "expected true or false, got 'yes'"),
])
def test_13_yaml_11_surprises_and_absurd_limits_are_refused(tmp_path, text, words):
    from twinlift import config
    (tmp_path / "m.yaml").write_text(text)
    with pytest.raises(ConfigError) as err:
        config.load(tmp_path / "m.yaml")
    assert words in str(err.value)


# ---------------------------------------------------------------- 14. the Python API

def test_14_model_functions_check_their_arguments():
    P = params.defaults()
    x = np.zeros(48)
    for fn in (model.project, model.energy, model.points, model.length_error, model.momentum):
        with pytest.raises(ConfigError, match="x: expected 48 numbers, got 47"):
            fn(np.zeros(47), P)
        with pytest.raises(ConfigError, match="x: expected 48 numbers, got None"):
            fn(None, P)
        with pytest.raises(ConfigError, match="x: expected real numbers, got complex ones"):
            fn(x + 1j, P)
    with pytest.raises(ConfigError, match=r"parameter m4: expected a number from 1 to 100000 \(slug: a 32-lb to a 3.2-million-lb body\), got -1"):
        model.multibody(x, np.zeros(24), dict(P, m4=-1.0))
    with pytest.raises(ConfigError, match="parameter m4: expected a number from 1 to 100000"):
        model.energy(x, dict(P, m4=0.0))
    with pytest.raises(ConfigError, match="w: expected 24 numbers, got 3"):
        model.multibody(x, np.zeros(3), P)
    with pytest.raises(ConfigError) as err:
        model.energy(x, P, cables="rubber")
    assert "\n" not in str(err.value)


def test_missing_manifest_is_one_line_exit_6(tmp_path):
    """generated/manifest.json unreadable (a broken install): the tool says so in one line
    with exit 6 (InstallationError), not a traceback at import."""
    script = (
        "import importlib.resources as r, pathlib, sys\n"
        "orig = r.files\n"
        "r.files = lambda pkg: pathlib.Path('/nonexistent') if pkg == 'twinlift.generated' else orig(pkg)\n"
        "from twinlift.cli import sim\n"
        f"sys.exit(sim.main([{str(EX / 'paper_mission.yaml')!r}, '--out', 'o']))\n")
    r = subprocess.run([str(BIN / "python"), "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 6, r.stderr
    assert "Traceback" not in r.stderr and r.stderr.count("\n") == 1
    assert "manifest.json" in r.stderr and "make generate" in r.stderr
    assert not (tmp_path / "o").exists()


def test_equations_tool_missing_install_is_exit_6(tmp_path):
    """twinlift-equations with generated/ missing: one line, exit 6 like every other tool."""
    script = (
        "import importlib.resources as r, pathlib, sys\n"
        "orig = r.files\n"
        "r.files = lambda pkg: pathlib.Path('/nonexistent') if pkg == 'twinlift.generated' else orig(pkg)\n"
        "from twinlift.cli import equations\n"
        "sys.exit(equations.main(['heli1-moment']))\n")
    r = subprocess.run([str(BIN / "python"), "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 6, r.stderr
    assert "Traceback" not in r.stderr and r.stderr.count("\n") == 1 and "make generate" in r.stderr
