"""`twinlift-sim MISSION.yaml [--out DIR] [--set name=value ...]`: trim, fly, write results.

Writes into DIR (default: the mission file's output.folder), as a transaction (the old
results stay until the new ones are complete; files twinlift did not write are never
touched; twinlift.io.outdir):
  timeseries.csv, timeseries.parquet   one row per step (columns and units: twinlift.io.results)
  trim.json        the trim, as `twinlift-trim MISSION.yaml --json` prints it
  summary.json     the scorecard (the paper's claims, the project's checks), provenance
  fig05..fig12     the paper's Figs. 5-12 (PNG, PDF or SVG)
Exit status: 0 done; 2 bad input; 3 the trim failed; 4 the run stopped (diverged, rank
loss, saturation, ...), results up to that point written and flagged incomplete; 5 the
results cannot be written; 6 installation (generated/, compiled code); 130/143
interrupted (SIGINT or SIGTERM): while flying, results so far written and flagged
incomplete; before, nothing written. No traceback unless --debug.
"""

from __future__ import annotations

import argparse
import sys
import time
from . import common


def _parser():
    ap = argparse.ArgumentParser(prog="twinlift-sim", description=__doc__.splitlines()[0])
    ap.add_argument("mission", help="mission file (YAML)")
    ap.add_argument("--out", help="output folder (default: output.folder of the mission file)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="override a parameter (m1 ... g, rho) or a key path (mission.time_step_s=0.01)")
    ap.add_argument("--overwrite", action="store_true",
                    help="replace twinlift's files in an existing output folder (never other files)")
    ap.add_argument("--no-figures", action="store_true", help="skip the figures")
    ap.add_argument("--view", action="store_true",
                    help="also write view.html, the 3-D replay page (twinlift-view; docs/view.md)")
    ap.add_argument("--figure-format", choices=("png", "pdf", "svg"), help="figure file format (default png)")
    ap.add_argument("--dpi", type=int, help="figure resolution (dots per inch, default 110)")
    ap.add_argument("--path", choices=("fused", "steps"), default="fused",
                    help="fused: many steps per compiled call (default); steps: one call per step")
    ap.add_argument("--quiet", action="store_true", help="no progress bar (the scorecard is still printed)")
    common.standard_options(ap, "twinlift-sim")
    return ap


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    return common.run("twinlift-sim", _run, args, debug=args.debug)


def _run(args) -> int:
    from .. import artifacts
    from ..io import results
    from ..errors import ConfigError, Interrupted
    from .. import config
    from ..flight.mission import Mission
    from ..io.outdir import OutputFolder
    from ..io.progress import ProgressBar

    results.ignore_file_size_signal()
    t_start = time.perf_counter()
    with common.Signals() as sig, common.Preload(("pandas", "pyarrow.parquet", "matplotlib.figure",
                                                  "matplotlib.backends.backend_agg")) as loading:
        mission = Mission.from_yaml(args.mission, args.set, given=config.CLI)
        o = mission.config.output
        if args.dpi is not None and not 30 <= args.dpi <= 600:
            raise ConfigError(f"--dpi {args.dpi}: expected a number from 30 to 600")
        out_name = args.out if args.out else o.folder
        try:
            with OutputFolder(out_name, overwrite=args.overwrite,
                              given_as="--out" if args.out else f"{args.mission}: output.folder") as out:
                artifacts.manifest()
                setup = mission.prepare()
                sig.flying()  # from here on an interrupt stops the flight and keeps what was flown
                tr = setup.trim
                law = setup.python_law or setup.structure.controller   # kind python: the user's function
                if not args.quiet:
                    common._say(f"twinlift-sim: {args.mission}: trimmed ({tr.method}, residual {tr.residual:.1e}); "
                                f"flying {mission.config.mission.end_time_s:g} s at dt = {setup.dt:g} s "
                                f"({mission.config.mission.integrator}, {mission.config.system.cables} cables"
                                + ("" if law is None else f", controller {law.kind}: {law.origin}") + ")")
                sinks, written = [], []
                loading.join()  # before the CSV writer's fork
                if "csv" in o.formats:
                    names = results.columns(mission.structure.plant.drive, mission.structure.sensors,
                                             mission.structure.events,
                                             mission.structure.plant.ground)
                    writer = results.CsvWriter(out.path("timeseries.csv"), names=names,
                                               select=results.Selection.of(o, names, setup.dt))
                    sinks.append(writer)
                try:
                    run = mission.run(progress=None if args.quiet else ProgressBar(), stop=sig.stop, sinks=sinks,
                                      path=args.path, setup=setup)
                    run.summary["wall_time_s"]["total"] = time.perf_counter() - t_start
                    # the CSV's child may still be formatting: the other files are written
                    # meanwhile, and the folder is committed only once it has finished; the
                    # figures fork a child, so the CSV's sender thread ends before them
                    figures = o.figures and not args.no_figures
                    if figures:
                        for w in sinks:
                            w.drain()
                    written = [w.path.name for w in sinks]
                    names = run.write_files(out, o.formats, figures,
                                            args.figure_format or o.figure_format, args.dpi or o.dpi, written,
                                            view=args.view)
                    for w in sinks:
                        w.close()
                except BaseException:
                    for w in sinks:
                        w.abort()
                    raise
                out.commit(names)
        except Interrupted as exc:
            raise Interrupted(f"{exc} before flying (in the trim or set-up); nothing written, the output "
                              f"folder is as it was", exc.signal_name) from None
        except Exception:
            if sig.pending and not sig.reason:
                # the signal's exception was swallowed inside CasADi and came out as another
                # error (a failed load, a failed Newton step): the signal is the cause
                raise Interrupted(f"interrupted by {sig.pending} before flying (in the trim or set-up); "
                                  "nothing written, the output folder is as it was", sig.pending) from None
            raise
    where = out.given
    print(run.text())
    fig_err = getattr(run, "_figure_error", None)
    if run.failure is not None:
        common._say(f"twinlift-sim: {run.failure}; results up to then are in {where} (summary.json: complete = false)")
        return run.failure.exit_code
    if run.interrupted:
        common._say(f"twinlift-sim: {run.interrupted} at t = {run.flight.steps * setup.dt:.2f} s; results so far "
                    f"are in {where} (summary.json: complete = false)")
        return sig.code
    if fig_err is not None:
        common._say(f"twinlift-sim: {fig_err}; the other results are in {where}")
        return fig_err.exit_code
    if sig.reason:  # a signal while the (complete) results were being written: they were finished
        common._say(f"twinlift-sim: {sig.reason} after the flight; the results were completed and are in "
                    f"{where} (summary.json: complete = true)")
        return sig.code
    common._say(f"twinlift-sim: results in {where}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
