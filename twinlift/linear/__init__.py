"""Linear models about a trim: one UH-60A (twinlift.linear.single), the twin-lift system
(twinlift.linear.twin: bare airframe, SAS, the paper's outer loop; the compiled step's
discrete linearization) and the twin-lift system's modes (twinlift.linear.modal).

The twin-lift names are importable from the package, as they were when it was one
module::

    from twinlift import linear
    lin = linear.linearize(mission, loop="outer")    # a linear.TwinLinearization
    lin.ss()                                         # a python-control StateSpace

They load twinlift.linear.twin (and the compiled step's code) on first use.
"""

#: the names of twinlift.linear.twin that the package itself offers
TWIN = ("LOOPS", "BASES", "INPUTS", "TENSION_NAMES", "OUTPUT_NAMES", "OUTPUT_UNITS", "STICK_INPUTS",
        "DEPENDENT_X1", "DEPENDENT_X2", "PICK_TOLERANCE", "Basis", "constraint_jacobian", "tangent_basis",
        "OperatingPoint", "operating_point", "mixing_matrix", "integral_outputs", "plant_function",
        "sas_function", "law_function", "plant_jacobians", "TwinLinearization", "linearize", "linearize_all",
        "NonlinearLoop", "linear_response", "StepLinearization", "linearize_step")

__all__ = list(TWIN)


def __getattr__(name):
    if name in TWIN:
        from . import twin
        value = getattr(twin, name)
        globals()[name] = value  # found once: later uses are plain attributes
        return value
    raise AttributeError(f"module 'twinlift.linear' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(TWIN))
