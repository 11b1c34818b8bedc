"""Linear models about a trim and their modes, in the manner of python-control.

    from twinlift import linear
    lin = linear.linearize(mission, loop="outer")    # the twin-lift system: a TwinLinearization
    heli = linear.linearize_helicopter()             # one UH-60A (hover): a HelicopterLinearization
    step = linear.linearize_step(mission.prepare())  # the compiled closed-loop step: a StepLinearization
    lin.ss(), heli.ss(), step.ss()                   # python-control StateSpace (the step's discrete, dt)
    ml = linear.modes(lin)                           # [linear.Mode], for either model
    print(linear.table(ml)); linear.find(ml, "drift-apart")

The modules: twinlift.linear.single (one helicopter), twinlift.linear.twin (the twin-lift
system: bare airframe, SAS, the paper's outer loop; the compiled step's discrete
linearization) and twinlift.linear.modal (the modes of either: one Mode class, one table of
coordinate groups). The names below load their module on first use (the twin-lift system's
loads the compiled step's code).
"""

#: the names of twinlift.linear.twin that the package offers
TWIN = ("LOOPS", "BASES", "INPUTS", "TENSION_NAMES", "OUTPUT_NAMES", "OUTPUT_UNITS", "STICK_INPUTS",
        "DEPENDENT_X1", "DEPENDENT_X2", "PICK_TOLERANCE", "Basis", "constraint_jacobian", "tangent_basis",
        "OperatingPoint", "operating_point", "mixing_matrix", "integral_outputs", "plant_function",
        "sas_function", "law_function", "plant_jacobians", "TwinLinearization", "linearize", "linearize_all",
        "NonlinearLoop", "linear_response", "StepLinearization", "linearize_step")
#: the names of twinlift.linear.single (one UH-60A) that the package offers
SINGLE = ("linearize_helicopter", "HelicopterLinearization")
#: the names of twinlift.linear.modal that the package offers
MODAL = ("Mode", "modes", "table", "find", "find_all", "primary_mode", "slowest_oscillation", "to_json",
         "GROUPS", "COORDINATES", "COLUMNS", "SYSTEM_COLUMNS", "HELICOPTER_COLUMNS")

_OWNER = {**{n: "twin" for n in TWIN}, **{n: "single" for n in SINGLE}, **{n: "modal" for n in MODAL}}

__all__ = list(_OWNER)


def __getattr__(name):
    owner = _OWNER.get(name)
    if owner is None:
        raise AttributeError(f"module 'twinlift.linear' has no attribute {name!r}")
    if owner == "twin":
        from . import twin as module
    elif owner == "single":
        from . import single as module
    else:
        from . import modal as module
    value = getattr(module, name)
    globals()[name] = value  # found once: later uses are plain attributes
    return value


def __dir__():
    return sorted(set(globals()) | set(_OWNER))
