"""Optimal control (trajectory optimization): the fastest move of the load the twin-lift system can make under
the paper's controller, within its limits, ending at rest; docs/optimize.md.

    import twinlift as tl
    res = tl.optimize("examples/optimize_move.yaml", out="results/optimize_move")
    res.move_time_s                  # the optimal move's duration (s)
    res.summary["closed_loop"]       # the flight of mission.yaml: final error, attitudes, margins
    res.run.series                   # the flown optimum (twinlift.Run)

    twinlift-optimize examples/optimize_move.yaml --out results/optimize_move
    twinlift-sim results/optimize_move/mission.yaml --out results/optimize_flight

The decision is the command history of the moving channels (the formation's forward
position xbar, the load's height): C2 piecewise cubics of free duration T. The dynamics are
the closed loop, the plant (twinlift.system) under the paper's controller
(twinlift.simulate.control_law), the same CasADi functions the compiled step is built from:
stage 1 minimizes T on its linear model at the trim (direct multiple shooting, IPOPT), stage
2 refines the result on the flown closed loop itself (sequential convex programming, IPOPT
for each subproblem). The result is a commands file and a mission that flies it
(mission.commands; twinlift.command_table): that flight is the one reported.

The package is twinlift.optimal, not twinlift.optimize: a subpackage of that name would
replace the function twinlift.optimize as an attribute of twinlift once imported.

Modules: spec (the spec file), closed_loop (the loop's functions and Jacobians), shooting
(minimum time of a linear system by multiple shooting), profile (the command), refine
(stage 2), solve (the sequence), output (files, summary, figures).
"""

from __future__ import annotations

from pathlib import Path

from .spec import Spec, load as load_spec

__all__ = ["optimize", "Result", "Spec", "load_spec"]


class Result:
    """An optimizer's result: the Solution (twinlift.optimal.solve) and, once written,
    its folder. move_time_s, summary (what summary.json holds), run (the flown optimum),
    quintic_run, profile (the command), files."""

    def __init__(self, solution, summary: dict, folder=None, files=()):
        self.solution = solution
        self.summary = summary
        self.folder = None if folder is None else Path(folder)
        self.files = list(files)

    @property
    def move_time_s(self) -> float:
        return self.solution.profile.T

    @property
    def run(self):
        return self.solution.run

    @property
    def quintic_run(self):
        return self.solution.quintic_run

    @property
    def profile(self):
        return self.solution.profile

    def text(self) -> str:
        """A few lines for the terminal: the move time against the quintic's, the flight."""
        s, c = self.summary, self.summary["closed_loop"]
        q = s["quintic"]
        lines = [f"move time {s['move_time_s']:.2f} s (the paper's quintic: {s['quintic_time_s']:g} s); "
                 f"solver: {s['solver']['status']}, {s['solver']['closed_loop_iterations']} refinements, "
                 f"{s['solver']['ipopt_iterations']} IPOPT iterations, {s['wall_time_s']['total']:.0f} s",
                 f"flown by the paper's controller: load {c['load_error_at_move_end_ft']:.2f} ft from its target at "
                 f"the move's end, at most {c['load_error_max_after_move_ft']:.2f} ft after it, "
                 f"{c['load_error_at_end_ft']:.2f} ft at {c['end_time_s']:g} s; peak attitude "
                 f"{c['peak_attitude_deg']:.2f} deg; smallest blade-angle margin {c['smallest_control_margin_deg']:.2f} "
                 f"deg ({c['smallest_control_margin_control']}); {c['saturated_steps']} saturated steps",
                 f"the quintic flown the same way: {q['load_error_at_move_end_ft']:.2f} ft at its end, overshoot "
                 f"{q['load_overshoot_ft'] if q['load_overshoot_ft'] is not None else float('nan'):.2f} ft, "
                 f"peak attitude {q['peak_attitude_deg']:.2f} deg",
                 "binding: " + (", ".join(s["binding"]) if s["binding"] else "none")]
        return "\n".join(lines)


def optimize(spec, out=None, overwrite: bool = False, log=None) -> Result:
    """Solve an optimizer spec (a path, a mapping or a Spec) and, with `out`, write its
    folder (twinlift.optimal.output; a transaction, like twinlift-sim's). Without `out`
    the flights are made in a temporary folder and nothing is kept but the Result.

    Raises ConfigError (bad spec, exit 2), InfeasibleError (no solution within the
    constraints, exit 3), OutputError (5)."""
    import json
    import shutil
    import tempfile

    from ..io.outdir import OutputFolder
    from . import output, solve
    sp = load_spec(spec)
    if out is None:
        with tempfile.TemporaryDirectory(prefix="twinlift-optimize-") as d:
            sol = solve.solve(sp, Path(d), log)
            return Result(sol, output.summary(sol, []))
    with OutputFolder(out, overwrite=overwrite, given_as="--out") as folder:
        work = folder.path("work")
        work.mkdir()
        sol = solve.solve(sp, work, log)
        names = output.write(sol, folder, sol.flyer)
        shutil.rmtree(work, ignore_errors=True)
        summary = json.loads(folder.path("summary.json").read_text())
        paths = folder.commit(names)
    return Result(sol, summary, folder.final, [p.name for p in paths])

