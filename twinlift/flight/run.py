"""The result of flying a mission: a :class:`Run`.

    run = twinlift.Mission.from_yaml("examples/paper_mission.yaml").run()
    run.complete, run.failure           # True/False; None or a RunFailure (kind, time, cause)
    run.series                          # pandas DataFrame: the columns of timeseries.csv
    run.series.attrs["units"]["x4"]     # 'ft'
    run.summary                         # what summary.json holds (scorecard, provenance)
    print(run.text())                   # the scorecard as the command line prints it
    figs = run.figures()                # {name: matplotlib Figure}, the paper's Figs. 5-12
                                        # (and rotor_speed_power with system.engines)
    run.save("results/x")               # timeseries.csv/.parquet, trim.json, summary.json, figures

Files written by save() (and by twinlift-sim), into a folder written as a transaction
(twinlift.io.outdir): timeseries.csv, timeseries.parquet, trim.json, summary.json and the
figures fig05_load_x ... fig12_load_aero in the chosen format.
"""

from __future__ import annotations

import platform
import sys
import time
from pathlib import Path

import numpy as np

from ..io import plots, results
from ..analysis import scorecard


def provenance(mission, command=None) -> dict:
    """Where a result comes from: versions, the resolved mission as loaded, the command."""
    import casadi
    import numpy

    from ..version import __version__
    return {"twinlift": __version__, "casadi": casadi.__version__, "numpy": numpy.__version__,
            "python": platform.python_version(), "platform": platform.platform(),
            "mission_file": mission.source, "command": list(command) if command is not None else None,
            "time": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "mission": mission.to_dict()}


class Run:
    """A flown mission (complete or not): series, summary, failure, figures, files."""

    def __init__(self, mission, setup, flight, wall_seconds: float = 0.0, command=None):
        self.mission = mission
        self.setup = setup
        self.flight = flight
        self.wall_seconds = wall_seconds
        self._series = None
        self.summary = scorecard.summary(setup, flight, wall_seconds=wall_seconds,
                                         trim_seconds=setup.prepare_seconds)
        self.summary["provenance"] = provenance(mission, command if command is not None else sys.argv)

    # ------------------------------------------------------------ what happened
    @property
    def trim(self):
        return self.setup.trim

    @property
    def complete(self) -> bool:
        return bool(self.flight.complete)

    @property
    def failure(self):
        """None, or the RunFailure that stopped the run (kind, time_s, cause, state)."""
        return self.flight.failure

    @property
    def interrupted(self) -> str | None:
        return self.flight.interrupted

    def raise_for_failure(self) -> "Run":
        """Raise the RunFailure if the run stopped early; else return the run."""
        if self.flight.failure is not None:
            raise self.flight.failure
        return self

    @property
    def data(self) -> np.ndarray:
        """The series as an array (steps x columns), internal order of results.columns()."""
        return self.flight.data

    @property
    def series(self):
        """The series as a pandas DataFrame with the columns and units of timeseries.csv
        (units in ``series.attrs["units"]``)."""
        if self._series is None:
            import pandas as pd
            df = pd.DataFrame(self.flight.data, columns=list(self.flight.columns))
            df.attrs["units"] = dict(results.units_of(self.flight.columns))
            self._series = df
        return self._series

    def column(self, name: str) -> np.ndarray:
        return self.flight.column(name)

    def text(self) -> str:
        """The scorecard as the command line prints it."""
        return scorecard.text(self.summary)

    def stopped_text(self) -> str | None:
        st = self.summary.get("stopped")
        if not st:
            return None
        return f"stopped at t = {st['time_s']:.2f} s ({st.get('kind') or 'stop'})"

    def __repr__(self) -> str:
        state = "complete" if self.complete else (self.stopped_text() or "incomplete")
        return f"Run({self.mission.source!r}, {self.flight.steps} steps, {state})"

    # ------------------------------------------------------------ figures and files
    def figures(self) -> dict:
        """{name: matplotlib Figure}: the paper's Figs. 5-12, and with system.engines rotor_speed_power
        (plots.drive_figure, the events marked); an incomplete run says so."""
        cols = self.flight.columns
        series = {c: self.flight.data[:, k] for k, c in enumerate(cols)}
        title = Path(self.mission.source).stem
        figs = plots.paper_figures(series, title=title, stopped=self.stopped_text())
        if "omega_mr_1" in series:  # system.engines: the rotor speeds and power, the events marked
            figs[plots.DRIVE_FIGURE] = plots.drive_figure(series, self.summary.get("events", ()), title,
                                                          self.stopped_text())
        return figs

    def selection(self) -> "results.Selection":
        """What of the series the files hold: the mission's output.columns, .rate_hz and
        .precision (twinlift.io.results.Selection); the run keeps every step."""
        return results.Selection.of(self.mission.config.output, self.flight.columns, self.setup.dt)

    def write_files(self, out, formats=("csv", "parquet"), figures: bool = True, figure_format: str = "png",
                    dpi: int = 110, written=(), view: bool = False) -> list[str]:
        """Write the run's files into the staging folder of `out` (twinlift.io.outdir.OutputFolder);
        `written`: files already there (e.g. the CSV streamed while flying); view: the replay
        page view.html too. Returns the names; summary.json last. Figures that fail to write
        are left out (and named in the summary)."""
        from ..errors import OutputError
        names = list(written)
        select = self.selection()
        if "csv" in formats and "timeseries.csv" not in names:
            w = results.CsvWriter(out.path("timeseries.csv"), background=False, names=self.flight.columns,
                                  select=select)
            w.write(self.flight.data)
            w.close()
            names.append("timeseries.csv")
        if "parquet" in formats:
            results.write_parquet(out.path("timeseries.parquet"), self.flight.data,
                                  metadata={"twinlift": {"complete": self.complete,
                                                         "mission_file": self.mission.source}},
                                  names=self.flight.columns, select=select)
            names.append("timeseries.parquet")
        results.write_json(out.path("trim.json"), self.trim.as_dict())
        names.append("trim.json")
        figure_error = None
        if figures and self.flight.steps > 1:
            try:
                cols = self.flight.columns
                series = {c: self.flight.data[:, k] for k, c in enumerate(cols)}
                title = Path(self.mission.source).stem
                names += plots.save_paper_figures(series, out.stage, figure_format, dpi, title=title,
                                                  stopped=self.stopped_text())
                if "omega_mr_1" in series:  # system.engines: the rotor speeds and power, the events marked
                    names += plots.save({plots.DRIVE_FIGURE: plots.drive_figure(
                        series, self.summary.get("events", ()), title, self.stopped_text())},
                        out.stage, figure_format, dpi)
            except OutputError as exc:
                figure_error = exc
        elif figures:
            from .. import notices
            notices.notice(f"twinlift: no figures: the run has {self.flight.steps} step(s) and a time history "
                           "needs at least two samples (summary.json says figures_skipped)")
            self.summary["figures_skipped"] = f"{self.flight.steps} step(s): a time history needs at least two samples"
        if view:
            self.view(out.path("view.html"))
            names.append("view.html")
        self.summary["files"] = names + ["summary.json"]
        if figure_error is not None:
            self.summary["figures_failed"] = str(figure_error)
        results.write_json(out.path("summary.json"), self.summary)
        names.append("summary.json")
        if figure_error is not None:
            self._figure_error = figure_error
        return names

    def save(self, folder, formats=None, figures=None, figure_format=None, dpi=None,
             overwrite: bool = False, view: bool = False) -> list[Path]:
        """Write the run's files into folder (defaults: the mission's output section).

        The folder is written as a transaction (twinlift.io.outdir): an existing non-empty
        folder needs overwrite=True, and then only twinlift's own files in it are replaced."""
        from ..io.outdir import OutputFolder
        o = self.mission.config.output
        formats = tuple(formats if formats is not None else o.formats)
        with OutputFolder(folder, overwrite=overwrite) as out:
            names = self.write_files(out, formats, o.figures if figures is None else figures,
                                     figure_format or o.figure_format, dpi or o.dpi, view=view)
            paths = out.commit(names)
        err = getattr(self, "_figure_error", None)
        if err is not None:
            raise err
        return paths

    def view(self, path=None):
        """The replay page of this run (twinlift.io.view, docs/view.md): one self-contained
        HTML file that works offline. path: write it there and return the Path; None:
        return the page's HTML text. A file at path that is not a replay page twinlift
        wrote, or a run's result file, is never replaced: OutputError (io/view.write_page)."""
        from ..io import view
        data = view.build(self.series, self.summary, cfg=self.mission.config, title=Path(self.mission.source).stem,
                          segments=self.setup.segments)
        if path is None:
            return view.page_html(data)
        return view.write_page(data, path, what="Run.view")
