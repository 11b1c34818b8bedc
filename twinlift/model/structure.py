"""The structure of a twin-lift simulation: every choice that changes the equations, in one object.

A :class:`Structure` holds what the compiled functions are built from, not the numbers they
are fed (masses, coefficients, the wind and the seeds are inputs: changing them never
recompiles). It is frozen (hashable: function caches are keyed by it) and passed whole to
everything that builds functions: the control law, the plant's step, the compiled step and
its cache entry (``Structure.name()``, ``Structure.key()``), the trim and the linear models.

Its plant part, :class:`Plant` (``structure.plant``), is what the system's functions
(twinlift.model.system.functions) are built from, and they are cached by it alone: a change
of the integrator or of the controller's design model rebuilds none of them.

Each field's name is the mission file's key and its values are the vocabulary's
(twinlift.vocabulary), from the YAML to the compile cache's key:

    Structure.plant.cables       system.cables              (Eq. 29 for "elastic")
    Structure.plant.rotor_model  system.rotor_model
    Structure.plant.engines      system.engines.model       (twinlift.model.drivetrain)
    Structure.plant.options      system.aero.uh60's model options (uh60.yaml ``option: true``)
    Structure.plant.ground       system.ground (given or not; twinlift.model.contact)
    Structure.integrator         mission.integrator
    Structure.plant_flapping     mission.plant_flapping
    Structure.controller_rotor   mission.controller_rotor
    Structure.outputs            (Python only: the trim's hold loop)
    Structure.sensors            mission.sensors (given or not)
    Structure.controller         mission.controller (None: the paper's law, kind paper; else a
                                 twinlift.control.interface.Controller, keyed by its law)
    Structure.events             mission.events (given or not: the step's event input)

``twinlift.Mission.structure`` is a mission's. A new choice is one field: on :class:`Plant`
if the plant's system functions depend on it (rotor-speed states, say), on
:class:`Structure` if only the step does (a controller's kind, a sensor delay); ``key()``
takes every field, so the compile cache follows without a change here.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from .. import vocabulary
from ..errors import ConfigError
from ..vocabulary import Cables, ControllerRotor, Engines, Integrator, Outputs, PlantFlapping, RotorModel


def _extra_fields(obj, skip: tuple) -> list[str]:
    """"name=value" of obj's dataclass fields beyond skip whose value is not the default."""
    out = []
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if f.name not in skip and v != f.default:
            out.append(f"{f.name}={v}")
    return out


@dataclass(frozen=True)
class Plant:
    """The plant's part of a :class:`Structure`: what the system's functions are built from.

    cables: "inelastic" (the paper's results) or "elastic" (Eq. 29).
    rotor_model: "quasi_steady" (the paper's rotor, Eqs. 39-41) or "dynamic": each main
    rotor's Pitt-Peters inflow and tip-path plane as states (uh60.main_rotor_dynamics,
    carried in the step's s as "r"); its steady state, and so its trim, is the quasi-steady
    rotor of its quasi-steady limit (uh60.DYNAMIC_STEADY_OPTIONS: the steady inflow gradient
    with the moment forcing), which its quasi-steady functions (rotor_state, xdot,
    affine_qs: the trim's) therefore use.
    options: ((name, value), ...) of the UH-60 model options (twinlift.vocabulary.model_options:
    entries of the aerodynamic data that choose between equations), folded into the
    functions built for this plant: the entries of an aerodynamic data vector at these
    places are then ignored (twinlift.model.system.check_options refuses a vector that
    disagrees). None (default): the options are run-time inputs like every other entry
    (correct for any data, slower). A mission's plant has its options (:meth:`of`).
    engines: "none" (the paper's constant rotor speed) or "t700": each helicopter's
    main-rotor speed a state, driven by two T700-GE-700s through a governor and the
    shaft torque balance (twinlift.model.drivetrain; carried in the step's s as "drive");
    with the quasi-steady rotor only.
    ground: False (no ground: the paper's) or True (system.ground: the load's contact with a
    ground plane, twinlift.model.contact, added to its wrench in the accelerations; its numbers,
    the ground's height among them, are the data vector's "ground" block)."""

    cables: Cables = "inelastic"
    rotor_model: RotorModel = "quasi_steady"
    options: tuple | None = None
    engines: Engines = "none"
    ground: bool = False

    def __post_init__(self):
        vocabulary.check("cables", self.cables, vocabulary.CABLES)
        vocabulary.check("rotor_model", self.rotor_model, vocabulary.ROTOR_MODELS)
        vocabulary.check("engines", self.engines, vocabulary.ENGINES)
        if self.engines != "none" and self.rotor_model == "dynamic":
            raise ConfigError("system.engines.model: the rotor-speed state is built for the quasi-steady rotor "
                              "(system.rotor_model: quasi_steady); with system.rotor_model: dynamic use "
                              "system.engines.model: none")
        if self.options is not None:
            known = vocabulary.model_options()
            try:
                opts = tuple((str(n), float(v)) for n, v in self.options)
            except (TypeError, ValueError):
                raise ConfigError(f"options: expected ((name, value), ...) of the model options "
                                  f"({', '.join(known)}), got {self.options!r}") from None
            bad = [n for n, _ in opts if n not in known]
            if bad:
                raise ConfigError(f"options: {', '.join(bad)} not a model option (those of uh60.yaml "
                                  f"marked option: true: {', '.join(known)})")
            # in the file's order: the same options give the same key
            object.__setattr__(self, "options", tuple(sorted(opts, key=lambda o: known.index(o[0]))))

    @classmethod
    def of(cls, cables: str, a, rotor_model: str = "quasi_steady", engines: str = "none",
           ground: bool = False) -> "Plant":
        """The plant with the model options of the aerodynamic data vector `a` (system.AERO)."""
        from .system import options_of  # the data vector's layout is the system's
        return cls(cables, rotor_model, options_of(a), engines, bool(ground))

    @property
    def dynamic(self) -> bool:
        return self.rotor_model == "dynamic"

    @property
    def drive(self) -> bool:
        """True when the rotor speed is a state (engines other than "none")."""
        return self.engines != "none"

    def key(self) -> str:
        """The compile cache's key of the functions built for this plant: ``cables=...``, then
        every other field that is not its default (``;rotor_model=dynamic``), then the options'
        values (``;tail_wake_model=0.0,...``)."""
        key = ";".join([f"cables={self.cables}", *_extra_fields(self, ("cables", "options"))])
        if self.options is None:
            return key
        return f"{key};" + ",".join(f"{n}={v!r}" for n, v in self.options)


@dataclass(frozen=True)
class Structure:
    """Every choice that changes the equations of a closed-loop step (module docstring).

    plant: the plant's part (:class:`Plant`: cables, rotor model, model options).
    integrator: "paper" (the paper's predictor-corrector) or "rk4" (twinlift.flight.integrators).
    plant_flapping: the quasi-steady plant's rotor state within a step: "lagged" (Eq. 41: it
    follows the previous step's control) or "physical" (Eq. 39: it follows the control);
    the dynamic rotor's flapping is a state, and it takes the default.
    controller_rotor: the control law's design model: "quasi_steady" (Eq. 38 with Eq. 39
    substituted, linearized about the lagged control) or "frozen" (Eq. 41 read literally:
    S with the rotor state held; twinlift.flight.simulate.control_law).
    outputs: the law's outputs: "paper" (Eq. 50) or "attachment" (the helicopters' c.g.s
    replaced by their attachment points: the trim's hold loop).
    controller: None (the paper's law of Eqs. 50-58, twinlift.flight.simulate.control_law) or
    a twinlift.control.interface.Controller (another law in the step; equal, and hashed, by
    its law's key: never by its numbers). Only the step depends on it: it is left out of
    name() and key() when None, so the paper's step is the one it always was.
    sensors: False (the law sees the true state) or True (it sees the true state plus a
    measurement error, one more per-step input of the step: twinlift.control.sensors;
    mission.sensors); left out of name() and key() when False."""

    plant: Plant = field(default_factory=Plant)
    integrator: Integrator = "paper"
    plant_flapping: PlantFlapping = "lagged"
    controller_rotor: ControllerRotor = "quasi_steady"
    outputs: Outputs = "paper"
    controller: object = None
    sensors: bool = False
    #: the control's delay line (twinlift.control.timing; mission.controller.rate_hz,
    #: delay_s): None (the law's output applied at once) or its length in steps
    control_line: object = None
    #: the measurement's delay line (mission.sensors.delay_s): 0 (none) or its length in steps
    sensor_line: int = 0
    #: the step takes the events' per-step input (mission.events given: signals.EVENT_INPUTS,
    #: engine and cable factors; twinlift.flight.events): the events' kinds and times are
    #: numbers, never part of the step; left out of name() and key() when False
    events: bool = False

    def __post_init__(self):
        if not isinstance(self.plant, Plant):
            raise ConfigError(f"plant: expected a twinlift.model.structure.Plant, got {type(self.plant).__name__}")
        vocabulary.check("integrator", self.integrator, vocabulary.INTEGRATORS)
        vocabulary.check("plant_flapping", self.plant_flapping, vocabulary.PLANT_FLAPPING)
        vocabulary.check("controller_rotor", self.controller_rotor, vocabulary.CONTROLLER_ROTORS)
        vocabulary.check("outputs", self.outputs, vocabulary.OUTPUT_SETS)
        if self.controller is not None and not (hasattr(self.controller, "key") and hasattr(self.controller, "ident")):
            raise ConfigError(f"controller: expected None (the paper's) or a twinlift.control.interface.Controller, "
                              f"got {type(self.controller).__name__}")

    def name(self) -> str:
        """The compiled step's name: ``step_<cables>_<integrator>_<plant_flapping>_<controller_rotor>_<outputs>``
        (``dynamic`` in the flapping's place for the dynamic rotor, whose flapping is a state)."""
        p = self.plant
        flapping = "dynamic" if p.dynamic else self.plant_flapping
        name = f"step_{p.cables}_{self.integrator}_{flapping}_{self.controller_rotor}_{self.outputs}"
        name = f"{name}_ground" if p.ground else name
        name = name if self.controller is None else f"{name}_{self.controller.ident()}"
        name = f"{name}_sensed" if self.sensors else name
        name = name if self.control_line is None else f"{name}_held{self.control_line}"
        name = name if not self.sensor_line else f"{name}_sdelay{self.sensor_line}"
        return f"{name}_events" if self.events else name

    def key(self) -> str:
        """The compile cache's key of the step: the plant's key, then every other field
        (``;integrator=paper;plant_flapping=lagged;...``)."""
        rest = [f"{f.name}={getattr(self, f.name)}" for f in dataclasses.fields(self)
                if f.name not in ("plant", "controller", "sensors", "control_line", "sensor_line", "events")]
        if self.controller is not None:
            rest.append(f"controller={self.controller.key()}")
        if self.sensors:
            rest.append("sensors=True")
        if self.control_line is not None:
            rest.append(f"control_line={self.control_line}")
        if self.sensor_line:
            rest.append(f"sensor_line={self.sensor_line}")
        if self.events:
            rest.append("events=True")
        return ";".join([self.plant.key(), *rest])

    def replace(self, **changes) -> "Structure":
        """A copy with some fields changed (the plant's fields by their names too:
        ``s.replace(cables="elastic", integrator="rk4")``)."""
        plant_names = {f.name for f in dataclasses.fields(Plant)}
        plant = {k: changes.pop(k) for k in list(changes) if k in plant_names}
        if plant:
            changes["plant"] = dataclasses.replace(changes.get("plant", self.plant), **plant)
        return dataclasses.replace(self, **changes)
