"""A mission from its file to its results: the public entry point.

    import twinlift as tl
    m = tl.Mission.from_yaml("examples/paper_mission.yaml", overrides={"m4": 808})
    tr = m.trim()                 # the initial condition (Eq. 59, or steady flight in wind)
    run = m.run()                 # trim, compile (cached), fly: a twinlift.Run
    run.series["x4"], run.summary["claims"], run.failure
    run.save("results/x")         # timeseries.csv/.parquet, trim.json, summary.json, figures

Mission.structure is every choice of the file that changes the equations
(twinlift.model.structure.Structure); Mission.prepare() builds the Setup (the structure, the
step's run constants by name, trim, compiled step, commands, the air each body meets,
pre-flight warnings); twinlift.flight.fly flies it chunk by chunk,
checked by twinlift.flight.monitor (the run-time failures); twinlift.flight.run.Run holds
the result.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import config, notices, signals
from ..aero import bar, load, uh60
from ..aero.frames import DEG
from ..air import points as air_data
from ..control import commands, routes, sas_gains
from ..control.gains import control_vector, named_gains
from ..errors import ConfigError, TrimError
from ..model import contact, equations, params as mb_params, system
from ..model.structure import Plant, Structure
from . import simulate, trim as twin_trim
from .fly import check_arguments, fly


class Mission:
    """A validated mission, ready to trim and fly (Python's entry point to twinlift).

    Build one with :meth:`from_yaml` or :meth:`from_dict`; :meth:`with_overrides` returns a
    new validated mission with names as in ``--set`` (``{"m4": 850, "mission.integrator":
    "rk4"}``); an invalid value raises :class:`twinlift.ConfigError` with the one-line
    message the command line prints.

    Units: the mission file's (ft, s, deg, kt; heights up); inside, ft, slug, s, lb, rad
    with z down.
    """

    def __init__(self, cfg: config.MissionFile, source: str = "<mission>", document: dict | None = None,
                 base_dir=None):
        if not isinstance(cfg, config.MissionFile):
            raise TypeError(f"expected a twinlift.config.MissionFile, got {type(cfg).__name__} "
                            "(use Mission.from_yaml or Mission.from_dict)")
        self.config = cfg
        self.source = str(source)
        self._document = document if document is not None else cfg.model_dump(mode="json")
        self._trim = None
        self._controller = _FROM_FILE    # with_controller's, else mission.controller's
        #: the folder that files named in the mission (mission.commands.file) are relative to
        self.base_dir = Path(base_dir) if base_dir is not None else Path.cwd()
        self._table = self._read_table()

    # ------------------------------------------------------------ construction
    @classmethod
    def from_yaml(cls, path, overrides=None, *, given: config.Given | None = None) -> "Mission":
        """Read a mission file; overrides: {name: value} or ["name=value", ...] as in --set.

        given: how an error names an override: by default as this call
        (``Mission.from_yaml(..., overrides={'m4': -1})``); config.CLI: as the command
        line's ``--set m4=-1`` (the command-line tools)."""
        source = str(path)
        doc = config.document(path)
        return cls._from_document(doc, source, overrides, given or config.Given("Mission.from_yaml(..., overrides={})"),
                                  Path(path).parent)

    @classmethod
    def from_dict(cls, d: dict, source: str = "<dict>", overrides=None, *,
                  given: config.Given | None = None, base_dir=None) -> "Mission":
        """A mission from a mapping with the mission file's sections (missing keys: defaults);
        overrides and given as in from_yaml; base_dir: the folder the files it names
        (mission.commands.file) are relative to (default: the current one)."""
        if not isinstance(d, dict):
            raise ConfigError(f"{source}: expected a mapping with the sections {', '.join(config.TOP_KEYS)}, "
                              f"got {type(d).__name__}")
        return cls._from_document(d, source, overrides, given or config.Given("Mission.from_dict(..., overrides={})"),
                                  base_dir)

    @classmethod
    def _from_document(cls, doc: dict, source: str, overrides, given: config.Given, base_dir=None) -> "Mission":
        if overrides is None:
            overrides = {}
        if isinstance(overrides, dict):
            doc2, touched = config.apply_values(doc, overrides, source, given)
        elif isinstance(overrides, (list, tuple)):
            doc2, touched = config.apply_overrides(doc, list(overrides), source, given)
        else:
            raise ConfigError(f"{source}: overrides: expected a mapping {{name: value}} or a list of "
                              f"'name=value', got {type(overrides).__name__}")
        return cls(config.parse(doc2, source, touched), source, doc2, base_dir)

    def with_overrides(self, overrides, *, given: config.Given | None = None) -> "Mission":
        """A new, validated mission with overrides ({name: value} or ["name=value"]) applied;
        an error names an override as this call (``with_overrides({'m4': -1})``), or as
        `given` says (config.CLI: ``--set m4=-1``)."""
        m = self._from_document(self._document, self.source, overrides, given or config.Given("with_overrides({})"),
                                self.base_dir)
        if self._controller is not _FROM_FILE and self._given_controller:
            m._controller, m._given_controller = self._controller, True
        return m

    _given_controller = False

    def with_controller(self, controller) -> "Mission":
        """The same mission flown by another law: a twinlift.control.interface.Controller (a
        custom law: ``Controller(build, parameters={...})``), a
        twinlift.control.PythonController (kind python: a Python function called at
        mission.controller.rate_hz, ``PythonController(control, parameters={...})``),
        "lqr", "robust" or "paper" (docs/controllers.md). The mission file's mission.controller is then ignored."""
        m = Mission(self.config, self.source, self._document, self.base_dir)
        m._controller, m._given_controller = _resolve_controller(controller, self), True
        return m

    @property
    def controller(self):
        """The law that flies the mission: None for the paper's (mission.controller.kind paper),
        else a twinlift.control.interface.Controller (with_controller's, or the file's:
        kind lqr, robust (twinlift.control.robust), or custom with its law loaded from mission.controller.law),
        or a twinlift.control.python_law.PythonController (kind python: the function of
        mission.controller.law)."""
        if self._controller is _FROM_FILE:
            self._controller = _file_controller(self)
        return self._controller

    def _read_table(self):
        """The command table of mission.commands (control.command_table), checked now, so a
        bad file is refused before anything is trimmed or compiled; None without one."""
        c = self.config.mission.commands
        if c is None:
            return None
        from ..control.command_table import CommandTable
        path = Path(c.file)
        return CommandTable.read(path if path.is_absolute() else self.base_dir / path, c.time_column, c.mapping(),
                                 c.ends, self.config.mission.end_time_s, self.source)

    @property
    def command_table(self):
        """The mission's command table (control.command_table.CommandTable) or None."""
        return self._table

    def to_dict(self) -> dict:
        """The resolved mission (every key, defaults filled in), in the file's units."""
        return self.config.model_dump(mode="json")

    def __repr__(self) -> str:
        m = self.config.mission
        return (f"Mission({self.source!r}: {m.end_time_s:g} s at dt = {m.time_step_s:g} s, "
                f"{len(m.segments)} segments, {self.config.system.cables} cables)")

    # ------------------------------------------------------------ the model it defines
    @property
    def structure(self) -> Structure:
        """Every choice of the mission file that changes the equations, under the file's names
        (twinlift.model.structure.Structure): system.cables, system.rotor_model, system.engines.model and the UH-60
        model options of system.aero.uh60 (its plant part, Plant.of), mission.integrator,
        mission.plant_flapping, mission.controller_rotor. The other data are run-time inputs."""
        s, m = self.config.system, self.config.mission
        return Structure(plant=Plant.of(s.cables, self.aero, s.rotor_model, s.engines.model, s.ground is not None),
                         integrator=m.integrator,
                         plant_flapping=m.plant_flapping, controller_rotor=m.controller_rotor,
                         controller=_compiled_law(self.controller), sensors=m.sensors is not None,
                         events=bool(m.events),
                         **self._lines())

    def _lines(self) -> dict:
        """The structure's delay lines (twinlift.control.timing) of mission.controller.rate_hz,
        delay_s and mission.sensors.delay_s: absent, none."""
        from ..control import timing
        m = self.config.mission
        out = {}
        if m.controller.rate_hz is not None or m.controller.delay_s is not None:
            out["control_line"] = timing.line_length(timing.steps_of(m.controller.delay_s or 0.0, m.time_step_s, "delay_s"))
        if m.sensors is not None and m.sensors.delay_s:
            out["sensor_line"] = timing.line_length(timing.steps_of(m.sensors.delay_s, m.time_step_s, "delay_s"))
        return out

    def timing(self):
        """The per-step inputs of the structure's delay lines (twinlift.control.timing.Timing)."""
        from ..control import timing
        m, st = self.config.mission, self.structure
        ctl = m.controller
        return timing.Timing(
            every=1 if ctl.rate_hz is None else timing.every_of(ctl.rate_hz, m.time_step_s, "rate_hz"),
            delay=timing.steps_of(ctl.delay_s or 0.0, m.time_step_s, "delay_s"), control_line=st.control_line,
            sensor_delay=0 if m.sensors is None else timing.steps_of(m.sensors.delay_s, m.time_step_s, "delay_s"),
            sensor_line=st.sensor_line)

    @property
    def parameters(self) -> dict:
        """The plant's multibody parameters (names of twinlift.model.params), internal units."""
        return config.merged_parameters(self.config)

    @property
    def controller_parameters(self) -> dict:
        """The multibody parameters the controller's model assumes."""
        P = self.parameters
        P.update(self.config.mission.controller_model_parameters)
        return P

    @property
    def aero(self) -> np.ndarray:
        """The plant's aerodynamic data vector (system.AERO)."""
        a = self.config.system.aero
        g = self.config.system.ground
        ground = None if g is None else contact.ground_params({**g.contact, "height": g.height_ft})
        return system.aero_vector(uh60.load_params(a.uh60), load.load_params(a.load), bar.bar_params(a.bar), ground)

    @property
    def rho(self) -> float:
        return float(self.config.system.air_density_slug_ft3)

    @property
    def limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Blade-angle limits (lo, hi), rad, per helicopter (theta0, A1s, B1s, theta0TR)."""
        L = self.config.system.limits_deg
        lo = np.array([getattr(L, n)[0] for n in signals.CONTROL_NAMES]) * DEG
        hi = np.array([getattr(L, n)[1] for n in signals.CONTROL_NAMES]) * DEG
        return lo, hi

    def segments(self) -> list[commands.Segment]:
        """The mission's segments (targets relative to the start) as quintic moves (changes;
        ft, and rad for the heading channel), with the route's legs (twinlift.control.routes)."""
        return routes.plan_segments(self.config.mission)

    # ------------------------------------------------------------ trim, prepare, run
    def trim(self, enforce_limits: bool = True) -> twin_trim.TwinTrim:
        """The initial condition (twinlift.flight.trim): Eq. 59 hover in still air, else steady flight
        of the whole formation in the mission's steady wind (cached). enforce_limits False:
        return a trim whose blade angles lie beyond the limits instead of raising TrimError
        (for study: it cannot be flown)."""
        psi_bar, psi_heli = formation_headings(self.config, self.source)
        if not enforce_limits:
            c = self.config
            x4, y4 = c.trim.load_position_ft
            return twin_trim.trim(self.structure, self.parameters, self.rho, load_position=(x4, y4, -c.trim.load_height_ft),
                                  psi_bar=psi_bar, limits=self.limits, aero=self.aero,
                                  wind=air_data.trim_wind(c), velocity=air_data.trim_velocity(c), psi_heli=psi_heli)
        if self._trim is None:
            c = self.config
            x4, y4 = c.trim.load_position_ft
            try:
                tr = twin_trim.trim_on_ground(self.structure, self.parameters, self.rho, (x4, y4), c.trim.cable_slack_ft,
                                              psi_bar=psi_bar, limits=self.limits, aero=self.aero) \
                    if c.trim.load_on_ground else twin_trim.trim(self.structure, self.parameters, self.rho,
                                    load_position=(x4, y4, -c.trim.load_height_ft),
                                    psi_bar=psi_bar, limits=self.limits,
                                    aero=self.aero, wind=air_data.trim_wind(c),
                                    velocity=air_data.trim_velocity(c), psi_heli=psi_heli)
                tr.check_limits(*self.limits)
            except TrimError as exc:
                exc.source = self.source
                raise
            self._trim = tr
        return self._trim

    def control_vector(self, trim=None) -> np.ndarray:
        """The control law's parameter vector (signals.CTRL) for flying from trim (default
        the mission's): its gains (Eq. 58), limits, SAS (Eq. 44) and swing damping."""
        c = self.config
        tr = self.trim() if trim is None else trim
        sas_g, sas_auth = sas_gains.load_sas(c.system.sas.gains)
        if c.system.sas.authority_in is not None:
            sas_auth = np.asarray(c.system.sas.authority_in, float)
        if not c.system.sas.enabled:
            sas_g = np.zeros(6)
        return control_vector(tr, named_gains(c), self.limits, sas_g, sas_auth, c.mission.swing_damping.gains())

    def prepare(self, jit: bool = True, tiered: bool = True) -> "Setup":
        """Everything the flight needs: the trim, the compiled step, gains, commands, air.

        tiered: if the step is not compiled yet, fly on a quick -O0 build while the -O1
        library is built in the background for the next runs (twinlift.compiled; a
        campaign passes False: its many flights want the faster code at once).

        On a cold cache the trim is done while the compiler works on the control law (the
        step's largest part), so its time is hidden; a trim that fails then ends the
        compile (nothing is installed) and raises TrimError as before."""
        t0 = time.perf_counter()
        c = self.config
        m = c.mission
        done = []
        structure = self.structure
        ctl = structure.controller
        _ground_law_check(self, ctl)
        if structure.plant.ground:  # a contact the integrator cannot hold would fly silently wrong
            try:
                contact.check_step(self.parameters, system.aero_tables(self.aero)[3], m.time_step_s, m.integrator)
            except ConfigError as exc:
                raise ConfigError(f"{self.source}: {exc}") from None
        stepper = simulate.Stepper(structure, jit=jit, tiered=tiered,
                                   meanwhile=lambda: done.append(self.trim()))  # while the step compiles
        tr, trim_seconds = done[0], stepper.meanwhile_seconds
        y_trim = np.array(equations.fn("outputs")(tr.x[:signals.NX1])).ravel()
        if structure.plant.ground:  # the law's vertical output on the ground (control.ground_phases)
            from ..control import ground_phases
            y_trim = np.array(ground_phases.outputs_function()(
                tr.x[:signals.NX1], mb_params.vector(self.controller_parameters, c.system.cables))).ravel()
        a = self.aero
        setup = Setup(mission=self, structure=structure, trim=tr, stepper=stepper, gains=named_gains(c),
                      plant_parameters=mb_params.vector(self.parameters, c.system.cables),
                      controller_parameters=mb_params.vector(self.controller_parameters, c.system.cables),
                      plant_aero=a, controller_aero=a, rho=self.rho,
                      control_vector=self.control_vector(tr) if ctl is None else self._law_vector(ctl, tr),
                      dt=m.time_step_s, segments=self.segments(), n_steps=m.n_steps(), y_trim=y_trim,
                      limits=self.limits, trim_seconds=trim_seconds, prepare_seconds=time.perf_counter() - t0)
        setup.commands = setup.command_generator()
        if getattr(self.controller, "kind", None) == "python":  # flown sample by sample (control.python_law)
            setup.python_law = self.controller
        from ..control.sensors import Sensors
        setup.sensors = Sensors.of(c)
        setup.timing = self.timing()
        if m.events:
            from .events import Schedule
            setup.events = Schedule(m.events, m.time_step_s)
        setup.air = air_data.provider(setup)
        setup.warnings = preflight_warnings(setup)
        for w in setup.warnings:
            notices.notice(f"twinlift: warning: {self.source}: {w}")
        return setup

    def _law_vector(self, ctl, tr) -> np.ndarray:
        """The control vector of a law other than the paper's (interface.Controller.vector),
        an LQR designed about the trim first (twinlift.control.lqr)."""
        if ctl.kind == "lqr":
            from ..control import lqr
            ctl = lqr.designed(ctl, self, tr)
        return ctl.vector(self.control_vector(tr), tr.x, self.config.mission.time_step_s)

    def run(self, progress=False, stop=None, sinks=(), path: str = "fused", setup: "Setup | None" = None,
            controller=None):
        """Trim, compile (cached) and fly the mission; returns a :class:`twinlift.Run`.

        progress: False, True (a bar on stderr) or a callable progress(t, t_end); stop: a
        callable returning a reason string to stop between chunks (interrupts); sinks:
        objects with write(rows) that receive the series as it is flown (e.g. a CSV
        writer). A run that stops early returns a Run with complete False and its failure
        (Run.raise_for_failure() raises it); the trim's failure raises TrimError.
        controller: fly this law instead of the mission's (as :meth:`with_controller`)."""
        from .run import Run
        sinks = check_arguments(path, sinks, "Mission.run")     # before the trim
        if controller is not None:
            if setup is not None:
                raise ConfigError("Mission.run: give a controller or a prepared setup, not both")
            return self.with_controller(controller).run(progress, stop, sinks, path)
        t0 = time.perf_counter()
        setup = self.prepare() if setup is None else setup
        if setup.stepper is None:
            raise ConfigError("Mission.run: setup: this Setup has no compiled step (it was unpickled: the compiled "
                              "step is not pickled); prepare it again with Mission.prepare() (a cache hit, no compile)")
        if progress is True:
            from ..io.progress import ProgressBar
            progress = ProgressBar()
        flight = fly(setup, sinks=sinks, path=path, progress=progress or None, stop_flag=stop)
        return Run(self, setup, flight, wall_seconds=time.perf_counter() - t0)


@dataclass
class Setup:
    """What a flight needs, in internal units (built by Mission.prepare).

    The step's run constants are fields under their names in the step
    (twinlift.flight.simulate.RUN_CONSTANTS): :meth:`constants` packs them by name."""

    mission: Mission
    structure: Structure          # every choice that changes the equations (Mission.structure)
    trim: twin_trim.TwinTrim      # the initial condition
    stepper: simulate.Stepper     # the compiled step of `structure`
    gains: dict                   # the outer loop's gains by name (control.gains.named_gains)
    # ---- the step's run constants (simulate.RUN_CONSTANTS), by name
    plant_parameters: np.ndarray       # the plant's multibody parameters (signals.PARAMS order; ft, slug, s)
    controller_parameters: np.ndarray  # those the controller's model assumes (same order)
    plant_aero: np.ndarray             # the plant's aerodynamic data (model.system.AERO)
    controller_aero: np.ndarray        # the controller model's aerodynamic data (AERO)
    rho: float                         # air density, slug/ft^3
    control_vector: np.ndarray         # the control law's parameters (signals.CTRL: gains, limits, SAS)
    dt: float                          # time step, s
    # ----
    segments: list                # the commanded moves (control.commands.Segment)
    n_steps: int
    y_trim: np.ndarray            # the outputs of Eq. 50 at the trim (ft, rad)
    limits: tuple                 # blade-angle limits (lo, hi), rad, per helicopter
    trim_seconds: float = 0.0
    prepare_seconds: float = 0.0
    air: object = None            # air.points.Provider: the air each body meets
    sensors: object = None        # control.sensors.Sensors: the measurement errors (None: the true state)
    timing: object = None         # control.timing.Timing: the delay lines' per-step inputs (None: no lines)
    events: object = None         # flight.events.Schedule: the events' per-step input (None: no events)
    #: control.python_law.PythonController: a kind python law, called at its samples (None: compiled)
    python_law: object = None
    commands: object = None       # control.commands.Commands
    warnings: list = field(default_factory=list)

    def __getstate__(self) -> dict:
        """For pickling (a Run sent between processes, kept with pickle or joblib): everything
        but the compiled step, a CasADi external that cannot be pickled; an unpickled Setup
        has stepper None and Mission.run refuses it in one line (Mission.prepare builds the
        step again from the compile cache)."""
        state = dict(self.__dict__)
        state["stepper"] = None
        return state

    def command_generator(self):
        """A fresh command generator (its heading filter starts at the trim)."""
        return commands.Commands(self.segments, self.y_trim, self.trim.velocity, self.cfg.mission.heading, self.dt,
                                 table=self.mission.command_table)

    @property
    def cfg(self) -> config.MissionFile:
        return self.mission.config

    def parameter(self, name: str) -> float:
        """One of the plant's multibody parameters, by name (from plant_parameters)."""
        return float(self.plant_parameters[signals.PARAMS.index(name)])

    def constants(self) -> np.ndarray:
        """The step's run constants packed by name (simulate.RUN_CONSTANTS) from the fields
        of the same names."""
        layout = simulate.run_constants(self.structure)
        return layout.pack(**{n: getattr(self, n) for n in layout.block_names})


_FROM_FILE = object()


def formation_headings(cfg, source: str = "<mission>"):
    """(psi_bar, psi_heli) of the trim, rad: trim.bar_heading_deg and the paper's helicopter
    headings (None: 0, or the track when flying), or, with trim.formation_heading_deg H, the
    whole Eq. 59 formation turned by H (psi_bar = bar_heading_deg + H, the helicopters at H);
    H "into_wind" is atmosphere.wind.from_deg (the helicopters' noses into the mean wind)."""
    t = cfg.trim
    H = t.formation_heading_deg
    if H is None:
        return t.bar_heading_deg * DEG, None
    if H == "into_wind":
        w = cfg.atmosphere.wind
        if w.speed_kt <= 0.0:
            raise ConfigError(f"{source}: trim.formation_heading_deg: expected a mean wind for into_wind "
                              "(atmosphere.wind.speed_kt > 0), got none; give a heading in degrees")
        H = w.from_deg
    return (t.bar_heading_deg + H) * DEG, (H * DEG, H * DEG)


def _resolve_controller(controller, mission):
    """None (the paper's) or an interface.Controller from what with_controller was given."""
    from ..control import interface
    if controller is None or controller == "paper":
        return None
    if controller == "lqr":
        from ..control import lqr
        return lqr.controller()
    if controller == "robust":
        from ..control import robust
        return robust.controller()
    from ..control.python_law import PythonController
    if isinstance(controller, (interface.Controller, PythonController)):
        return controller
    raise ConfigError(f"{mission.source}: with_controller: expected a twinlift.control.interface.Controller, "
                      f"a twinlift.control.PythonController, 'lqr', 'robust' or 'paper', got {controller!r}")


def _compiled_law(controller):
    """The law compiled into the step: the controller itself, or for kind python the law
    that holds its controls (control.python_law.held_controller)."""
    return getattr(controller, "compiled", controller)


def _ground_law_check(mission, ctl) -> None:
    """trim.load_on_ground needs a law with ground phases (docs/controllers.md): the paper's
    (control.ground_phases) or one that reads the phase signal c.carried (kind robust does);
    not lqr (one design about an airborne trim). One line naming the key, else nothing."""
    if not mission.config.trim.load_on_ground or ctl is None:
        return
    if ctl.kind == "lqr":
        raise ConfigError(f"{mission.source}: trim.load_on_ground: expected a law with ground phases (paper, "
                          "robust or custom), got lqr (designed about one airborne trim with the load hanging on "
                          "taut cables: it has no ground phases, docs/controllers.md)")
    if ctl.kind == "python":
        raise ConfigError(f"{mission.source}: trim.load_on_ground: expected a law with ground phases (paper, "
                          "robust or custom), got python (its function is not given the bridle's carried fraction: "
                          "it has no ground phases, docs/controllers.md)")
    if not ctl.reads_carried:
        raise ConfigError(f"{mission.source}: trim.load_on_ground: the law {ctl.origin} does not read c.carried "
                          "(the bridle's carried fraction, the ground phases' signal): expected a law with ground "
                          "phases (docs/controllers.md, \"The ground phases\")")


def _file_controller(mission):
    """The controller of mission.controller (None for kind paper)."""
    from pathlib import Path
    from ..control import interface
    c = mission.config.mission.controller
    try:
        if c.kind == "paper":
            return None
        if c.kind == "lqr":
            from ..control import lqr
            return lqr.controller(c.parameters)
        if c.kind == "robust":
            from ..control import robust
            return robust.controller(c.parameters)
        base = Path(mission.source).parent if not mission.source.startswith("<") else Path.cwd()
        law, path = interface.load_law(c.law, base)
        if c.kind == "python":
            from ..control.python_law import PythonController
            return PythonController(law, parameters=c.parameters, origin=c.law)
        return interface.Controller(law, kind="custom", parameters=c.parameters, origin=c.law,
                                    source=path.read_bytes() if path.is_file() else None)
    except ConfigError as exc:
        if not str(exc).startswith(mission.source):
            raise ConfigError(f"{mission.source}: {exc}") from None
        raise


def preflight_warnings(setup) -> list[str]:
    """What the trim says before the flight: controls close to their limits (below
    mission.failure.min_trim_margin_deg), rotor power above the UH-60A's ratings and, with
    system.engines, above the power the engines have there (twinlift.model.drivetrain): the
    rotor will droop from the start; and what the air's provider notes (a turbulence field on
    a coarsened grid)."""
    from ..aero import ratings
    out = []
    lo, hi = setup.limits
    bound = setup.cfg.mission.failure.min_trim_margin_deg
    u = setup.trim.u
    for i in range(2):
        for k, name in enumerate(signals.CONTROL_NAMES):
            v = u[4 * i + k]
            margin = min(v - lo[k], hi[k] - v) / DEG
            if margin < bound:
                side = "upper" if hi[k] - v < v - lo[k] else "lower"
                lim = (hi[k] if side == "upper" else lo[k]) / DEG
                out.append(f"the trim's {name}_{i + 1} = {v / DEG:.2f} deg is {margin:.2f} deg "
                           f"{'below' if side == 'upper' else 'above'} its {side} limit {lim:g} deg "
                           f"(mission.failure.min_trim_margin_deg = {bound:g}): a manoeuvre may saturate it")
    P_heli = system.aero_tables(setup.plant_aero)[0]
    for i in range(2):
        z = setup.trim.z[system.NZ * i:system.NZ * (i + 1)]
        x = setup.trim.x
        R = [np.array(m) for m in system.body_rotations(x[:signals.NX1])]
        vb = R[i].T @ x[signals.body_velocity(i + 1)]
        air = setup.trim.air
        wind = [R[i].T @ air[signals.air_point(f"{p}_{i + 1}")] for p in signals.HELI_AIR_POINTS]
        _, _, p_mr, p_tr = uh60.wrench_and_power(vb, x[signals.body_rates(i + 1)], u[4 * i:4 * i + 4], z, P_heli,
                                                 setup.rho, wind)
        hp = (float(p_mr) + float(p_tr)) / 550.0
        r = ratings.check_power(hp)
        if r:
            out.append(f"helicopter {i + 1} needs {hp:,.0f} hp at the trim: {r}")
        if setup.structure.plant.drive:
            from ..model import drivetrain
            P = {k: float(v) for k, v in P_heli.items()}
            need = hp + P["drive_accessory_hp"]
            avail = float(drivetrain.power_available(P, setup.rho))
            if need > avail:
                out.append(f"helicopter {i + 1} needs {need:,.0f} hp at the trim (rotors {hp:,.0f} hp, accessories "
                           f"{P['drive_accessory_hp']:g} hp) with {avail:,.0f} hp available (system.engines: "
                           f"{setup.structure.plant.engines}, at rho = {setup.rho:.6g} slug/ft^3): its rotor "
                           "speed will droop from the start")
    return out + list(getattr(setup.air, "warnings", ()))
