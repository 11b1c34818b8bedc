"""One sample, flown where Dask puts it: trim, prepare, fly, score, and the row it gives.

This module runs inside the worker processes (it is what the tasks call), so it keeps what
one sample can hand to the next in the same process:
- the base mission, parsed once per process (keyed by a hash of its document);
- the trims, keyed by everything in the resolved mission the trim depends on: a sample that
  varies only what the trim does not see (TRIM_INDEPENDENT: the flight plan, turbulence,
  gusts, the SAS, the output) reuses the trim instead of solving it again; any other
  change (a mass, the wind, an aerodynamic coefficient) trims again. The trim is
  deterministic (it starts from the same guess every time), so a reused trim is the trim
  the sample would have computed;
- the compiled steps (twinlift.flight.simulate.Stepper), pooled by their structure (cables,
  integrator, flapping, controller rotor): the compiled code depends only on structure,
  never on numbers, so every sample of that structure flies the same loaded step. A step
  is checked out by one sample at a time (threads of one worker never share one).
Nothing here changes a result: a sample flown by a campaign and the same mission flown
alone (twinlift.Mission.from_yaml(mission, overrides).run()) give the same numbers.

A sample never raises: a trim failure, a run-time failure, any exception is recorded in
its row (failure_kind, failure_cause) and the campaign goes on.
"""

from __future__ import annotations

import collections
import contextlib
import hashlib
import json
import logging
import os
import socket
import tempfile
import threading
import time
from pathlib import Path

#: key paths of the resolved mission the trim does not depend on (twinlift.flight.mission.Mission.trim
#: reads the system's parameters, density, aerodynamics and limits, the trim section and the
#: steady wind; it never reads these)
TRIM_INDEPENDENT = (("mission",), ("output",), ("atmosphere", "turbulence"), ("atmosphere", "gusts"),
                    ("atmosphere", "controller_knows"), ("system", "sas"))
#: the columns of a sample's row (run_sample) other than sample, the varied values, the
#: metrics and claim.* / check.*: those before the metrics, those after them (report's order)
FIXED_FIRST = ("complete", "failure_kind", "failure_cause", "failure_time_s", "flown_s")
FIXED_LAST = ("all_paper_claims_hold", "trim_reused", "trim_s", "prepare_s", "flight_s", "wall_time_s",
              "worker", "notices")
#: columns that differ between two campaigns of the same samples (where and how fast)
NON_RESULTS = ("trim_reused", "trim_s", "prepare_s", "flight_s", "wall_time_s", "worker")
#: a row's failure_kind when the sample did not stop in flight: a twinlift.errors.FailureKind
#: when a run-time check stopped it, Interrupted.KIND when a signal did; else no trim, a
#: mission not valid with the sample's values, any other error (the traceback's last line),
#: the workers died under it (campaign.execution)
TRIM, CONFIG, ERROR, WORKER_DIED = "trim", "config", "error", "worker_died"
MAX_TRIMS = 256        # trims kept per worker process
MAX_BASES = 4          # base missions kept per worker process

_lock = threading.Lock()
_bases: collections.OrderedDict = collections.OrderedDict()
_trims: collections.OrderedDict = collections.OrderedDict()
_steppers: dict[str, list] = {}
_local = threading.local()
_installed = False


def document_key(doc: dict) -> str:
    """A stable hash of a YAML document (sorted keys, exact floats)."""
    text = json.dumps(doc, sort_keys=True, default=repr, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def trim_key(mission) -> str:
    """A hash of everything in the resolved mission the trim depends on."""
    d = mission.to_dict()
    for path in TRIM_INDEPENDENT:
        cur = d
        for part in path[:-1]:
            cur = cur.get(part, {}) if isinstance(cur, dict) else {}
        if isinstance(cur, dict):
            cur.pop(path[-1], None)
    return document_key(d)


def base_mission(doc: dict, source: str, key: str | None = None):
    """The base mission of a document, parsed once per process."""
    from ..flight.mission import Mission
    key = key or document_key(doc)
    with _lock:
        m = _bases.get(key)
        if m is not None:
            _bases.move_to_end(key)
            return m
    m = Mission.from_dict(doc, source, base_dir=Path(source).parent)  # mission.commands.file is relative to it
    with _lock:
        _bases[key] = m
        while len(_bases) > MAX_BASES:
            _bases.popitem(last=False)
    return m


# ---------------------------------------------------------------- the compiled steps, pooled

def _install_pool() -> None:
    """Route twinlift.flight.simulate.Stepper through the pool while a sample prepares (only then,
    and only in this thread; everywhere else Stepper is constructed as usual)."""
    global _installed
    from ..flight import simulate
    with _lock:
        if _installed:
            return
        original = simulate.Stepper

        def pooled_stepper(*args, **kwargs):
            out = getattr(_local, "checked_out", None)
            if out is None or kwargs.get("step") is not None:
                return original(*args, **kwargs)
            meanwhile = kwargs.pop("meanwhile", None)  # the caller's work (the trim): not the step's
            key = repr((args, sorted(kwargs.items())))
            with _lock:
                free = _steppers.setdefault(key, [])
                s = free.pop() if free else None
            if s is None:
                s = original(*args, meanwhile=meanwhile, **kwargs)
            elif meanwhile is not None:
                meanwhile()
            out.append((key, s))
            return s
        pooled_stepper.original = original
        pooled_stepper.__wrapped__ = original
        pooled_stepper.__doc__ = original.__doc__
        simulate.Stepper = pooled_stepper
        _installed = True


@contextlib.contextmanager
def pooled_steppers():
    """Steps constructed inside are taken from (and given back to) this process's pool."""
    _install_pool()
    _local.checked_out = []
    try:
        yield
    finally:
        out, _local.checked_out = _local.checked_out, None
        with _lock:
            for key, s in out:
                _steppers.setdefault(key, []).append(s)


# ---------------------------------------------------------------- notices of a sample

class _Collect(logging.Handler):
    """The twinlift logger's records of the current thread's sample."""

    def emit(self, record) -> None:
        sink = getattr(_local, "notices", None)
        if sink is not None:
            try:
                sink.append(record.getMessage().removeprefix("twinlift: "))
            except Exception:  # noqa: BLE001 - a notice never stops a sample
                pass


_collector = _Collect(logging.DEBUG)


@contextlib.contextmanager
def collecting_notices(sink: list):
    """Collect the twinlift logger's notices into sink; in a Dask worker process, keep them
    off its stderr too (elsewhere they go where the process's logging sends them)."""
    log = logging.getLogger("twinlift")
    with _lock:
        if _collector not in log.handlers:
            log.addHandler(_collector)
        if _in_dask_worker():
            log.propagate = False
    _local.notices = sink
    try:
        yield
    finally:
        _local.notices = None


def _in_dask_worker() -> bool:
    try:
        from distributed import get_worker
        get_worker()
        return True
    except (ImportError, ValueError):
        return False


# ---------------------------------------------------------------- one sample

def worker_name() -> str:
    """This worker's Dask address, or host:pid outside a Dask worker."""
    try:
        from distributed import get_worker
        return str(get_worker().address)
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:{os.getpid()}"


def _trimmed(m) -> bool:
    """Give mission m its trim from this process's cache if one fits; True if reused."""
    from ..errors import TrimError
    key = trim_key(m)
    with _lock:
        hit = _trims.get(key)
        if hit is not None:
            _trims.move_to_end(key)
    if hit is not None:
        if isinstance(hit, TrimError):
            raise hit.with_traceback(None)
        m._trim = hit  # the trim m.trim() would compute (deterministic, same inputs)
        return True
    try:
        tr = m.trim()
    except TrimError as exc:
        hit = exc
    else:
        hit = tr
    with _lock:
        _trims[key] = hit
        while len(_trims) > MAX_TRIMS:
            _trims.popitem(last=False)
    if isinstance(hit, TrimError):
        raise hit
    return False


def _notices(logged: list, warnings: list) -> list:
    """A sample's notices: its pre-flight warnings, then what else was logged while it flew
    (the logger says each text once per process, so the warnings come from the setup)."""
    out = list(dict.fromkeys(warnings))
    for n in dict.fromkeys(logged):
        if not any(w in n for w in warnings):
            out.append(n)
    return out


def row_from_summary(summary: dict) -> dict:
    """The scorecard part of a row: metrics (numbers), claim.<name> and check.<name> statuses."""
    row = {}
    for k, v in (summary.get("metrics") or {}).items():
        if isinstance(v, bool):
            row[k] = float(v)
        elif isinstance(v, (int, float)) or v is None:
            row[k] = float("nan") if v is None else float(v)
    for k, v in (summary.get("paper_claims") or {}).items():
        row[f"claim.{k}"] = str(v.get("status"))
    for k, v in (summary.get("checks") or {}).items():
        row[f"check.{k}"] = str(v.get("status"))
    if "all_paper_claims_hold" in summary:
        row["all_paper_claims_hold"] = bool(summary["all_paper_claims_hold"])
    return row


def _series_bytes(flight, sample: int, source: str, values: dict, output=None, dt: float = 0.0) -> bytes:
    """The sample's series as Parquet bytes; output: the sample's output section (its
    columns, rate_hz and precision choose what is written, as in twinlift-sim)."""
    from ..io import results
    with tempfile.TemporaryDirectory(prefix="twinlift-sample-") as d:
        p = Path(d) / "series.parquet"
        meta = {"sample": sample, "complete": bool(flight.complete), "mission_file": source, "overrides": values}
        select = None if output is None else results.Selection.of(output, flight.columns, dt)
        results.write_parquet(p, flight.data, metadata={"twinlift": meta}, names=flight.columns, select=select)
        return p.read_bytes()


def run_sample(job: dict) -> dict:
    """Fly one sample (the task a Dask worker runs); never raises.

    Parameters
    ----------
    job : dict
        sample (int), values (the varied names' values), overrides (every override of the
        sample: the campaign's set, then the values), doc and source (the base mission's
        YAML document and file name), doc_key (its hash), save_series (bool).

    Returns
    -------
    dict
        {"row": row, "series": Parquet bytes or None}. The row: sample, complete,
        failure_kind ('' when complete; trim, a FailureKind, interrupted, config, error),
        failure_cause, failure_time_s, flown_s, the scorecard's metrics, claim.* and
        check.* statuses, all_paper_claims_hold, trim_reused, trim_s, prepare_s, flight_s,
        wall_time_s (s), worker, notices.
    """
    import numpy as np

    from ..flight import mission as mission_mod
    from ..config import CLI  # the sample's overrides are --set items (Campaign.set_items)
    from ..errors import ConfigError, Interrupted, TrimError, one_line
    from ..flight.run import Run
    t0 = time.perf_counter()
    sample = int(job["sample"])
    row: dict = {"sample": sample, "complete": False, "failure_kind": "", "failure_cause": "",
                 "failure_time_s": float("nan"), "flown_s": 0.0}
    notices: list = []      # the twinlift logger's records while this sample flew
    warnings: list = []     # the sample's own pre-flight warnings (Setup.warnings)
    series = None
    timing = {"trim_s": float("nan"), "prepare_s": float("nan"), "flight_s": float("nan")}
    reused = False
    try:
        with collecting_notices(notices), np.errstate(all="ignore"):
            base = base_mission(job["doc"], job["source"], job.get("doc_key"))
            m = base.with_overrides(job["overrides"], given=CLI)
            t1 = time.perf_counter()
            try:
                reused = _trimmed(m)
            finally:
                timing["trim_s"] = time.perf_counter() - t1
            t2 = time.perf_counter()
            with pooled_steppers():
                setup = m.prepare(tiered=False)
                timing["prepare_s"] = time.perf_counter() - t2
                warnings = [str(w) for w in (getattr(setup, "warnings", None) or [])]
                flight = mission_mod.fly(setup)
                timing["flight_s"] = flight.wall_seconds
                row["flown_s"] = float(flight.steps * setup.dt)
                if flight.failure is not None:
                    f = flight.failure
                    row.update(failure_kind=str(f.kind), failure_cause=f.cause, failure_time_s=f.time_s)
                elif flight.interrupted:
                    row.update(failure_kind=Interrupted.KIND, failure_cause=str(flight.interrupted),
                               failure_time_s=row["flown_s"])
                try:
                    run = Run(m, setup, flight, wall_seconds=time.perf_counter() - t0, command=[])
                    row.update(row_from_summary(run.summary))
                except Exception as exc:  # noqa: BLE001 - the scorecard of an odd run: recorded
                    cause = f"the scorecard failed: {type(exc).__name__}: {one_line(exc)}"
                    if flight.failure is None:
                        row.update(failure_kind=ERROR, failure_cause=cause)
                    else:
                        warnings.append(cause)
                row["complete"] = bool(flight.complete and not row["failure_kind"])
                if job.get("save_series"):
                    series = _series_bytes(flight, sample, job["source"], job["values"], m.config.output, setup.dt)
    except TrimError as exc:
        row.update(failure_kind=TRIM, failure_cause=one_line(exc))
    except ConfigError as exc:
        row.update(failure_kind=CONFIG, failure_cause=one_line(exc))
    except Exception as exc:  # noqa: BLE001 - any failure of one sample is data, not the end
        row.update(failure_kind=ERROR, failure_cause=f"{type(exc).__name__}: {one_line(exc)}"[:2000])
    row.update(timing)
    row["trim_reused"] = bool(reused)
    row["wall_time_s"] = time.perf_counter() - t0
    row["worker"] = worker_name()
    row["notices"] = " | ".join(_notices(notices, warnings))
    return {"row": row, "series": series}


def warm(job: dict, pool: bool = True) -> dict:
    """Prepare a representative sample in this process (imports, trim functions, the
    compiled step, compiled into the cache if it is cold) so that the samples after it
    start warm. pool: keep the step in this process's pool (worker processes; the
    campaign's own process only fills the compile cache). Never raises."""
    t0 = time.perf_counter()
    pooling = pooled_steppers if pool else contextlib.nullcontext
    try:
        import numpy as np

        from ..config import CLI
        with collecting_notices([]), np.errstate(all="ignore"):
            base = base_mission(job["doc"], job["source"], job.get("doc_key"))
            m = base.with_overrides(job["overrides"], given=CLI)
            try:
                _trimmed(m)
                with pooling():
                    m.prepare(tiered=False)
            except Exception:  # noqa: BLE001 - no trim: at least the compiled step
                from ..flight import simulate
                with pooling():
                    simulate.Stepper(m.structure, jit=True)
        ok = True
    except Exception:  # noqa: BLE001
        ok = False
    return {"worker": worker_name(), "seconds": time.perf_counter() - t0, "ok": ok}


def dask_setup(worker) -> None:
    """Dask preload of the embedded workers: SIGINT ignored (the campaign's own process
    handles Ctrl-C; twinlift.campaign.execution)."""
    import signal
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def versions() -> dict:
    """The versions of what flies the samples here (campaign.json names the workers')."""
    import platform

    import casadi

    from ..version import __version__
    return {"twinlift": __version__, "casadi": casadi.__version__, "python": platform.python_version()}
