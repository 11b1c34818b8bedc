"""The tiered compile (twinlift.compiled): a cold cache flies on a -O0 build at once, and a
detached background process installs the -O1 library for the next runs.

Checked against the untiered build: the same values to the last bit (both tiers do the same
IEEE operations), the -O1 library in the cache with its record, a lost background build
started again, nothing left behind. conftest turns tiering off for the other tests."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from conftest import BIN, EX, LIFT
from twinlift import compiled
from twinlift.compiled import background, build
from twinlift.compiled import cache as cache_mod

pytestmark = pytest.mark.skipif(compiled.compiler() is None, reason="needs a C compiler")


def _parts():
    x = ca.SX.sym("x", 3)
    a = ca.Function("tier_probe_a", [x], [ca.sin(x) * 2 + ca.exp(-x)])
    b = ca.Function("tier_probe_b", [x], [ca.cos(x) * x[0] + ca.sqrt(1 + x * x)])

    def glue(parts):
        pa, pb = parts
        X = ca.MX.sym("x", 3)
        return ca.Function("tier_probe", [X], [pa(X) * pb(X)])
    return compiled.Parts([a, b], glue)


def _wait_for(pred, limit_s=90.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < limit_s:
        if pred():
            return True
        time.sleep(0.1)
    return False


def _record(lib: Path) -> dict:
    return json.loads(lib.with_name(lib.name + ".json").read_text())


@pytest.fixture
def tiered(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    monkeypatch.setenv("TWINLIFT_CACHE", str(cache))
    monkeypatch.setenv("TWINLIFT_TIERED", "1")
    monkeypatch.delenv("TWINLIFT_CFLAGS", raising=False)
    monkeypatch.setattr(background, "BACKGROUND_DELAY_S", 0.0)
    monkeypatch.setattr(cache_mod, "LOG", compiled.CompileLog())
    loaded = []
    real_load = cache_mod._load

    def load(lib, name, key, expect=None):
        f = real_load(lib, name, key, expect)
        if f is not None:
            loaded.append(lib)
        return f
    monkeypatch.setattr(cache_mod, "_load", load)
    cc = compiled.compiler()
    lib1, _ = compiled.library_path("tier_probe", "probe", cc, compiled.FLAGS)
    lib0, _ = compiled.library_path("tier_probe", "probe", cc, compiled.TIER0_FLAGS)
    return cache, lib0, lib1, loaded


def test_a_cold_cache_flies_on_O0_and_the_background_installs_O1(tiered):
    cache, lib0, lib1, loaded = tiered
    x = [0.3, -1.2, 2.5]
    want = np.array(_parts().glue(_parts().functions())(x)).ravel()   # CasADi's VM
    f0 = compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    (name, lib, pid), = cache_mod.LOG.tier0
    assert (name, lib, loaded) == ("tier_probe", lib1, [lib0]) and pid
    assert _record(lib0)["flags"][0] == "-O0"
    np.testing.assert_allclose(np.array(f0(x)).ravel(), want, rtol=1e-14)
    assert _wait_for(lambda: lib1.exists() and not list(cache.glob(".build-*"))), "no -O1 library"
    assert _record(lib1)["flags"] == list(compiled.FLAGS)
    f1 = compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    assert loaded[-1] == lib1 and len(cache_mod.LOG.tier0) == 1        # no second -O0 build
    assert np.array_equal(np.array(f1(x)).ravel(), np.array(f0(x)).ravel())   # to the last bit
    assert sorted(p.name for p in cache.iterdir() if p.name.startswith(".")) == []


def test_the_background_waits_for_its_run_then_builds(tiered, monkeypatch):
    cache, lib0, lib1, loaded = tiered
    monkeypatch.setattr(background, "BACKGROUND_DELAY_S", 4.0)
    compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    (_, _, pid), = cache_mod.LOG.tier0
    time.sleep(1.5)
    assert not lib1.exists()                   # this process still runs: it waits ...
    os.kill(pid, 0)
    assert _wait_for(lambda: lib1.exists())    # ... at most delay_s


def test_a_lost_background_build_is_started_again(tiered, monkeypatch):
    cache, lib0, lib1, loaded = tiered
    monkeypatch.setattr(background, "BACKGROUND_DELAY_S", 60.0)
    compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    (_, _, pid), = cache_mod.LOG.tier0
    os.kill(pid, signal.SIGKILL)
    assert _wait_for(lambda: not build.lock_busy(lib1), 10)
    monkeypatch.setattr(background, "BACKGROUND_DELAY_S", 0.0)
    compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)   # -O0 loaded, build restarted
    assert loaded == [lib0, lib0] and len(cache_mod.LOG.tier0) == 2 and cache_mod.LOG.tier0[1][2] != pid
    assert _wait_for(lambda: lib1.exists() and len(list(cache.glob(".build-*"))) <= 1)
    build.clear_stale_builds(cache)        # the killed build's folder: its owner is gone
    assert list(cache.glob(".build-*")) == [] and not list(cache.glob(".regen-*"))


def test_a_build_lost_twice_is_done_in_the_foreground(tiered, monkeypatch):
    """A background build that keeps failing must not cost every run a -O0 rebuild: the
    second loss builds -O1 in the run itself, where a failure gets its notice."""
    cache, lib0, lib1, loaded = tiered
    monkeypatch.setattr(background, "BACKGROUND_DELAY_S", 60.0)
    for _ in range(2):
        compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
        os.kill(cache_mod.LOG.tier0[-1][2], signal.SIGKILL)
    assert len(cache_mod.LOG.tier0) == 2 and not cache_mod.LOG.misses[1:]
    compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    assert loaded[-1] == lib1 and len(cache_mod.LOG.tier0) == 2 and len(cache_mod.LOG.misses) == 2
    assert _record(lib1)["flags"] == list(compiled.FLAGS)


def test_no_tiers_for_campaigns_explicit_flags_or_when_turned_off(tiered, monkeypatch):
    cache, lib0, lib1, loaded = tiered
    compiled.compile_cached("tier_probe", "probe", _parts)                # tiered=False: -O1 at once
    assert loaded == [lib1] and not lib0.exists() and cache_mod.LOG.tier0 == []
    monkeypatch.setenv("TWINLIFT_TIERED", "0")
    assert not compiled.tiering()
    monkeypatch.setenv("TWINLIFT_TIERED", "1")
    monkeypatch.setenv("TWINLIFT_CFLAGS", "-O2")
    assert not compiled.tiering()


@pytest.mark.slow
def test_twinlift_sim_cold_tiered_run_gives_the_untiered_results(tmp_path):
    env = dict(os.environ, TWINLIFT_TIERED="1", TWINLIFT_CACHE=str(tmp_path / "c1"))
    sets = [a for s in LIFT for a in ("--set", s)]
    r = subprocess.run([str(BIN / "twinlift-sim"), str(EX / "paper_mission.yaml"), *sets, "--out",
                        str(tmp_path / "a"), "--quiet"], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    notes = [ln for ln in r.stderr.splitlines() if "compiled quickly (-O0" in ln]
    assert len(notes) == 1 and "in the background (process" in notes[0], r.stderr
    env0 = dict(os.environ, TWINLIFT_TIERED="0", TWINLIFT_CACHE=str(tmp_path / "c2"))
    r = subprocess.run([str(BIN / "twinlift-sim"), str(EX / "paper_mission.yaml"), *sets, "--out",
                        str(tmp_path / "b"), "--quiet"], env=env0, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    a = (tmp_path / "a" / "timeseries.csv").read_bytes()
    assert a == (tmp_path / "b" / "timeseries.csv").read_bytes()
    assert _wait_for(lambda: len(list((tmp_path / "c1").glob("step_*.so"))) == 2
                     and not list((tmp_path / "c1").glob(".build-*")), 180)


# ------------------------------------------------- the caller's work while the compiler runs

def test_meanwhile_runs_once_while_the_first_compiler_runs_and_once_on_a_hit(tiered, monkeypatch):
    cache, lib0, lib1, loaded = tiered
    seen = []

    def trim():  # what Mission.prepare does here: the trim, while the step compiles
        builds = list(cache.glob(".build-*"))
        seen.append({"building": len(builds) == 1, "source": sorted(p.name for p in builds[0].glob("*.c"))
                     if builds else [], "installed": lib1.exists()})
    compiled.compile_cached("tier_probe", "probe", _parts, meanwhile=trim)
    # one call, with the first part's source written and its compiler started, nothing installed
    assert seen == [{"building": True, "source": ["tier_probe_a.c"], "installed": False}]
    compiled.compile_cached("tier_probe", "probe", _parts, meanwhile=trim)   # a hit: called at once
    assert len(seen) == 2 and seen[1]["installed"] and not seen[1]["building"]
    monkeypatch.setenv("TWINLIFT_JIT", "0")                                   # CasADi's VM: still once
    compiled.compile_cached("tier_probe", "probe", _parts, meanwhile=trim)
    assert len(seen) == 3


@pytest.mark.parametrize("error", [ValueError("the trim failed"), OSError("disk full in the trim")])
def test_an_error_in_meanwhile_ends_the_build_and_is_not_taken_for_a_compile_failure(tiered, error):
    cache, lib0, lib1, loaded = tiered

    def trim():
        raise error
    with pytest.raises(type(error)) as got:
        compiled.compile_cached("tier_probe", "probe", _parts, meanwhile=trim)
    assert got.value is error                        # not a VM fallback with a "compilation failed"
    assert cache_mod.LOG.fallbacks == [] and not lib1.exists() and not list(cache.glob(".build-*"))


def test_a_run_during_the_background_build_flies_on_O0_with_a_notice_and_restarts_nothing(
        tiered, monkeypatch, caplog):
    """A notebook's second run right after a cold one: the background build still waits
    for this process (delay_s) but already holds the -O1 library's lock, so the -O0
    library is used again and the build is not taken for lost (no second build, no marker)."""
    cache, lib0, lib1, loaded = tiered
    monkeypatch.setattr(background, "BACKGROUND_DELAY_S", 6.0)
    compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    assert _wait_for(lambda: build.lock_busy(lib1), 4.0)    # taken before its wait ends
    with caplog.at_level("WARNING", logger="twinlift"):
        compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    assert loaded == [lib0, lib0] and len(cache_mod.LOG.tier0) == 1
    assert not lib0.with_name(lib0.name + ".restarted").exists()
    assert any("flying on the quick -O0 build" in r.getMessage() for r in caplog.records)
    assert _wait_for(lambda: lib1.exists() and not list(cache.glob(".build-*")), 60)


def test_a_library_installed_while_the_O0_one_was_loaded_is_used_at_once(tiered, caplog):
    """compile_cached found no -O1 library, took the -O0 one, and by then the background had
    installed the -O1 library: that one is returned, with no "still running" notice."""
    cache, lib0, lib1, loaded = tiered
    compiled.compile_cached("tier_probe", "probe", _parts, tiered=True)
    assert _wait_for(lambda: lib1.exists() and not list(cache.glob(".build-*")), 60)
    cc = compiled.compiler()
    _, key1 = compiled.library_path("tier_probe", "probe", cc, compiled.FLAGS)
    with caplog.at_level("WARNING", logger="twinlift"):
        f = cache_mod._tiered("tier_probe", "probe", _parts, cc, lib1, key1, time.perf_counter(), None)
    assert loaded[-2:] == [lib0, lib1] and len(cache_mod.LOG.tier0) == 1
    assert not any("still running" in r.getMessage() for r in caplog.records)
    x = [0.3, -1.2, 2.5]
    np.testing.assert_array_equal(np.array(f(x)).ravel(), np.array(compiled.compile_cached(
        "tier_probe", "probe", _parts)(x)).ravel())


def test_a_folder_in_place_of_the_O1_library_is_one_line_not_a_rebuild_every_run(tiered):
    """Issue 27 item 15: a folder where the -O1 library belongs used to make every run rebuild and
    fall back to the VM; now it is named in one line (InstallationError, exit 6) and left alone."""
    from twinlift.errors import InstallationError, one_line
    cache, lib0, lib1, loaded = tiered
    lib1.mkdir(parents=True)
    (lib1 / "mine.txt").write_text("a user's\n")
    for tier0 in (True, False):
        with pytest.raises(InstallationError) as err:
            compiled.compile_cached("tier_probe", "probe", _parts, tiered=tier0)
        line = one_line(err.value)
        assert line.startswith(f"{lib1}: a folder stands where the compile cache keeps a compiled function"), line
        assert "\n" not in str(err.value)
    assert (lib1 / "mine.txt").read_text() == "a user's\n"         # not removed
    assert not lib0.exists()                                         # nothing built before the refusal
