"""The controller and its inputs: the paper's outer loop (feedback linearization, Eqs.
50-58; twinlift.control.feedback), the SAS of Eq. 44 (sas) and its gains (sas_gains), the
mission's gains and the control law's parameter vector (gains), the command trajectories
(commands, Eqs. 60-62) and the routes that make them (routes)."""


def __getattr__(name):
    # twinlift.control.PythonController (kind python), loaded when asked for: validating a
    # mission file imports this package and must not load CasADi
    if name == "PythonController":
        from .python_law import PythonController
        return PythonController
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
