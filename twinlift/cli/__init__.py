"""The command-line tools: one module each (twinlift-sim is twinlift.cli.sim.main, ...).

TOOLS is their list for ``python -m twinlift`` (twinlift/__main__.py); pyproject.toml's
[project.scripts] installs the same tools as console scripts (tests/test_architecture.py
checks that the two agree).
"""

#: name (python -m twinlift NAME; console script twinlift-NAME) -> (module, what it does)
TOOLS = {
    "sim": ("twinlift.cli.sim", "trim, fly and write the results of a mission file"),
    "trim": ("twinlift.cli.trim", "the twin-lift trim of a mission, or one UH-60A's (--single)"),
    "view": ("twinlift.cli.view", "see a run fly: one HTML page, or a GIF/MP4"),
    "campaign": ("twinlift.cli.campaign", "Monte Carlo samples or an envelope sweep of a mission (Dask)"),
    "modes": ("twinlift.cli.modes", "the modes of the linear model about a mission's trim"),
    "optimize": ("twinlift.cli.optimize", "the fastest move within limits (trajectory optimization) and a mission flying it"),
    "equations": ("twinlift.cli.equations", "print a group of the derived equations (LaTeX)"),
}
