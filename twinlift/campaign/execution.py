"""Where the samples fly: an embedded Dask cluster by default, or an existing one.

    with open_cluster(workers=None, scheduler=None) as (client, info):
        collect(client, jobs, on_result, stop, progress)

- embedded (default): a dask.distributed LocalCluster of one worker process per core
  (processes=True, threads_per_worker=1), no dashboard, its logging silenced; started and
  closed with the campaign. Worker processes are spawned: a script that runs a campaign
  must do it under ``if __name__ == "__main__":`` (they import the script).
- scheduler="tcp://HOST:PORT": an existing cluster (``dask scheduler``, ``dask worker
  tcp://HOST:PORT`` on each machine, twinlift installed there; docs/campaigns.md).

Every sample is one task (twinlift.campaign.worker.run_sample), submitted with retries:
a worker that dies has its sample rescheduled elsewhere by Dask (the scheduler's
allowed-failures); a sample that keeps killing its workers is recorded as failure kind
worker_died. Results are collected as they finish by polling (so that Ctrl-C and SIGTERM
are seen within a tenth of a second); `stop` ends the collection early, the remaining
futures are cancelled.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import threading
import time
import uuid
import warnings

from ..errors import ConfigError, InstallationError, one_line
from ..io.progress import StderrLine


#: Dask settings of the embedded cluster's workers (the nanny hands them to every worker it
#: starts or restarts). The statistical profiler samples the task thread's stack every 10 ms
#: for the dashboard: it takes the GIL each time and slowed a 112-s flight from 0.35 s to
#: 0.54 s (the embedded cluster has no dashboard). Workers of an existing cluster: start them
#: with DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False (docs/campaigns.md).
EMBEDDED_CONFIG = {"distributed.worker.profile.enabled": False}


#: the overall deadline for reaching an existing scheduler, address to first answer (s).
#: Engineering choice: a scheduler on the same network answers in well under a second (the
#: check itself starts a Python process that imports distributed: 2-10 s on a busy machine);
#: distributed's own connect timeout is 30 s, but it bounds only the TCP connect, not the
#: handshake (a live non-Dask service held the old code for ever; issue 27).
SCHEDULER_DEADLINE_S = 45.0
#: the schemes of Dask's comms that a --scheduler address may use
SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
#: --workers is refused above this many worker processes per core. Engineering choice: a
#: worker flies one sample at a time on one thread, so beyond one per core only memory
#: grows (each worker holds 150-300 MB of imports and compiled steps); 4 per core leaves room
#: for oversubscribing on purpose and refuses absurd counts (10,000 spawned 298 processes
#: and 1.8 GB within 120 s; issue 27).
MAX_WORKERS_PER_CORE = 4
#: the watchdog: when no sample has finished and no worker has stayed alive for this long
#: (s), the campaign stops, writes what is done and raises ClusterError (exit 6; the journal
#: resumes). Engineering choice: the nanny restarts a dead worker in 1-3 s and a cold
#: worker's first sample (imports, compiled step) takes up to about 20 s; 60 s is 3 times that.
WATCHDOG_S = 60.0


class ClusterError(InstallationError):
    """The Dask cluster cannot run the campaign (it did not start, or it was lost); exit status 6."""


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def max_workers() -> int:
    """The largest --workers accepted: MAX_WORKERS_PER_CORE per core this process may use."""
    return MAX_WORKERS_PER_CORE * default_workers()


def check_workers(workers) -> None:
    """ConfigError (exit 2) unless workers is None or an integer from 1 to max_workers()."""
    if workers is None:
        return
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise ConfigError(f"--workers {workers}: expected an integer >= 1")
    if workers > max_workers():
        raise ConfigError(f"--workers {workers}: expected at most {max_workers()} ({MAX_WORKERS_PER_CORE} per core "
                          f"of the {default_workers()} this process may use; more only costs memory)")


def check_address(address: str) -> str:
    """A --scheduler address checked without connecting: SCHEME://HOST:PORT (SCHEMES) or
    HOST:PORT. ConfigError (exit 2) otherwise, before any Dask object exists."""
    import re
    text = str(address)
    m = re.fullmatch(r"(?:(?P<scheme>[a-z]+)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(?P<port>\d{1,5})", text)
    if m is None or (m["scheme"] and m["scheme"] not in SCHEMES) or not 1 <= int(m["port"]) <= 65535:
        raise ConfigError(f"--scheduler {text[:200]}: expected the address of a Dask scheduler, "
                          f"SCHEME://HOST:PORT with SCHEME one of {', '.join(SCHEMES)} (tcp://HOST:8786 of "
                          "`dask scheduler`)")
    return text if m["scheme"] else f"tcp://{text}"


_PROBE = """
import json, logging, sys
logging.disable(logging.CRITICAL)
from distributed import Client
c = Client(sys.argv[1], timeout=sys.argv[2] + "s", set_as_default=False)
n = len(c.scheduler_info().get("workers", {}))
print(json.dumps({"workers": n}), flush=True)
c.close(timeout=5)
"""


def check_scheduler(address: str, deadline_s: float = SCHEDULER_DEADLINE_S) -> dict:
    """Reach the scheduler at address within one overall deadline, in a child process
    (killed with its group at the deadline), before the campaign makes any folder.

    Returns {"address": normalized address, "workers": n}. ConfigError (exit 2), one line:
    a malformed address, nothing answering, or a service that is not a Dask scheduler."""
    import json
    import subprocess
    import sys
    addr = check_address(address)
    try:
        proc = subprocess.Popen([sys.executable, "-c", _PROBE, addr, f"{max(1.0, deadline_s - 5):g}"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                                text=True, start_new_session=True)
    except OSError as exc:
        raise ClusterError(f"--scheduler {address}: cannot start the connection check ({exc})") from None
    try:
        out, err = proc.communicate(timeout=deadline_s)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(OSError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise ConfigError(f"--scheduler {address}: no Dask scheduler answered within {deadline_s:g} s "
                          "(is something else listening there?)") from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    if proc.returncode == 0:
        try:
            return {"address": addr, **json.loads(out.strip().splitlines()[-1])}
        except (ValueError, IndexError):
            pass
    lines = [ln for ln in (err or "").strip().splitlines() if ln.strip()]
    cause = lines[-1].strip() if lines else f"exit status {proc.returncode}"
    if "MemoryError" in cause or "unpack" in cause.lower() or "deserial" in cause.lower():
        cause = "it answered, but not as a Dask scheduler does"
    raise ConfigError(f"--scheduler {address}: cannot connect ({cause[:200]})")


def _check_not_bootstrapping() -> None:
    import __main__
    if getattr(__main__, "__name__", "") == "__mp_main__":
        raise ClusterError("a campaign was started while a worker process imported the script that starts it; "
                           "put the call under `if __name__ == \"__main__\":` (worker processes import the script)")


@contextlib.contextmanager
def _quiet_dask():
    """distributed's own logging off (it would print mid-progress bar), restored after."""
    names = ("distributed", "distributed.worker", "distributed.nanny", "distributed.scheduler", "distributed.core",
             "distributed.client", "distributed.comm", "tornado", "asyncio")
    saved = {n: logging.getLogger(n).level for n in names}
    for n in names:
        logging.getLogger(n).setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for n, lvl in saved.items():
            logging.getLogger(n).setLevel(lvl)


@contextlib.contextmanager
def _workers_ignore_sigint():
    """SIGINT blocked in this thread while the embedded cluster is built: its IO-loop thread,
    created here, inherits the mask, and so do the worker processes it spawns (a signal mask
    survives fork and exec), so Ctrl-C in a terminal, which reaches the whole process group,
    stops the campaign through this process alone (it cancels, closes the cluster, writes
    what is done) instead of killing the workers mid-sample with a traceback each. A Ctrl-C
    that arrives while the cluster starts stays pending and reaches this process's handler
    (StopFlag) when the mask is lifted: it is not lost. Workers that the nanny restarts later
    are spawned by the same blocked thread, and the preload twinlift.campaign.worker.dask_setup
    ignores SIGINT as well."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    # multiprocessing's resource tracker started now, before the mask: the spawn of the first
    # worker would start it, and starting it unblocks SIGINT in the thread that does so
    # (CPython's resource_tracker.ensure_running lifts the mask it set for the tracker's own
    # spawn), which let a Ctrl-C reach the starting workers ("Nanny failed to start", exit 6)
    from multiprocessing import resource_tracker
    with contextlib.suppress(Exception):
        resource_tracker.ensure_running()
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@contextlib.contextmanager
def open_cluster(workers: int | None = None, scheduler: str | None = None, connect_timeout_s: float = 20.0):
    """A Dask client on the embedded cluster or the one at `scheduler` (a context manager).

    Parameters
    ----------
    workers : int, optional
        Worker processes of the embedded cluster (default: one per core).
    scheduler : str, optional
        tcp://HOST:PORT of an existing scheduler (then no cluster is started).
    connect_timeout_s : float
        How long to try to reach `scheduler` (s).

    Yields
    ------
    (distributed.Client, dict)
        The client, and {"kind": "embedded" | "external", "scheduler": address, "workers": n}.
        Both are closed on exit (the embedded cluster too).

    Raises
    ------
    twinlift.ConfigError
        `scheduler` cannot be reached.
    ClusterError
        dask.distributed is missing, or the embedded cluster does not start.
    """
    with _quiet_dask():
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise ClusterError("dask.distributed is not installed (pip install 'dask[distributed]')") from None
        cluster = None
        if scheduler:
            try:
                client = Client(scheduler, timeout=f"{connect_timeout_s}s", set_as_default=False)
            except Exception as exc:  # noqa: BLE001 - any failure to connect is one line
                raise ConfigError(f"--scheduler {scheduler}: cannot connect ({type(exc).__name__}: "
                                  f"{one_line(exc)[:200]})") from None
            info = {"kind": "external", "scheduler": scheduler,
                    "workers": len(client.scheduler_info().get("workers", {}))}
        else:
            _check_not_bootstrapping()
            n = workers or default_workers()
            try:
                import dask
                with warnings.catch_warnings(), _workers_ignore_sigint(), dask.config.set(EMBEDDED_CONFIG):
                    warnings.simplefilter("ignore")  # "Port 8787 is already in use" of the (unused) HTTP server
                    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                           silence_logs=logging.CRITICAL, preload=["twinlift.campaign.worker"])
                client = Client(cluster, set_as_default=False)
            except Exception as exc:  # noqa: BLE001 - one line, with the likely cause
                if cluster is not None:
                    with contextlib.suppress(Exception):
                        cluster.close()
                raise ClusterError(f"the embedded Dask cluster did not start ({type(exc).__name__}: "
                                   f"{one_line(exc)[:200]}); if a script starts the campaign, it must do it under "
                                   "`if __name__ == \"__main__\":`") from None
            info = {"kind": "embedded", "scheduler": cluster.scheduler_address, "workers": n}
        try:
            yield client, info
        finally:
            with contextlib.suppress(Exception):
                client.close(timeout=10)
            if cluster is not None:
                with contextlib.suppress(Exception):
                    cluster.close(timeout=10)


def warm_workers(client, jobs: list[dict], timeout_s: float = 600.0, stop=None, watchdog_s: float = WATCHDOG_S) -> dict:
    """Prepare a representative sample of each structure on every worker (in its task
    thread, as the samples will be): imports, trim functions and compiled steps loaded
    before the clock of the samples starts. Returns {worker: seconds}. Ends early (the
    rest cancelled) when `stop` has a reason; ClusterError when the watchdog trips."""
    from .worker import warm
    addresses = list(client.scheduler_info().get("workers", {}))
    futures = []
    for a in addresses:
        for job in jobs:
            futures.append(client.submit(warm, job, workers=[a], allow_other_workers=False, pure=False,
                                         key=f"twinlift-warm-{uuid.uuid4().hex[:12]}"))
    out: dict = {}
    t0 = time.perf_counter()
    dog = Watchdog(client, watchdog_s)
    pending = set(futures)
    try:
        while pending and time.perf_counter() - t0 < timeout_s:
            if stop is not None and stop.reason:
                break
            done = {f for f in pending if f.done()}
            pending -= done
            if not done:
                time.sleep(0.1)
            for f in done:
                dog.progress()
                try:
                    r = f.result()
                    out[r["worker"]] = out.get(r["worker"], 0.0) + r["seconds"]
                except Exception:  # noqa: BLE001 - a worker that cannot warm up flies its samples cold
                    pass
            if pending and not done and dog.tripped():
                raise ClusterError(f"no Dask worker stayed alive for {dog.limit:g} s during the warm-up (the workers "
                                   "keep dying: out of memory?); the samples done are kept, --resume continues")
    finally:
        with contextlib.suppress(Exception):
            if pending:
                client.cancel(list(pending), force=True)
        for f in futures:
            f.release()
    return out


class StopFlag:
    """SIGINT and SIGTERM as a flag that the collection checks (the first one: stop cleanly,
    cancel, write what is done); a second one raises KeyboardInterrupt at once. Installed
    only in the main thread; restored on exit."""

    def __init__(self):
        self.reason: str | None = None
        self.signal_name = "SIGINT"
        self._old: dict = {}

    def __enter__(self) -> "StopFlag":
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.getsignal(sig)
                signal.signal(sig, self._handle)
        return self

    def _handle(self, signum, frame) -> None:
        name = "SIGTERM" if signum == signal.SIGTERM else "SIGINT"
        if self.reason is not None:
            raise KeyboardInterrupt
        self.reason, self.signal_name = f"interrupted by {name}", name

    def __exit__(self, *exc) -> None:
        for sig, h in self._old.items():
            signal.signal(sig, h if h is not None else signal.SIG_DFL)


class Progress(StderrLine):
    """The campaign's progress on stderr: samples done, failures, the ETA. A bar on a
    terminal, a line every 10 % otherwise; a closed or full stderr turns it off."""

    def __init__(self, total: int, already: int = 0, stream=None, label: str = "samples"):
        super().__init__(stream, label)
        self.total, self.already = total, already
        self.last_decile = -1
        self.last_shown = None
        self.first = None          # (time, done) of the first sample finished here: the ETA's base

    def __call__(self, done: int, failed: int, final: bool = False) -> None:
        if self.dead:
            return
        now = time.perf_counter()
        if self.first is None and done > self.already:
            self.first = (now, done)
        frac = done / self.total if self.total else 1.0
        decile = int(frac * 10)
        if not self.tty and not final and decile == self.last_decile:
            return
        if final and self.last_shown == (done, failed):
            return
        self.last_decile = decile
        self.last_shown = (done, failed)
        elapsed = now - self.start
        eta = float("nan")
        if done >= self.total:
            eta = 0.0
        elif self.first is not None and done > self.first[1]:
            eta = (self.total - done) * (now - self.first[0]) / (done - self.first[1])
        eta_text = "-" if eta != eta else (f"{eta / 60:.1f} min" if eta >= 120 else f"{eta:.0f} s")
        bar = "#" * int(frac * 30)
        text = (f"\r  {self.label} [{bar:<30s}] {done}/{self.total} ({100 * frac:.0f} %)  failed {failed}  "
                f"elapsed {elapsed:.0f} s  ETA {eta_text}  ")
        self.write(text + ("\n" if (not self.tty or final) else ""))


def _lost_row(exc: BaseException) -> dict:
    try:
        from distributed.scheduler import KilledWorker
    except ImportError:  # pragma: no cover
        KilledWorker = ()  # noqa: N806
    from .worker import ERROR, WORKER_DIED
    if isinstance(exc, KilledWorker):
        return {"failure_kind": WORKER_DIED, "failure_cause": f"the workers flying it died ({one_line(exc)[:300]})"}
    return {"failure_kind": ERROR, "failure_cause": f"{type(exc).__name__}: {one_line(exc)[:1000]}"}


class Watchdog:
    """Whether the cluster can still make progress: trips when, for watchdog_s, no sample
    has finished and no worker has stayed alive throughout (every worker died and was
    restarted, or none is left: an OOM killer, lost machines). Polls the scheduler's worker
    list at most once a second."""

    def __init__(self, client, watchdog_s: float = WATCHDOG_S, clock=time.monotonic):
        self.client, self.limit, self.clock = client, float(watchdog_s), clock
        self.first_seen: dict = {}
        self.last_progress = clock()
        self.last_poll = -1e300

    def progress(self) -> None:
        self.last_progress = self.clock()

    def workers(self) -> list:
        try:
            return list(self.client.scheduler_info().get("workers", {}))
        except Exception:  # noqa: BLE001 - a scheduler that does not answer has no worker for us
            return []

    def tripped(self) -> bool:
        now = self.clock()
        if now - self.last_poll < 1.0:
            return False
        self.last_poll = now
        alive = self.workers()
        self.first_seen = {a: self.first_seen.get(a, now) for a in alive}
        if now - self.last_progress < self.limit:
            return False
        return not any(now - t0 >= self.limit for t0 in self.first_seen.values())


def collect(client, jobs: list[dict], on_result, stop: StopFlag, tick=None, retries: int = 2,
            max_in_flight: int | None = None, watchdog_s: float = WATCHDOG_S, task=None) -> str:
    """Submit the jobs and hand each result to on_result as it finishes.

    Parameters
    ----------
    client : distributed.Client
    jobs : list of dict
        The samples' tasks (Campaign.job).
    on_result : callable
        on_result(job, result), result as run_sample returns it; a task that failed (its
        workers died: worker_died; it could not run: error) gives a failure row.
    stop : StopFlag
        Checked between polls (every 0.05 s): a reason ends the collection.
    tick : callable, optional
        Called about once a second while waiting (the progress bar's clock).
    retries : int
        Dask's retries of a task that raised.
    max_in_flight : int, optional
        Tasks submitted ahead of the results (default: all at once).
    watchdog_s : float
        Watchdog's limit (s): no sample finished and no worker alive throughout it ends
        the collection with ClusterError.
    task : callable, optional
        What flies a job (default twinlift.campaign.worker.run_sample).

    Returns
    -------
    str
        "complete", or "interrupted" (the remaining futures are cancelled).

    Raises
    ------
    ClusterError
        The cluster lost a sample (the scheduler went away), or the watchdog tripped.
    """
    from distributed import as_completed

    from .worker import run_sample
    run_sample = task or run_sample
    dog = Watchdog(client, watchdog_s)
    nonce = uuid.uuid4().hex[:10]
    pending = list(jobs)[::-1]
    by_key: dict = {}
    window = max_in_flight or len(pending) or 1

    def submit_more(ac):
        while pending and len(by_key) < window:
            job = pending.pop()
            key = f"twinlift-sample-{nonce}-{job['sample']}"
            f = client.submit(run_sample, job, key=key, retries=retries, pure=False)
            by_key[key] = (job, f)
            ac.add(f)

    ac = as_completed([], loop=client.loop)
    submit_more(ac)
    last_tick = 0.0
    try:
        while by_key:
            if stop.reason:
                return "interrupted"
            batch = ac.next_batch(block=False)
            if not batch:
                if dog.tripped():
                    raise ClusterError(f"no Dask worker stayed alive for {dog.limit:g} s and no sample finished "
                                       "(the workers keep dying: out of memory?); the samples done are kept, "
                                       "--resume continues")
                time.sleep(0.05)
                if tick is not None and time.perf_counter() - last_tick > 1.0:
                    last_tick = time.perf_counter()
                    tick()
                continue
            for f in batch:
                job, _ = by_key.pop(f.key)
                if f.status == "finished":
                    try:
                        result = f.result()
                    except Exception as exc:  # noqa: BLE001 - the result could not be fetched
                        result = {"row": {"sample": job["sample"], "complete": False, **_lost_row(exc)},
                                  "series": None}
                elif f.status == "error":
                    result = {"row": {"sample": job["sample"], "complete": False, **_lost_row(f.exception())},
                              "series": None}
                else:
                    raise ClusterError(f"the Dask cluster lost sample {job['sample']} (status {f.status}: the "
                                       "scheduler went away?); the samples done are kept, --resume continues")
                f.release()
                dog.progress()
                on_result(job, result)
                if stop.reason:
                    return "interrupted"
            submit_more(ac)
        return "complete"
    finally:
        left = [f for _, f in by_key.values()]
        if left:
            with contextlib.suppress(Exception):
                client.cancel(left, force=True)
