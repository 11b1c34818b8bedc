"""The words a mission file may use and the runtime checks against, defined once, and light.

Light on purpose: typing, functools and the YAML tables only (no numpy, no CasADi, nothing of
the model), so that validating a mission file (twinlift.config.schema imports this module)
loads none of the physics, and so that every module checks its arguments against the same
words (tests/test_structure.py checks both).

1. **The structural choices**: what changes the equations, not the numbers
   (twinlift.model.structure.Structure holds one of each). Each is a ``Literal`` type, which
   the schema uses as the key's type, and a tuple of its values (``typing.get_args``), which
   the runtime checks against. The name is the same from the mission file to the compile
   cache's key:

   ============== ================= ======================== =====================================
   type           tuple             mission-file key          values
   ============== ================= ======================== =====================================
   Cables         CABLES            system.cables            inelastic (the paper's), elastic (Eq. 29)
   RotorModel     ROTOR_MODELS      system.rotor_model       quasi_steady (Eqs. 39-41), dynamic
   Engines        ENGINES           system.engines.model     none (constant rotor speed, the paper's),
                                                             t700 (rotor speed a state, two T700s)
   Integrator     INTEGRATORS       mission.integrator       paper, rk4 (twinlift.flight.integrators)
   PlantFlapping  PLANT_FLAPPING    mission.plant_flapping   lagged (Eq. 41), physical (Eq. 39)
   ControllerRotor CONTROLLER_ROTORS mission.controller_rotor quasi_steady, frozen (the law's S)
   Outputs        OUTPUT_SETS       (none: Python only)      paper (Eq. 50), attachment (the trim's
                                                             hold loop: attachment points for c.g.s)
   ControllerKind CONTROLLER_KINDS  mission.controller.kind  paper (Eqs. 50-58), lqr, robust, custom
                                                             (twinlift.control.interface), python
                                                             (twinlift.control.python_law)
   ============== ================= ======================== =====================================

   ``CABLES`` is also what ``make generate`` derives (modeling/statespace.py ``CABLE_MODELS``,
   ``generated/manifest.json`` ``cable_models``); tests/test_structure.py checks that they agree.

2. **The data tables**: where each lives (``TABLES``), the names of its entries read from the
   file itself (:func:`entry_names`), the UH-60 model options (:func:`model_options`: the
   ``uh60.yaml`` entries marked ``option: true``: they choose between equations, so a plant's
   values of them are part of its structure) and the blade-angle limits of ``uh60.yaml`` by
   control (:func:`blade_limits_deg`, paper Table 2).

3. **The multibody parameters' plausible ranges** (:data:`PARAM_RANGES`, :func:`param_rule`,
   :func:`param_range_text`), used by the schema and by ``twinlift.model.params.check``.

4. **The columns of a commands file** (``mission.commands``; :data:`COMMAND_CHANNEL_KEYS`,
   :data:`COMMAND_RATE_KEYS`, :data:`COMMAND_COLUMN_KEYS`), which the schema checks and
   twinlift.control.command_table reads.
"""

from __future__ import annotations

import functools
from typing import Literal, get_args

from .errors import ConfigError
from .io import tables

# ---------------------------------------------------------------- 1. structural choices

Cables = Literal["inelastic", "elastic"]
RotorModel = Literal["quasi_steady", "dynamic"]
Engines = Literal["none", "t700"]
Integrator = Literal["paper", "rk4"]
PlantFlapping = Literal["lagged", "physical"]
ControllerRotor = Literal["quasi_steady", "frozen"]
Outputs = Literal["paper", "attachment"]
ControllerKind = Literal["paper", "lqr", "robust", "custom", "python"]
#: the kinds of mission.events (twinlift.flight.events): not a structural choice (an event's
#: kind and time are run-time inputs of the step), the words of the key
EventKind = Literal["engine_failure", "cable_break", "release"]

CABLES: tuple = get_args(Cables)
ROTOR_MODELS: tuple = get_args(RotorModel)
ENGINES: tuple = get_args(Engines)
INTEGRATORS: tuple = get_args(Integrator)
PLANT_FLAPPING: tuple = get_args(PlantFlapping)
CONTROLLER_ROTORS: tuple = get_args(ControllerRotor)
OUTPUT_SETS: tuple = get_args(Outputs)
CONTROLLER_KINDS: tuple = get_args(ControllerKind)
EVENT_KINDS: tuple = get_args(EventKind)


def words(values: tuple) -> str:
    """'a', 'b' or 'c': the values as the schema's messages list them."""
    quoted = [repr(v) for v in values]
    return quoted[0] if len(quoted) == 1 else f"{', '.join(quoted[:-1])} or {quoted[-1]}"


def check(name: str, value, values: tuple) -> None:
    """ConfigError (one line) unless value is one of values: "name: expected one of ..., got ..."."""
    if not isinstance(value, str) or value not in values:
        raise ConfigError(f"{name}: expected one of {words(values)}, got {value!r}")


# ---------------------------------------------------------------- 2. the data tables

#: the data tables (``{name: {value, unit, source}}`` YAML, read by twinlift.io.tables) by name
TABLES = {
    "uh60": "twinlift.aero:data/uh60.yaml",     # the UH-60A (twinlift.aero.uh60)
    "load": "twinlift.aero:data/load.yaml",     # the container (twinlift.aero.load)
    "bar": "twinlift.aero:data/bar.yaml",       # the spreader bar (twinlift.aero.bar)
    "ground": "twinlift.aero:data/ground.yaml", # the load's ground contact (twinlift.model.contact)
    "parameters": "twinlift:data/parameters.yaml",  # the multibody parameters (twinlift.model.params)
    "sas": "twinlift:data/sas.yaml",            # the SAS gains, by section (twinlift.control.sas_gains)
}


@functools.lru_cache(maxsize=None)
def entry_names(table: str, section: str | None = None) -> tuple:
    """The names of a data table's entries (of one section), in the file's order."""
    return tuple(tables.read(TABLES[table], section))


@functools.lru_cache(maxsize=None)
def model_options() -> tuple:
    """The UH-60 model options: the ``uh60.yaml`` entries marked ``option: true`` (0 or 1; they
    choose between equations), in the file's order."""
    return tuple(n for n, e in tables.read(TABLES["uh60"]).items() if isinstance(e, dict) and e.get("option") is True)


#: uh60.yaml entries that the twin-lift system's equations do not read (issue 27: a mission
#: accepted them and changed nothing). They serve the single-helicopter trim
#: (twinlift-trim --single) and the record of the UH-60A; in a mission they are refused with
#: where the twin-lift model takes the quantity from. Checked by
#: tests/test_nothing_lost.py::test_11_the_refused_uh60_entries_change_nothing_in_the_model.
NOT_IN_TWIN_LIFT = {
    "rho": "the twin-lift system's air density is system.air_density_slug_ft3 (or --set rho=...)",
    "weight": "the helicopters' masses are system.parameters.m1 and m2 (slug)",
    "Ixx": "the helicopters' inertias are system.parameters.Ixx1, Ixx2 ... (slug ft^2)",
    "Iyy": "the helicopters' inertias are system.parameters.Iyy1, Iyy2 ... (slug ft^2)",
    "Izz": "the helicopters' inertias are system.parameters.Izz1, Izz2 ... (slug ft^2)",
    "Ixz": "the twin-lift model's helicopters have no product of inertia (system.parameters)",
}


def blade_limits_deg(uh60: dict) -> dict:
    """{control: (lo, hi)} of the blade-angle limits in the values of a uh60.yaml table, deg,
    controls in the order of twinlift.signals.CONTROL_NAMES (paper Table 2: collective and
    tail-rotor collective from min to max, the cyclics symmetric)."""
    return {"theta0": (uh60["theta0_min_deg"], uh60["theta0_max_deg"]),
            "A1s": (-uh60["A1s_max_deg"], uh60["A1s_max_deg"]),
            "B1s": (-uh60["B1s_max_deg"], uh60["B1s_max_deg"]),
            "theta0TR": (uh60["theta0TR_min_deg"], uh60["theta0TR_max_deg"])}


# ---------------------------------------------------------------- 3. parameter ranges

#: where each multibody parameter may lie, by family: outside these ranges the model has no
#: meaning (a massless load, a 1e300-ft attachment offset) and the trim or the flight would
#: fail in ways that do not name the input. Engineering choices, far wider than any real twin lift.
PARAM_RANGES = {
    "m": (1.0, 1e5, "slug: a 32-lb to a 3.2-million-lb body"),
    "I": (1.0, 1e8, "slug ft^2"),
    "Ixz": (-1e7, 1e7, "slug ft^2"),
    "h": (0.0, 100.0, "ft"),
    "L": (1.0, 1000.0, "ft"),
    "l": (0.0, 200.0, "ft"),
    "lc": (1.0, 1000.0, "ft: a cable"),
    "k": (0.0, 1e10, "lb/ft"),
    "c": (0.0, 1e8, "lb s/ft"),
    "g": (0.0, 100.0, "ft/s^2: 0 for studies without gravity"),
}


def param_rule(name: str) -> tuple:
    """The range (lo, hi, words) a multibody parameter must lie in (its family's PARAM_RANGES)."""
    if name.startswith("Ixz"):
        return PARAM_RANGES["Ixz"]
    if name[:1] == "I":
        return PARAM_RANGES["I"]
    if name in ("h1", "h2"):
        return PARAM_RANGES["h"]
    if name in ("L", "l", "g"):
        return PARAM_RANGES[name]
    if name[:1] == "l" and name[1:].isdigit():
        return PARAM_RANGES["lc"]
    return PARAM_RANGES[name[:1]]


def param_range_text(name: str) -> str:
    lo, hi, what = param_rule(name)
    return f"expected a number from {lo:g} to {hi:g} ({what})"


# ------------------------------------------------------------------ 4. a commands file's columns

#: mission.commands' channel keys: {key: (command channel, the file's unit)}, each a change
#: from the trim like a segment's target (height up; heading: the formation's)
COMMAND_CHANNEL_KEYS = {"xbar_ft": ("xbar", "ft"), "ybar_ft": ("ybar", "ft"), "height_ft": ("height", "ft"),
                        "heading_deg": ("heading", "deg")}
#: the optional rate keys of each channel: (first, second derivative), given both or neither
COMMAND_RATE_KEYS = {"xbar_ft": ("xbar_fps", "xbar_fps2"), "ybar_ft": ("ybar_fps", "ybar_fps2"),
                     "height_ft": ("height_fps", "height_fps2"), "heading_deg": ("heading_dps", "heading_dps2")}
#: every key a commands file's ``columns`` may have
COMMAND_COLUMN_KEYS = tuple(COMMAND_CHANNEL_KEYS) + tuple(k for pair in COMMAND_RATE_KEYS.values() for k in pair)
