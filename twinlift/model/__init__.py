"""The twin-lift system's model at run time (no aerodynamics, no control): the multibody
equations of the generated functions (twinlift.model.equations), the multibody parameters
(params), the Eq. 59 geometry (geometry), the full plant, multibody model plus each
body's aerodynamic wrench (system), and the structure: every choice that changes the
equations (structure.Structure, with its plant part structure.Plant).

The multibody API is importable from the package, as it was when the package was one
module::

    from twinlift import model
    xdot, T = model.multibody(x, w, P)        # paper Eqs. 37-38
    model.energy(x, P), model.length_error(x, P), model.project(x, P), model.points(x, P)

Those names load twinlift.model.equations (and CasADi) on first use, so that importing
twinlift.model.params stays light.
"""

#: the names of twinlift.model.equations that the package itself offers
MULTIBODY = ("NX1", "NX", "NW", "CABLE_MODELS", "as_vector", "fn", "solve", "accelerations", "xdot_expr",
             "dynamics_function", "multibody", "project_expr", "projection_function", "project", "energy",
             "momentum", "length_error", "points")

__all__ = list(MULTIBODY)


def __getattr__(name):
    if name in MULTIBODY:
        from . import equations
        value = getattr(equations, name)
        globals()[name] = value  # found once: later uses are plain attributes
        return value
    raise AttributeError(f"module 'twinlift.model' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(MULTIBODY))
