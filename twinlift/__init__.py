"""twinlift: the twin-lift helicopter system of Prasad, Mittal & Schrage, SymPy-derived and
CasADi-compiled: two UH-60A helicopters carry one load under a spreader bar.

The workflow, from Python::

    import twinlift as tl
    m = tl.Mission.from_yaml("examples/paper_mission.yaml", overrides={"m4": 808})
    trim = m.trim()          # Eq. 59 (Table 2), or steady flight in wind
    run = m.run()            # trim, compile (cached), fly the closed loop (Eqs. 37-58)
    run.series               # pandas DataFrame, the columns of timeseries.csv (units in .attrs)
    run.summary              # the scorecard: the paper's claims, the project's checks, metrics
    run.save("results/x")    # CSV, Parquet, trim.json, summary.json, the paper's Figs. 5-12
    res = tl.optimize("examples/optimize_move.yaml", out="results/opt")   # the fastest move (docs/optimize.md)

Errors: every error twinlift raises on purpose is a TwinliftError with a one-line message
and the exit code the command-line tools use: ConfigError (2), TrimError (3),
InfeasibleError (3), RunFailure (4), OutputError (5), InstallationError (6).

Units inside the package are the paper's: ft, slug, s, lb, rad; z points down. Degrees,
knots and height-up appear only at the user's edge (mission files, CLI output, CSV, plots).
"""

from . import _early  # noqa: F401 - first: Ctrl-C while a console script starts is one line
from . import _legacy
from .errors import (ConfigError, InfeasibleError, InstallationError, Interrupted, OutputError, RunFailure,
                     TrimError, TwinliftError, UnknownNameError)
from .version import __version__

_legacy.install()  # the flat layout's documented import paths (twinlift.params, ...)


def __getattr__(name):
    # Mission and Run load on first use, so that `import twinlift` (and the command-line
    # tools, which import it first) stays light and a broken installation is reported by
    # the tools as one line (exit 6) instead of a traceback at import
    if name == "Mission":
        from .flight.mission import Mission
        return Mission
    if name == "Run":
        from .flight.run import Run
        return Run
    if name == "optimize":
        from .optimal import optimize
        return optimize
    raise AttributeError(f"module 'twinlift' has no attribute {name!r}")

__all__ = ["Mission", "Run", "optimize", "TwinliftError", "ConfigError", "TrimError", "InfeasibleError",
           "RunFailure", "OutputError", "InstallationError", "Interrupted", "UnknownNameError", "load", "__version__"]


def load(path, overrides=None):
    """A mission from its file: Mission.from_yaml(path, overrides)."""
    from .flight.mission import Mission
    return Mission.from_yaml(path, overrides)
