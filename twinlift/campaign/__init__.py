"""Campaigns: Monte Carlo samples and envelope sweeps of a mission, on a Dask cluster.

    from twinlift.campaign import Campaign
    c = Campaign.from_yaml("examples/campaign_monte_carlo.yaml")
    c.samples[3]                 # {"m4": 801.2, "atmosphere.wind.speed_kt": 12.4, ...}
    c.overrides(3)               # every override of sample 3 (the campaign's set, then the values)
    c.set_items(3)               # the same as twinlift-sim --set items
    result = c.run("results/mc", workers=None, scheduler=None, resume=False, progress=True)
    result.runs                  # pandas DataFrame: runs.parquet (one row per sample)
    print(result.table)          # median, 5th and 95th percentiles; failures by kind

The same from the command line: ``twinlift-campaign CAMPAIGN.yaml --out DIR [--workers N]
[--scheduler tcp://HOST:PORT] [--resume] [--overwrite] [--save-series]``.

The parts, each its own module: spec (the campaign file, validated like a mission file),
sampling (grids, random and Latin-hypercube draws), worker (one sample: trim, prepare,
fly, score; what a worker process keeps between samples), execution (the embedded or an
existing Dask cluster, submission, collection, signals, progress), journal (the locked
output folder, appended to as samples finish, resumable), report (runs.parquet, the
table, the figures), bench (throughput against the ideal, for scripts/benchmark.py).
docs/campaigns.md explains them with examples.

Files in DIR: runs.parquet, campaign.json (provenance: versions, the campaign and the
mission as loaded, the command line, the sample table, start and end time, the
cluster), summary.txt (the table), fig_histograms.png, fig_vs_<name>.png, fig_envelope.png
(grids), samples/<id>.parquet (with save_series: each sample's series), .journal.jsonl.
"""

from __future__ import annotations

import contextlib
import json
import platform
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..config import CLI
from ..errors import ConfigError, Interrupted, TwinliftError, one_line
from . import journal as journal_mod
from . import report, sampling
from .execution import (ClusterError, Progress, StopFlag, _check_not_bootstrapping, check_scheduler, check_workers,
                        collect, open_cluster, warm_workers)
from .spec import CampaignFile, load as load_spec, parse as parse_spec
from .worker import document_key

__all__ = ["Campaign", "CampaignResult", "CampaignFile", "ClusterError"]

#: runs.parquet is rewritten from the journal this often while a campaign runs (s)
REWRITE_INTERVAL_S = 30.0


def value_text(v) -> str:
    """A value as the VALUE of a --set item (JSON, which YAML reads back exactly)."""
    return json.dumps(v)


def provenance(command=None) -> dict:
    """The versions of what ran the campaign, and the command line."""
    import casadi
    import dask
    import distributed
    import numpy
    import pandas

    from ..version import __version__
    return {"twinlift": __version__, "casadi": casadi.__version__, "numpy": numpy.__version__,
            "pandas": pandas.__version__, "dask": dask.__version__, "distributed": distributed.__version__,
            "python": platform.python_version(), "platform": platform.platform(),
            "command": list(command) if command is not None else list(sys.argv)}


@dataclass
class CampaignResult:
    """What Campaign.run returns.

    Attributes
    ----------
    out : Path
        The output folder.
    runs : pandas.DataFrame
        runs.parquet: one row per sample (twinlift.campaign.report for the columns).
    stats : dict
        Counts, failures by kind, key-metric percentiles, the claims' shares.
    table : str
        The printed table (summary.txt).
    status : str
        "complete" (also what Campaign.run returns) or "interrupted".
    files, timing, cluster
        The files written; seconds of each phase; the cluster's kind, address, workers.
    """

    out: Path
    runs: object                      # pandas DataFrame (runs.parquet)
    stats: dict                       # counts, failures by kind, key-metric percentiles
    table: str                        # the printed table
    status: str                       # complete | interrupted
    files: list = field(default_factory=list)
    timing: dict = field(default_factory=dict)
    cluster: dict = field(default_factory=dict)

    @property
    def failures(self):
        """The rows of the samples that did not complete."""
        return self.runs[~self.runs["complete"].fillna(False).astype(bool)]


class Campaign:
    """A validated campaign: a base mission and its samples (see the module docstring).

    Build one with :meth:`from_yaml` or :meth:`from_dict`; the base mission's path is
    relative to the campaign file's folder (base_dir)."""

    def __init__(self, spec: CampaignFile, source: str = "<campaign>", document: dict | None = None,
                 base_dir=".") -> None:
        self.spec = spec
        self.source = str(source)
        self.document = document if document is not None else spec.model_dump(mode="json", exclude_unset=True)
        self.base_dir = Path(base_dir)
        self._samples = None
        self._mission_doc = None
        self._base = None
        self._dk = None

    @classmethod
    def from_yaml(cls, path) -> "Campaign":
        """Read and validate a campaign file.

        Parameters
        ----------
        path : str or Path
            The campaign file (YAML); its `mission` is relative to its folder.

        Returns
        -------
        Campaign

        Raises
        ------
        twinlift.ConfigError
            One line: "<file>: <key path>: expected ..., got ..." (unknown keys refused).
        """
        spec, doc = load_spec(path)
        return cls(spec, str(path), doc, Path(path).parent)

    @classmethod
    def from_dict(cls, d: dict, source: str = "<campaign>", base_dir=".") -> "Campaign":
        """A campaign from a mapping with the campaign file's keys.

        Parameters
        ----------
        d : dict
            mission, samples or grid, seed, method, vary, set, metrics (twinlift.campaign.spec).
        source : str
            The name messages give it.
        base_dir : str or Path
            The folder a relative `mission` path is relative to.

        Raises
        ------
        twinlift.ConfigError
            The mapping is not a valid campaign (one line).
        """
        return cls(parse_spec(d, source), source, d, base_dir)

    def __repr__(self) -> str:
        kind = "grid" if self.spec.grid else self.spec.method
        return f"Campaign({self.source!r}: {self.size} samples ({kind}) of {str(self.mission_path)!r})"

    # ------------------------------------------------------------ what it flies
    @property
    def mission_path(self) -> Path:
        p = Path(self.spec.mission)
        return p if p.is_absolute() else self.base_dir / p

    @property
    def size(self) -> int:
        return self.spec.size()

    @property
    def names(self) -> list[str]:
        """The varied names (grid first, then vary)."""
        return self.spec.names()

    def mission_document(self) -> dict:
        """The base mission file's YAML document (read once)."""
        if self._mission_doc is None:
            from .. import config
            try:
                self._mission_doc = config.document(self.mission_path)
            except ConfigError as exc:
                raise ConfigError(f"{self.source}: mission: {exc}") from None
        return self._mission_doc

    def base(self):
        """The base mission (twinlift.Mission), without the campaign's overrides."""
        if self._base is None:
            from ..flight.mission import Mission
            self._base = Mission.from_dict(self.mission_document(), str(self.mission_path),
                                           base_dir=Path(self.mission_path).parent)
        return self._base

    @property
    def samples(self) -> list[dict]:
        """[{name: value}] of every sample, in order (twinlift.campaign.sampling)."""
        if self._samples is None:
            self._samples = sampling.draw(self.spec)
        return self._samples

    def overrides(self, sample: int) -> dict:
        """Every override of a sample.

        Parameters
        ----------
        sample : int
            The sample id (0 ... size - 1).

        Returns
        -------
        dict
            {name: value}: the campaign's `set`, then the sample's values, as
            ``Mission.from_yaml(mission, overrides)`` takes them.
        """
        if not isinstance(sample, int) or isinstance(sample, bool) or not 0 <= sample < self.size:
            raise ConfigError(f"sample {sample!r}: expected a sample id from 0 to {self.size - 1}")
        return {**self.spec.set, **self.samples[sample]}

    def set_items(self, sample: int) -> list[str]:
        """The sample's overrides as ``twinlift-sim --set`` items.

        Parameters
        ----------
        sample : int
            The sample id.

        Returns
        -------
        list of str
            "name=value" items, the values as JSON (which YAML reads back exactly).
        """
        return [f"{k}={value_text(v)}" for k, v in self.overrides(sample).items()]

    def mission(self, sample: int):
        """The sample's mission (twinlift.Mission), validated."""
        return self.base().with_overrides(self.overrides(sample), given=CLI)

    def validate(self) -> list:
        """Validate every sample's mission (before anything flies).

        Returns
        -------
        list of int
            One representative sample id per structure (cables, integrator, flapping,
            controller rotor): the samples the workers warm up with.

        Raises
        ------
        twinlift.ConfigError
            "<campaign file>: sample <id>: <the mission's one-line message>".
        """
        base = self.base()
        structures: dict = {}
        for i in range(self.size):
            try:
                m = base.with_overrides(self.overrides(i), given=CLI)
            except ConfigError as exc:
                raise ConfigError(f"{self.source}: sample {i}: {exc}") from None
            c = m.config
            structures.setdefault((c.system.cables, c.mission.integrator, c.mission.plant_flapping,
                                   c.mission.controller_rotor), i)
        return list(structures.values())

    def fingerprint(self) -> dict:
        """What a resumed campaign must share with the journal's."""
        from ..version import __version__
        return {"campaign": document_key(self.document), "mission": document_key(self.mission_document()),
                "samples": document_key([self.overrides(i) for i in range(self.size)]), "software": __version__}

    def job(self, sample: int, save_series: bool = False) -> dict:
        """The task of one sample (what twinlift.campaign.worker.run_sample receives)."""
        doc = self.mission_document()
        return {"sample": sample, "values": self.samples[sample], "overrides": self.overrides(sample), "doc": doc,
                "doc_key": self._doc_key(), "source": str(self.mission_path), "save_series": save_series}

    def _doc_key(self) -> str:
        if self._dk is None:
            self._dk = document_key(self.mission_document())
        return self._dk

    def sample_table(self) -> list[dict]:
        return [{"sample": i, "values": self.samples[i], "set": self.set_items(i)} for i in range(self.size)]

    # ------------------------------------------------------------ running it
    def run(self, out, workers: int | None = None, scheduler: str | None = None, resume: bool = False,
            progress=True, overwrite: bool = False, save_series: bool = False, figures: bool = True,
            retries: int = 2, command=None, given_as: str = "--out", on_start=None) -> CampaignResult:
        """Fly every sample (with resume: those not done yet) and write the results into out.

        Parameters
        ----------
        out : str or Path
            The output folder (created; a non-empty one needs resume or overwrite).
        workers : int, optional
            Worker processes of the embedded cluster (default: one per core).
        scheduler : str, optional
            The address of an existing Dask scheduler (tcp://HOST:PORT) instead.
        resume : bool
            Continue the campaign in out; refused if the campaign file, the base mission,
            the samples or twinlift's version differ from the journal's.
        progress : bool or callable
            True: a bar on stderr; False: none; a callable progress(done, total, failed),
            called when the counts change.
        overwrite : bool
            Start again in a folder that holds a campaign (its own files only are removed).
        save_series : bool
            Write each sample's series as samples/<id>.parquet.
        figures : bool
            Draw the figures at the end.
        retries : int
            Dask's retries of a task that raised (a dead worker's sample is rescheduled anyway).
        command : list of str, optional
            The command line campaign.json records (default sys.argv).
        given_as : str
            How messages name the folder ("--out").
        on_start : callable, optional
            Called with no argument once every sample is valid and the scheduler answered,
            before the folder is touched (the command line announces the campaign there).

        Returns
        -------
        CampaignResult

        Raises
        ------
        twinlift.ConfigError
            The campaign, a sample, an argument or the folder (exit status 2).
        twinlift.OutputError
            The results cannot be written, or another campaign holds the folder (5).
        ClusterError
            The embedded cluster did not start, or the cluster was lost (6).
        twinlift.Interrupted
            Ctrl-C or SIGTERM: the futures were cancelled, the cluster closed, what is done
            written (130 / 143).
        """
        check_workers(workers)
        if workers is not None and scheduler:
            raise ConfigError(f"--workers {workers}: not used with --scheduler (the cluster's own workers fly "
                              "the samples)")
        if not scheduler:
            _check_not_bootstrapping()
        started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
        t0 = time.perf_counter()
        reps = self.validate()
        timing = {"validate_s": time.perf_counter() - t0}
        if scheduler:   # reached (one overall deadline) before any folder is made
            scheduler = check_scheduler(scheduler)["address"]
        if on_start is not None:
            on_start()
        header = {"fingerprint": self.fingerprint(), "samples": self.size, "campaign_file": self.source,
                  "created": started}
        with StopFlag() as stop, journal_mod.CampaignFolder(out, resume=resume, overwrite=overwrite,
                                                            given_as=given_as) as folder:
            done = folder.open_journal(header)
            todo = [i for i in range(self.size) if i not in done]
            meta = {"started": started, "command": command, "cluster": {}, "timing": timing, "status": "running"}
            self._write_meta(folder, meta)
            bar = self._progress(progress, len(done))
            counts = {"failed": sum(1 for r in done.values() if not r.get("complete"))}
            last_write = [time.perf_counter()]

            def on_result(job, result):
                row = {"sample": job["sample"], **job["values"], **result["row"]}
                digest = folder.write_series(job["sample"], result["series"]) if result.get("series") else None
                folder.record(row, digest)
                counts["failed"] += 0 if row.get("complete") else 1
                bar(len(folder.done), counts["failed"])
                if time.perf_counter() - last_write[0] > REWRITE_INTERVAL_S:
                    last_write[0] = time.perf_counter()
                    self._write_runs(folder)

            status = "complete"
            try:
                if todo and not stop.reason:
                    status = self._execute(todo, reps, workers, scheduler, save_series, retries, stop, on_result,
                                           lambda: bar(len(folder.done), counts["failed"]), meta, timing)
                elif stop.reason:
                    status = "interrupted"
                bar(len(folder.done), counts["failed"], final=True)
            except BaseException as exc:
                if folder.staged:   # --overwrite: the old campaign stays as it was, the new one is dropped
                    if isinstance(exc, TwinliftError) and exc.args:
                        exc.args = (f"{exc.args[0].split('; the samples done')[0]}; {self._kept(folder)}",)
                    raise
                meta["status"] = "interrupted" if isinstance(exc, KeyboardInterrupt) else "failed"
                meta["error"] = one_line(exc) if isinstance(exc, TwinliftError) else type(exc).__name__
                try:  # what is done is written; the error that stopped the campaign is the one raised
                    self._finish(folder, meta, figures=False)
                except Exception:  # noqa: BLE001
                    pass
                raise
            if status == "interrupted" and folder.staged:
                raise Interrupted(f"{stop.reason}: {len(folder.done)} of {self.size} samples flown; "
                                  f"{self._kept(folder)}", stop.signal_name)
            meta["status"] = status
            try:
                result = self._finish(folder, meta, figures=figures and status == "complete")
            finally:
                closing, self._closing = getattr(self, "_closing", None), None
                if closing is not None:
                    closing.join()
            folder.commit()   # --overwrite: the complete new campaign swapped in (else nothing to do)
            result.out = folder.final
        if status == "interrupted":
            n_done = len(result.runs)
            raise Interrupted(f"{stop.reason}: {n_done} of {self.size} samples done, written to {folder.given} "
                              "(runs.parquet); --resume continues", stop.signal_name)
        return result

    @staticmethod
    def _kept(folder) -> str:
        return (f"--overwrite keeps the campaign in {folder.given} as it was until a new one is complete "
                "(the new samples were discarded)")

    def _progress(self, progress, already: int):
        if callable(progress) and not isinstance(progress, bool):
            last = [None]

            def call(done, failed, final=False):  # a user's callable: once per change
                if last[0] != (done, failed):
                    last[0] = (done, failed)
                    progress(done, self.size, failed)
            return call
        if progress:
            return Progress(self.size, already)
        return lambda done, failed, final=False: None

    def _execute(self, todo, reps, workers, scheduler, save_series, retries, stop, on_result, tick, meta,
                 timing) -> str:
        warm_jobs = [self.job(i) for i in reps]
        here = None
        if not scheduler:
            # the embedded workers share this machine's compile cache: compile (at most) once,
            # here, in a thread while the cluster starts (its processes import distributed and
            # twinlift meanwhile: 1-2 s that were paid after this warm-up; issue 29); the
            # workers warm up only after it, so they never compile the same step themselves
            from .worker import warm

            def compile_here():
                t = time.perf_counter()
                for job in warm_jobs:
                    warm(job, pool=False)   # never raises
                timing["compile_here_s"] = time.perf_counter() - t
            here = threading.Thread(target=compile_here, name="twinlift-compile-here", daemon=True)
            here.start()
        t = time.perf_counter()
        try:
            cluster = open_cluster(workers=workers, scheduler=scheduler)
            client, info = cluster.__enter__()
        finally:
            if here is not None:
                here.join()
        with contextlib.ExitStack() as close:
            close.push(cluster.__exit__)
            timing["cluster_start_s"] = time.perf_counter() - t
            if stop.reason:
                return "interrupted"
            meta["cluster"] = info
            try:
                from .worker import versions
                meta["cluster"]["worker_versions"] = {k: v for k, v in client.run(versions).items()}
            except Exception:  # noqa: BLE001 - provenance only
                pass
            if stop.reason:
                return "interrupted"
            t = time.perf_counter()
            meta["cluster"]["warm_up_s"] = warm_workers(client, warm_jobs, stop=stop)
            if stop.reason:
                return "interrupted"
            timing["warm_up_s"] = time.perf_counter() - t
            t = time.perf_counter()
            jobs = [self.job(i, save_series) for i in todo]
            status = collect(client, jobs, on_result, stop, tick=tick, retries=retries)
            timing["execution_s"] = time.perf_counter() - t
            timing["samples_flown"] = len(todo)
            if status == "complete":
                # closed in a thread while the results are written (run() joins it before it
                # returns): the workers' shut-down is mostly waiting
                exit_ = close.pop_all()
                self._closing = threading.Thread(target=exit_.close, name="twinlift-cluster-close", daemon=True)
                self._closing.start()
            t = time.perf_counter()
        timing["cluster_close_s"] = time.perf_counter() - t
        return status

    # ------------------------------------------------------------ results
    def _frame(self, folder):
        return report.runs_frame(list(folder.done.values()), self.names)

    def _write_runs(self, folder):
        df = self._frame(folder)
        folder.write(journal_mod.RUNS, report.parquet_bytes(df, {"campaign_file": self.source,
                                                                "mission_file": str(self.mission_path)}))
        return df

    def _write_meta(self, folder, meta: dict, extra: dict | None = None) -> None:
        from ..io.results import json_text
        d = {"campaign_file": self.source, "mission_file": str(self.mission_path), "status": meta.get("status"),
             "started": meta.get("started"), "ended": meta.get("ended"),
             "provenance": provenance(meta.get("command")), "cluster": meta.get("cluster", {}),
             "timing": meta.get("timing", {}), "campaign": self.document,
             "mission": self.mission_document(), "samples": self.sample_table()}
        if meta.get("error"):
            d["error"] = meta["error"]
        d.update(extra or {})
        folder.write(journal_mod.META, json_text(d).encode())

    def _finish(self, folder, meta: dict, figures: bool) -> CampaignResult:
        """runs.parquet, summary.txt, figures and campaign.json from the journal."""
        df = self._write_runs(folder)
        metrics, missing = report.key_metrics(df, self.spec.metrics)
        stats = report.statistics(df, metrics)
        title = Path(self.source).stem
        table = report.table_text(stats, self.source, missing)
        folder.write(journal_mod.SUMMARY, (table + "\n").encode())
        files = [journal_mod.RUNS, journal_mod.SUMMARY]
        if figures:
            drawn = [v.name for v in self.spec.vary if v.distribution not in ("sequence", "constant")]
            names = [a.name for a in self.spec.grid] + drawn
            for name, fig in report.figures(df, names, [a.name for a in self.spec.grid], metrics, title).items():
                folder.write(f"{name}.png", report.figure_bytes(fig))
                files.append(f"{name}.png")
        if any(folder.path.glob(f"{journal_mod.SERIES_DIR}/*.parquet")):
            files.append(f"{journal_mod.SERIES_DIR}/")
        meta["ended"] = time.strftime("%Y-%m-%dT%H:%M:%S%z")
        files.append(journal_mod.META)
        self._write_meta(folder, meta, {"statistics": stats, "files": files,
                                        "duplicates_in_journal": folder.duplicates})
        return CampaignResult(out=folder.path, runs=df, stats=stats, table=table, status=meta.get("status", ""),
                              files=files, timing=meta.get("timing", {}), cluster=meta.get("cluster", {}))
