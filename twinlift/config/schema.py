"""The mission file's schema: every key, its unit, its default and its check.

A mission file (YAML) has five sections; every key is optional and every default is the
paper's (examples/paper_mission.yaml shows them all):

    system:      cables, air density, physical parameters, aerodynamic data, SAS, limits
    trim:        the initial condition: Eq. 59 hover, or steady flight / steady wind
    atmosphere:  steady wind with shear, discrete gusts, Dryden turbulence (default calm)
    mission:     time step, end time, integrator, plant and controller options, gains,
                 command segments (the flight plan)
    output:      folder, result formats, figures

Units are in the key names (_s, _ft, _deg, _in, _kt, _fps, _slug_ft3). Heights are up (a
load height of 25 ft is z4 = -25 ft inside). Every check lives here (types, ranges,
names, bridle geometry, segment order, sizes); twinlift.config.messages turns the first
error into one line.

Validating a mission file loads none of the physics (no CasADi; tests/test_structure.py):
the words of the structural choices, the data tables' entry names, the model options and
the parameters' ranges come from twinlift.vocabulary, the signal names from twinlift.signals,
the defaults from the data files through twinlift.io.tables.
"""

from __future__ import annotations

import functools
import math
from typing import Annotated, Literal, Optional, Union

from pydantic import AllowInfNan, BaseModel, ConfigDict, Field, Strict, field_validator, model_validator

from .. import signals, vocabulary
from ..errors import suggest
from ..io import tables
from ..vocabulary import Cables, ControllerKind, ControllerRotor, Engines, EventKind, Integrator, PlantFlapping, RotorModel
from .messages import At
from .yamlio import show

#: a finite number (YAML int or float; not a string, not true/false, not .nan/.inf)
Number = Annotated[float, Strict(), AllowInfNan(False)]
Flag = Annotated[bool, Strict()]
Int = Annotated[int, Strict()]

MAX_STEPS = 1_000_000       # steps of one run: 3.5 h at the paper's 0.0125 s, about 1.3 GB in memory
MAX_SEGMENTS = 10_000
MAX_GUSTS = 1_000
MAX_EVENTS = 100
MAX_STRING = 4_096


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=False)


def _pair(v, what: str):
    """[a, b] of a two-number key, with the message naming what the two numbers are."""
    if isinstance(v, (list, tuple)):
        if len(v) != 2:
            raise ValueError(f"expected {what}, got {len(v)} item{'s' if len(v) != 1 else ''}")
        return v
    raise ValueError(f"expected {what}, got {show(v)}")


# ---------------------------------------------------------------- parameter tables

def check_param_values(v: dict) -> dict:
    names = signals.PARAMS
    for k, val in v.items():
        if k not in names:
            raise At((k,), f"unknown parameter{suggest(k, names)}; valid names: {', '.join(names)}")
        lo, hi, _ = vocabulary.param_rule(k)
        if not lo <= val <= hi:
            raise At((k,), f"{vocabulary.param_range_text(k)}, got {show(val)}")
    return v


def bridle(P: dict, loc: tuple):
    l3, l4, L = P["l3"], P["l4"], P["L"]
    if not l3 + l4 > L:
        raise At(loc, f"expected l3 + l4 > L (the bridle must reach across the bar), got "
                      f"l3 + l4 = {l3:g} + {l4:g} = {l3 + l4:g} ft <= L = {L:g} ft")
    if not abs(l3 - l4) < L:
        raise At(loc, f"expected |l3 - l4| < L (a bridle triangle), got |{l3:g} - {l4:g}| = "
                      f"{abs(l3 - l4):g} ft >= L = {L:g} ft")


def aero_names(which: str) -> tuple:
    """The entry names of an aerodynamic data table ("uh60", "load" or "bar"), from the file."""
    return vocabulary.entry_names(which)


def _check_names(v: dict, valid, where: str) -> dict:
    for k in v:
        if k not in valid:
            raise At((k,), f"unknown name{suggest(k, valid)}; the names are those of {where}")
    return v


# ---------------------------------------------------------------- system:

class Sas(_Strict):
    """Eq. 44 gains (defaults twinlift/data/sas.yaml) and authority per channel."""

    gains: dict[str, Number] = Field(default_factory=dict)
    authority_in: Optional[list[Number]] = None  # collective, longitudinal, lateral, pedal
    enabled: Flag = True

    @field_validator("gains")
    @classmethod
    def _gains(cls, v):
        authority = vocabulary.entry_names("sas", "authority")  # sas.yaml's sections
        names = list(vocabulary.entry_names("sas", "gains")) + list(authority)
        for k, val in v.items():
            if k not in names:
                raise At((k,), f"unknown name{suggest(k, names)}; valid names: {', '.join(names)}")
            if k in authority and val < 0:
                raise At((k,), f"expected a number >= 0 (in), got {show(val)}")
        return v

    @field_validator("authority_in")
    @classmethod
    def _auth(cls, v):
        if v is None:
            return v
        if len(v) != 4:
            raise ValueError(f"expected 4 numbers (collective, longitudinal, lateral, pedal), got {len(v)}")
        for k, a in enumerate(v):
            if a < 0:
                raise At((k,), f"expected a number >= 0 (in), got {show(a)}")
        return v


#: where a blade-angle limit may lie (deg): the rotor model has linear lift and no stall, so
#: limits beyond these ranges would let a trim or a run use angles the model cannot
#: represent (engineering choice; the paper's Table 2 limits lie well inside)
LIMIT_RANGE_DEG = {"theta0": (-10.0, 45.0), "A1s": (-30.0, 30.0), "B1s": (-30.0, 30.0),
                   "theta0TR": (-45.0, 45.0)}


@functools.lru_cache(maxsize=1)
def _uh60_limits_deg() -> dict:
    # the runtime's limits are radians (twinlift.aero.controls.control_limits: deg * pi/180);
    # these are those radians in degrees, as they were always given (29 deg is then
    # 29.000000000000004), so that a mission with the default limits flies the same radians
    lim = vocabulary.blade_limits_deg(tables.values(vocabulary.TABLES["uh60"]))
    return {n: tuple(math.degrees(math.radians(float(v))) for v in lim[n]) for n in signals.CONTROL_NAMES}


def default_limits_deg() -> dict:
    """Paper Table 2's blade-angle limits (deg), from twinlift/aero/data/uh60.yaml."""
    return dict(_uh60_limits_deg())


class Limits(_Strict):
    """Blade-angle limits, deg (defaults: paper Table 2, via uh60.yaml)."""

    theta0: tuple[Number, Number] = Field(default_factory=lambda: default_limits_deg()["theta0"])
    A1s: tuple[Number, Number] = Field(default_factory=lambda: default_limits_deg()["A1s"])
    B1s: tuple[Number, Number] = Field(default_factory=lambda: default_limits_deg()["B1s"])
    theta0TR: tuple[Number, Number] = Field(default_factory=lambda: default_limits_deg()["theta0TR"])

    @field_validator("theta0", "A1s", "B1s", "theta0TR", mode="before")
    @classmethod
    def _shape(cls, v):
        return _pair(v, "[min, max] (2 numbers, deg)")

    @field_validator("theta0", "A1s", "B1s", "theta0TR")
    @classmethod
    def _order(cls, v, info):
        lo, hi = v
        if not lo < hi:
            raise ValueError(f"expected [min, max] with min < max, got [{lo:g}, {hi:g}]")
        a, b = LIMIT_RANGE_DEG[info.field_name]
        if lo < a or hi > b:
            raise ValueError(f"expected limits within [{a:g}, {b:g}] deg (the rotor model has linear lift "
                             f"and no stall), got [{lo:g}, {hi:g}]")
        return v


class Aero(_Strict):
    uh60: dict[str, Number] = Field(default_factory=dict)
    load: dict[str, Number] = Field(default_factory=dict)
    bar: dict[str, Number] = Field(default_factory=dict)

    @field_validator("uh60", "load", "bar")
    @classmethod
    def _names(cls, v, info):
        v = _check_names(v, aero_names(info.field_name), f"twinlift/aero/data/{info.field_name}.yaml")
        if info.field_name == "uh60":
            for k in v:
                if k in vocabulary.NOT_IN_TWIN_LIFT:
                    raise At((k,), f"not used by the twin-lift model (an entry of the single-helicopter trim, "
                                   f"twinlift-trim --single): {vocabulary.NOT_IN_TWIN_LIFT[k]}")
            for k in vocabulary.model_options():
                if k in v and v[k] not in (0, 1):
                    raise At((k,), f"expected 0 or 1 (a model option: it chooses between equations; "
                                   f"twinlift/aero/data/uh60.yaml), got {show(v[k])}")
            if v.get("mr_inflow_moments", 0) == 1 and v.get("mr_inflow_gradient", 0) == 0:
                raise At(("mr_inflow_moments",), "1 needs mr_inflow_gradient: 1 (the moment forcing is part of the "
                                                 "steady Pitt-Peters inflow that mr_inflow_gradient switches on; "
                                                 "docs/uh60.md 11.7)")
        return v


class EngineSystem(_Strict):
    """system.engines: the engines and the rotor speed (twinlift.model.drivetrain; docs/engines.md).
    model: none (the paper's constant rotor speed) or t700 (each helicopter's main-rotor speed a
    state, two T700-GE-700s, governor, transmission limit; the numbers are uh60.yaml's eng_*,
    gov_* and drive_* entries, set through system.aero.uh60)."""

    model: Engines = "none"


class Ground(_Strict):
    """system.ground: a flat, level ground plane the load can rest on (twinlift.model.contact;
    docs/mission.md "Ground contact"). height_ft: its height (ft, up; the paper's load hangs at
    height 0); contact: ground.yaml's entries by name (stiffness, damping, friction, ...)."""

    height_ft: Number = Field(0.0, ge=-1000.0, le=10000.0)
    contact: dict[str, Number] = Field(default_factory=dict)

    @field_validator("contact")
    @classmethod
    def _names(cls, v):
        v = _check_names(v, [n for n in vocabulary.entry_names("ground") if n != "height"],
                         "twinlift/aero/data/ground.yaml (but height: system.ground.height_ft)")
        for k, val in v.items():
            if k != "friction" and not val > 0:
                raise At((k,), f"expected a positive number, got {show(val)}")
            if k == "friction" and not 0 <= val <= 2:
                raise At((k,), f"expected a Coulomb coefficient from 0 to 2, got {show(val)}")
        return v


class System(_Strict):
    cables: Cables = "inelastic"
    rotor_model: RotorModel = "quasi_steady"
    engines: EngineSystem = Field(default_factory=EngineSystem)
    air_density_slug_ft3: Number = 0.0023769
    parameters: dict[str, Number] = Field(default_factory=dict)
    aero: Aero = Field(default_factory=Aero)
    sas: Sas = Field(default_factory=Sas)
    limits_deg: Limits = Field(default_factory=Limits)
    #: the ground (None: none, the paper's)
    ground: Optional[Ground] = None

    @field_validator("parameters")
    @classmethod
    def _params(cls, v):
        return check_param_values(v)

    @field_validator("air_density_slug_ft3")
    @classmethod
    def _rho(cls, v):
        if not 0.0005 <= v <= 0.003:
            raise ValueError(f"expected an air density from 0.0005 (about 40,000 ft) to 0.003 slug/ft^3 "
                             f"(cold air at sea level; standard: 0.0023769), got {show(v)}")
        return v

    @model_validator(mode="after")
    def _engines(self):
        if self.engines.model != "none" and self.rotor_model == "dynamic":
            raise At(("engines", "model"), f"expected none with system.rotor_model: dynamic (the rotor-speed "
                     f"state is built for the quasi-steady rotor), got {self.engines.model}")
        return self


# ---------------------------------------------------------------- trim:

class Trim(_Strict):
    """The initial condition. In still air with airspeed_kt = 0 it is the paper's Eq. 59
    hover; with a steady wind (atmosphere.wind) or airspeed_kt > 0 it is the steady flight
    of the whole formation (twinlift.flight.trim)."""

    load_position_ft: tuple[Number, Number] = (0.0, 0.0)   # x4, y4 at t = 0
    load_height_ft: Number = Field(0.0, ge=-1000.0, le=10000.0)  # up; z4 = -height
    bar_heading_deg: Number = Field(-45.0, ge=-360.0, le=360.0)  # psi3 = psi4 (Eq. 59)
    airspeed_kt: Number = Field(0.0, ge=0.0, le=80.0)    # steady flight in still air (ground speed)
    track_deg: Number = Field(0.0, ge=-360.0, le=360.0)  # its direction, from x toward y
    #: the whole Eq. 59 formation turned by this heading (deg, from x toward y: the
    #: helicopters' headings, the bar's bar_heading_deg + it, the load's offset with it), or
    #: "into_wind": the helicopters face the mean wind (atmosphere.wind.from_deg); None: the
    #: paper's (helicopters at heading 0, or along the track when flying)
    formation_heading_deg: Union[Number, Literal["into_wind"], None] = None
    #: the load starts resting on the ground (system.ground) under the two helicopters in
    #: hover, the bridle cables c3, c4 slack by cable_slack_ft (ft; elastic cables only)
    load_on_ground: bool = False
    cable_slack_ft: Number = Field(1.0, ge=0.0, le=20.0)

    @field_validator("load_position_ft", mode="before")
    @classmethod
    def _shape(cls, v):
        return _pair(v, "[x4, y4] (2 numbers, ft)")


# ---------------------------------------------------------------- atmosphere:

class Wind(_Strict):
    """Steady wind: speed_kt (at 20 ft above the ground with shear log), from_deg where it
    comes from (from the inertial x axis toward y; 0 = a headwind for a move along +x)."""

    speed_kt: Number = Field(0.0, ge=0.0, le=60.0)
    from_deg: Number = Field(0.0, ge=-360.0, le=360.0)
    shear: Literal["none", "log"] = "none"
    z0_ft: Number = Field(2.0, gt=0.0, le=3.0)   # MIL-F-8785C roughness: 0.15 terminal phases, 2.0 other


class Gust(_Strict):
    """A MIL-F-8785C discrete gust: builds up as 1 - cos over length_ft, holds its amplitude
    (or, with hold_ft, decays again after it). start_s: when its front passes the load."""

    start_s: Number = Field(ge=0.0)
    length_ft: Number = Field(gt=0.0, le=10000.0)
    amplitude_fps: Number = Field(ge=-100.0, le=100.0)
    from_deg: Number = Field(0.0, ge=-360.0, le=360.0)
    vertical: Flag = False          # true: an updraft (amplitude up), front moving from from_deg
    hold_ft: Optional[Number] = Field(None, ge=0.0)
    front_speed_fps: Optional[Number] = Field(None, gt=0.0, le=300.0)


class Turbulence(_Strict):
    """Dryden turbulence, MIL-F-8785C low-altitude forms, reproducible from its seed.

    model dryden (the default): a frozen 3-D field that each body samples at its own
    position, convected by the mean wind at its height, with the intensities and scale
    lengths of its height (the helicopters', the bar's and the load's: twinlift.air.dryden_field,
    docs/atmosphere.md section 7); lines: the field's turning-bands lines (default 64).
    model dryden_line: the earlier model, one 1-D record frozen in the mean wind that every
    point samples along the formation's path, with the parameters of one height (the main
    rotors'), kept to reproduce earlier results (docs/atmosphere.md section 6).

    intensity sets the wind at 20 ft that the intensities scale with (light 15, moderate
    30, severe 45 kt); sigma_fps and scale_ft, if given, replace sigma_u = sigma_v = sigma_w
    and L_u = L_v = L_w (one number) or give them per component ([u, v, w]), for every body;
    reference_height_ft, if given, is the height of every body's parameters."""

    model: Literal["dryden", "dryden_line"] = "dryden"
    intensity: Literal["light", "moderate", "severe"] = "light"
    sigma_fps: Optional[list[Number]] = None
    scale_ft: Optional[list[Number]] = None
    seed: Int = Field(0, ge=0, le=2**63 - 1)
    reference_height_ft: Optional[Number] = Field(None, ge=10.0, le=1000.0)
    min_convection_fps: Number = Field(10.0, gt=0.0, le=100.0)
    lines: Optional[Int] = Field(None, ge=8, le=512)

    @model_validator(mode="after")
    def _lines_only_for_the_field(self):
        if self.lines is not None and self.model != "dryden":
            raise At(("lines",), f"expected no lines with model {self.model} (the turning-bands lines "
                                 f"belong to model dryden, the field), got {show(self.lines)}")
        return self

    @field_validator("sigma_fps", "scale_ft", mode="before")
    @classmethod
    def _one_or_three(cls, v, info):
        if v is None:
            return v
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            v = [v, v, v]
        if not isinstance(v, list) or len(v) != 3:
            raise ValueError(f"expected one number or [u, v, w] (3 numbers), got {show(v)}")
        return v

    @field_validator("sigma_fps", "scale_ft")
    @classmethod
    def _positive(cls, v, info):
        if v is None:
            return v
        top = 100.0 if info.field_name == "sigma_fps" else 20000.0
        for k, s in enumerate(v):
            if not 0 < s <= top:
                raise At((k,), f"expected a number > 0 and <= {top:g}, got {show(s)}")
        return v


class Atmosphere(_Strict):
    wind: Wind = Field(default_factory=Wind)
    gusts: list[Gust] = Field(default_factory=list, max_length=MAX_GUSTS)
    turbulence: Optional[Turbulence] = None
    #: what the controller's model knows of the air: "mean" (the steady wind with its
    #: shear, as an air-data estimate would give it) or "none" (still air)
    controller_knows: Literal["mean", "none"] = "mean"

    def calm(self) -> bool:
        return self.wind.speed_kt == 0.0 and not self.gusts and self.turbulence is None


# ---------------------------------------------------------------- mission:

class Segment(_Strict):
    """A quintic move (Eq. 62) of one channel to its target (relative to the start):
    target_ft for xbar, ybar and the load height; target_deg for the formation's heading
    (the bar's heading psi3; the helicopters keep station relative to it)."""

    channel: Literal["xbar", "ybar", "height", "heading"]
    start_s: Number = Field(ge=0)
    duration_s: Number = Field(gt=0)
    target_ft: Optional[Number] = Field(None, ge=-1e6, le=1e6)
    target_deg: Optional[Number] = Field(None, ge=-3600.0, le=3600.0)

    @model_validator(mode="after")
    def _target(self):
        if self.channel == "heading":
            if self.target_deg is None or self.target_ft is not None:
                raise At(("target_deg",), "expected target_deg (deg) for the heading channel, and no target_ft")
        elif self.target_ft is None or self.target_deg is not None:
            raise At(("target_ft",), f"expected target_ft (ft) for the {self.channel} channel, and no target_deg")
        return self

    @property
    def target(self) -> float:
        return self.target_deg if self.channel == "heading" else self.target_ft


class Waypoint(_Strict):
    """A route's waypoint: where the load goes (ft; height up), how fast (the leg's peak
    speed, kt), how long it holds there (s), and optionally the formation's heading there
    (deg, turned during the hold)."""

    x_ft: Number = Field(ge=-1e6, le=1e6)
    y_ft: Number = Field(ge=-1e6, le=1e6)
    height_ft: Number = Field(0.0, ge=-1000.0, le=10000.0)
    speed_kt: Number = Field(15.0, ge=0.5, le=60.0)      # >= 0.5 kt: a slower leg's duration overflows (issue 27)
    hold_s: Number = Field(0.0, ge=0.0, le=1e5)
    heading_deg: Optional[Number] = Field(None, ge=-3600.0, le=3600.0)


class Route(_Strict):
    """Waypoints turned into smooth commands: straight legs, each a quintic in time whose
    peak speed is the leg's speed_kt (1.875 distance / duration) unless the acceleration
    bound makes it longer (peak 5.77 distance / duration^2 <= max_accel_fps2), with zero
    velocity and acceleration at each waypoint (the formation turns there, during the
    hold). start_s: when the first leg starts (after a lift, say)."""

    start_s: Number = Field(0.0, ge=0.0)
    max_accel_fps2: Number = Field(2.0, ge=0.01, le=32.0)  # >= 0.01 ft/s^2: as speed_kt (issue 27)
    heading_turn_rate_dps: Number = Field(3.0, gt=0.0, le=30.0)
    waypoints: list[Waypoint] = Field(min_length=1, max_length=MAX_SEGMENTS)


class CommandsFile(_Strict):
    """A command history from a file (twinlift.control.command_table; docs/mission.md): a CSV
    or Parquet table, relative to the mission file, with a time column (s) and columns of the
    channels' changes from the trim, optionally with their rates. columns: {channel key: the
    file's column, or null for a column of the key's name}; channel keys xbar_ft, ybar_ft,
    height_ft (up), heading_deg (the formation's), rate keys xbar_fps and xbar_fps2 etc.
    (given in pairs; twinlift.vocabulary.COMMAND_COLUMN_KEYS). ends: the spline's end
    conditions for a channel given without rates, "rest" (zero rate at the first and last
    rows) or "not-a-knot". A channel from the file has no segments (and, for xbar, ybar and
    heading, no route); the other channels may."""

    file: str = Field(min_length=1, max_length=MAX_STRING)
    time_column: str = Field("t_s", min_length=1, max_length=MAX_STRING)
    columns: dict[str, Optional[Annotated[str, Field(min_length=1, max_length=MAX_STRING)]]] = Field(
        min_length=1, max_length=64)
    ends: Literal["rest", "not-a-knot"] = "rest"

    @field_validator("columns")
    @classmethod
    def _keys(cls, v):
        keys, rates = vocabulary.COMMAND_COLUMN_KEYS, vocabulary.COMMAND_RATE_KEYS
        channels = tuple(vocabulary.COMMAND_CHANNEL_KEYS)
        for k in v:
            if k not in keys:
                raise At((k,), f"expected a channel key ({', '.join(channels)}) or a rate key "
                               f"(xbar_fps, xbar_fps2, ...){suggest(k, keys)}, got {show(k)}")
        if not any(k in channels for k in v):
            raise ValueError(f"expected at least one channel key ({', '.join(channels)}), got only rates")
        for ch, (r1, r2) in rates.items():
            given = [r for r in (r1, r2) if r in v]
            if given and ch not in v:
                raise At((given[0],), f"expected the channel {ch} with its rate {given[0]}, got the rate alone")
            if len(given) == 1:
                other = r2 if given[0] == r1 else r1
                raise At((given[0],), f"expected both rates {r1} and {r2} of {ch} (or neither), got {given[0]} "
                                      f"without {other}")
        return v

    def mapping(self) -> dict:
        """{key: the file's column}."""
        return {k: (k if c is None else c) for k, c in self.columns.items()}

    def channels(self) -> tuple:
        """The command channels the file gives (xbar, ybar, height, heading)."""
        return tuple(vocabulary.COMMAND_CHANNEL_KEYS[k][0] for k in self.columns
                     if k in vocabulary.COMMAND_CHANNEL_KEYS)


class Heading(_Strict):
    """How the helicopters' heading commands are made (psi1_c, psi2_c of Eq. 50).

    policy "paper": Eq. 60 (along each helicopter's commanded velocity), held below 1 ft/s,
    with Table 3's K_P = 0 on the headings (only damped). policy "blended": held at the
    formation's heading when slow, along the velocity (zero sideslip) when faster than
    v_on_kt, blended smoothly in between, flying rearward instead of turning more than 90
    deg (reverse: true), the command passed through a second-order filter (omega_rad_s,
    critically damped, rate-limited) so it has no steps; with heading stiffness K_P, K_I."""

    policy: Literal["paper", "blended"] = "paper"
    v_off_kt: Number = Field(3.0, ge=0.0, le=60.0)
    v_on_kt: Number = Field(8.0, gt=0.0, le=60.0)
    reverse: Flag = True
    omega_rad_s: Number = Field(0.6, gt=0.0, le=5.0)
    rate_limit_dps: Number = Field(10.0, gt=0.0, le=90.0)
    K_P: Number = Field(2.0, ge=0.0, le=10.0)
    K_I: Number = Field(0.2, ge=0.0, le=10.0)

    @model_validator(mode="after")
    def _speeds(self):
        if not self.v_off_kt < self.v_on_kt:
            raise At(("v_on_kt",), f"expected v_on_kt > v_off_kt = {self.v_off_kt:g}, got {self.v_on_kt:g}")
        return self


class SwingDamping(_Strict):
    """Load-swing damping (off by default: the paper's controller). The load's velocity
    relative to the helicopters, d/dt (x4 - xbar, y4 - ybar), resolved along and across the
    spreader bar, is fed back against the formation's commanded acceleration (xbar'',
    ybar'') with gains along_per_s and across_per_s (1/s; default gain_per_s for both).
    While it is on, the stiffness of the load's offset, K_P of outputs 7 and 8 of Eq. 50
    (x4 - xbar, y4 - ybar; Table 3: 0.25 1/s^2), becomes offset_K_P_per_s2, unless
    mission.gains.K_P is given. Defaults 0.5 and 0.5: engineering choices from the outer
    loop linearized at the hover trim and the nonlinear runs (docs/controller.md section 8):
    the rate feedback alone cannot bring the swing's half-life below 14 s, with the offset
    stiffness doubled it falls to about 7 s; across-bar rates of 0.8 /s or more destabilize
    a 0.6 rad/s mode."""

    enabled: Flag = False
    gain_per_s: Number = Field(0.5, ge=0.0, le=5.0)
    along_per_s: Optional[Number] = Field(None, ge=0.0, le=5.0)
    across_per_s: Optional[Number] = Field(None, ge=0.0, le=5.0)
    offset_K_P_per_s2: Number = Field(0.5, ge=0.0, le=5.0)

    def gains(self) -> tuple[float, float]:
        """(along, across) in 1/s; (0, 0) when disabled."""
        if not self.enabled:
            return 0.0, 0.0
        g = self.gain_per_s
        return (g if self.along_per_s is None else self.along_per_s,
                g if self.across_per_s is None else self.across_per_s)


class Gains(_Strict):
    """Eq. 58 gains, 14 each in the order of Eq. 50 (defaults: Table 3)."""

    K_P: Optional[list[Number]] = None
    K_D: Optional[list[Number]] = None
    K_I: Optional[list[Number]] = None

    @field_validator("K_P", "K_D", "K_I")
    @classmethod
    def _len(cls, v):
        if v is not None and len(v) != signals.NY:
            raise ValueError(f"expected {signals.NY} numbers (one per output of Eq. 50), got {len(v)}")
        return v


#: a custom law's reference: ``file.py:function`` (relative to the mission file) or
#: ``package.module:function``
LAW_PATTERN = r"^(?:[^:]+\.py|[A-Za-z_][\w.]*):[A-Za-z_]\w*$"


class Controller(_Strict):
    """`mission.controller`: which law flies the mission (twinlift.control.interface).

    kind: paper (Eqs. 50-58 with mission.gains), lqr (twinlift.control.lqr, designed about
    the mission's trim), robust (twinlift.control.robust: Eqs. 56-58 with integral action on
    the load and the headings and a disturbance observer), custom (law: a user's CasADi law) or
    python (law: a user's Python function, called at rate_hz: twinlift.control.python_law). parameters: the law's own
    numbers by name (inputs of the compiled step: a change recompiles nothing); their
    names are checked against the law's when the mission is prepared."""

    kind: ControllerKind = "paper"
    law: Optional[str] = Field(None, max_length=MAX_STRING, pattern=LAW_PATTERN)
    parameters: dict[str, Number] = Field(default_factory=dict)
    #: sample and hold (twinlift.control.timing): the law's output computed at this rate
    #: (Hz; it must divide the step rate 1 / time_step_s) and held between samples; None:
    #: every step
    rate_hz: Optional[Number] = Field(None, gt=0)
    #: the computation delay (s, a whole number of time steps): the plant gets the law's
    #: output this long after it was computed; None: none
    delay_s: Optional[Number] = Field(None, ge=0, le=10.0)

    @model_validator(mode="after")
    def _law(self):
        if self.kind in ("custom", "python") and self.law is None:
            raise At(("law",), f"expected the {self.kind} law as 'file.py:function' (relative to the mission file) "
                               f"or 'package.module:function' with kind: {self.kind}, got nothing")
        if self.kind not in ("custom", "python") and self.law is not None:
            raise At(("law",), f"expected no law with kind: {self.kind} (a law is kind custom's or python's), "
                               f"got {self.law!r}")
        if self.kind == "paper" and self.parameters:
            raise At(("parameters",), "expected no parameters with kind: paper (its gains are mission.gains), "
                                      f"got {', '.join(self.parameters)}")
        return self


class SensorNoise(_Strict):
    """Standard deviations of the measurement's white noise per group of state entries
    (every body's x, y, z; xd, yd, zd; phi, theta, psi; p, q, r)."""

    position_ft: Number = Field(0.0, ge=0.0, le=1000.0)
    velocity_fps: Number = Field(0.0, ge=0.0, le=1000.0)
    attitude_deg: Number = Field(0.0, ge=0.0, le=90.0)
    rate_dps: Number = Field(0.0, ge=0.0, le=1000.0)


class SensorBias(_Strict):
    """A constant error added to every entry of each group (same units as SensorNoise)."""

    position_ft: Number = Field(0.0, ge=-1000.0, le=1000.0)
    velocity_fps: Number = Field(0.0, ge=-1000.0, le=1000.0)
    attitude_deg: Number = Field(0.0, ge=-90.0, le=90.0)
    rate_dps: Number = Field(0.0, ge=-1000.0, le=1000.0)


class Sensors(_Strict):
    """`mission.sensors`: what the controller measures (twinlift.control.sensors): the true
    state plus bias plus white noise, reproducible by seed."""

    seed: int = Field(0, ge=0, le=2 ** 63 - 1)
    noise: SensorNoise = Field(default_factory=SensorNoise)
    bias: SensorBias = Field(default_factory=SensorBias)
    #: the measurement's delay (s, a whole number of time steps, twinlift.control.timing):
    #: the law sees the state of this long ago plus the error of its own step
    delay_s: Number = Field(0.0, ge=0, le=10.0)


class Failure(_Strict):
    """Bounds of the run-time checks (a run stops with exit status 4 past them)."""

    max_length_error_ft: Number = Field(1e-4, gt=0)
    max_saturation_s: Number = Field(5.0, gt=0)
    min_singular_value: Number = Field(1e-8, ge=0)
    max_attitude_deg: Number = Field(45.0, gt=0, le=89.0)
    max_airspeed_kt: Number = Field(80.0, gt=0)
    min_tension_lb: Number = 0.0
    #: a heading error (heading against its command when the headings are stiff, K_P > 0;
    #: the heading's drift from the trim's when they are only damped, Table 3) beyond this
    #: stops the run [heading]
    max_heading_error_deg: Number = Field(30.0, gt=0, le=360.0)
    #: a helicopter's rotor power (main + tail) beyond this stops the run [power]; None:
    #: monitored only (a warning in the summary against the UH-60A's ratings)
    max_power_hp: Optional[Number] = Field(None, gt=0)
    #: with system.engines (the rotor speed a state), a main rotor slower than this fraction
    #: of its nominal speed (uh60.yaml mr_omega) stops the run [rotor_speed]; 0.90:
    #: engineering choice (docs/engines.md: droop below 95 % is a UH-60A shortcoming, USAAEFA
    #: 83-17; the rotor data are for speeds near nominal)
    min_rotor_speed_fraction: Number = Field(0.90, gt=0, lt=1)
    #: a trim whose smallest control margin is below this gives a pre-flight warning;
    #: 2 deg: engineering choice, above the 1.56 deg of collective the paper's 25-ft lift in
    #: 6 s takes from its trim (26.53 -> 28.09 deg, twinlift's paper mission)
    min_trim_margin_deg: Number = Field(2.0, ge=0.0, le=30.0)


class Event(_Strict):
    """One of `mission.events` (twinlift.flight.events): at time_s (s from the start; it acts
    from the first time step at or after it) an engine fails (kind engine_failure: helicopter
    1 or 2, engine 1 or 2; needs system.engines.model: t700), a cable breaks (cable_break:
    cable 1 ... 4; needs system.cables: elastic) or the load is released (release: cables 3
    and 4, which carry it; elastic cables)."""

    kind: EventKind
    time_s: Number = Field(ge=0)
    helicopter: Optional[Int] = None
    engine: Optional[Int] = None
    cable: Optional[Int] = None

    @model_validator(mode="after")
    def _fields(self):
        wants = {"engine_failure": {"helicopter": (1, 2), "engine": (1, 2)}, "cable_break": {"cable": (1, 2, 3, 4)},
                 "release": {}}[self.kind]
        for key in ("helicopter", "engine", "cable"):
            v = getattr(self, key)
            if key in wants and v is None:
                raise At((key,), f"expected {' or '.join(map(str, wants[key]))} (which {key} the {self.kind} "
                                 f"is of), got nothing")
            if key in wants and v not in wants[key]:
                raise At((key,), f"expected {', '.join(map(str, wants[key][:-1]))} or {wants[key][-1]}, got {v}")
            if key not in wants and v is not None:
                raise At((key,), f"expected no {key} with kind: {self.kind}"
                                 f"{' (it cuts cables 3 and 4, the load cables)' if self.kind == 'release' else ''}"
                                 f", got {v}")
        return self

    def targets(self) -> tuple:
        """The signals.EVENT_INPUTS names this event sets to 0."""
        if self.kind == "engine_failure":
            return (f"engine_{self.helicopter}_{self.engine}",)
        return tuple(f"cable_{k}" for k in ((self.cable,) if self.kind == "cable_break" else signals.LOAD_CABLES))


class FlightPlan(_Strict):
    """The `mission:` section: how the closed loop is flown and what it is commanded."""

    end_time_s: Number = Field(112.0, gt=0)
    time_step_s: Number = Field(0.0125, gt=0, le=0.1)
    integrator: Integrator = "paper"
    plant_flapping: PlantFlapping = "lagged"
    controller_rotor: ControllerRotor = "quasi_steady"
    controller: Controller = Field(default_factory=Controller)
    sensors: Optional[Sensors] = None
    gains: Gains = Field(default_factory=Gains)
    # parameters the controller's model assumes where they differ from the plant's
    # (model-uncertainty studies; e.g. {m4: 808} for a load 10 % heavier than modelled)
    controller_model_parameters: dict[str, Number] = Field(default_factory=dict)
    segments: list[Segment] = Field(default_factory=list, max_length=MAX_SEGMENTS)
    route: Optional[Route] = None
    #: a command history from a file (control.command_table), alone or beside segments
    commands: Optional[CommandsFile] = None
    heading: Heading = Field(default_factory=Heading)
    swing_damping: SwingDamping = Field(default_factory=SwingDamping)
    failure: Failure = Field(default_factory=Failure)
    #: injected failures and the load's release (twinlift.flight.events): run-time inputs
    #: of the step, so their kinds and times recompile nothing
    events: list[Event] = Field(default_factory=list, max_length=MAX_EVENTS)

    @field_validator("controller_model_parameters")
    @classmethod
    def _cparams(cls, v):
        return check_param_values(v)

    @model_validator(mode="after")
    def _timing(self):
        from .. import timebase as timing
        dt = self.time_step_s
        checks = [(("controller", "rate_hz"), self.controller.rate_hz, timing.every_of),
                  (("controller", "delay_s"), self.controller.delay_s, timing.steps_of),
                  (("sensors", "delay_s"), None if self.sensors is None else self.sensors.delay_s, timing.steps_of)]
        for where, value, of in checks:
            if value is None:
                continue
            try:
                k = of(value, dt, f"with time_step_s = {dt:g} s")
                if of is timing.steps_of:
                    timing.line_length(k)
            except ValueError as e:
                raise At(where, str(e)) from None
        return self

    @model_validator(mode="after")
    def _times(self):
        if self.end_time_s < self.time_step_s:
            raise At(("end_time_s",), f"expected at least one time step (>= time_step_s = "
                                      f"{self.time_step_s:g} s), got {self.end_time_s:g}")
        steps = self.end_time_s / self.time_step_s
        if steps > MAX_STEPS:
            raise At(("end_time_s",), f"expected at most {MAX_STEPS:,} steps (end_time_s / time_step_s), "
                                      f"got {steps:,.0f} ({self.end_time_s:g} s at {self.time_step_s:g} s)")
        if self.route is not None and any(g.channel != "height" for g in self.segments):
            raise At(("route",), "expected either a route or xbar/ybar/heading segments, not both "
                                 "(height segments, a lift before the route, may stay)")
        if self.commands is not None:
            from_file = self.commands.channels()
            for k, s in enumerate(self.segments):
                if s.channel in from_file:
                    raise At(("segments", k), f"expected no {s.channel!r} segment: mission.commands gives that "
                                              f"channel (a channel comes from segments or from the file, not both)")
            if self.route is not None and any(ch != "height" for ch in from_file):
                raise At(("route",), "expected no route with mission.commands giving xbar, ybar or heading "
                                     "(the route makes those channels)")
        hit: dict[str, int] = {}
        for k, e in enumerate(self.events):
            if e.time_s >= self.end_time_s:
                raise At(("events", k, "time_s"), f"expected a time before mission.end_time_s = "
                                                  f"{self.end_time_s:g} s, got {e.time_s:g}")
            for name in e.targets():
                if name in hit:
                    raise At(("events", k), f"expected each engine to fail and each cable to break once, got "
                                            f"{name} again (events[{hit[name]}] has it)")
                hit[name] = k
        last: dict[str, tuple[int, Segment]] = {}
        for k, s in enumerate(self.segments):
            end = s.start_s + s.duration_s
            if end > self.end_time_s + 1e-9:
                raise At(("segments", k), f"expected to end by mission.end_time_s = {self.end_time_s:g} s, "
                                          f"got start_s + duration_s = {end:g} s")
            if s.channel in last:
                j, a = last[s.channel]
                if s.start_s < a.start_s:
                    raise At(("segments", k), f"expected the {s.channel!r} segments in time order, got "
                                              f"start_s = {s.start_s:g} s, before segments[{j}] "
                                              f"(start_s = {a.start_s:g} s)")
                if s.start_s < a.start_s + a.duration_s - 1e-9:
                    raise At(("segments", k), f"expected to start when segments[{j}] ({s.channel!r}) ends, "
                                              f"at {a.start_s + a.duration_s:g} s or later, got "
                                              f"start_s = {s.start_s:g} s (segments overlap)")
            last[s.channel] = (k, s)
        return self

    def n_steps(self) -> int:
        return int(round(self.end_time_s / self.time_step_s))


# ---------------------------------------------------------------- output:

class Output(_Strict):
    folder: str = Field("results/mission", min_length=1, max_length=MAX_STRING)
    figures: Flag = True
    figure_format: Literal["png", "pdf", "svg"] = "png"
    dpi: Int = Field(110, ge=30, le=600)
    formats: list[Literal["csv", "parquet"]] = Field(default_factory=lambda: ["csv", "parquet"],
                                                     min_length=1, max_length=2)
    #: the series' columns written (timeseries.csv, .parquet): group names of
    #: signals.SERIES_GROUPS (state, controls, tensions, air, power, ...) or column names,
    #: written in the series' order with t first; None: all of them
    columns: Optional[list[Annotated[str, Strict()]]] = Field(None, min_length=1, max_length=1000)
    #: rows written (Hz): every (1 / (rate_hz time_step_s))-th step from t = 0 and the last
    #: row; it must divide the step rate; None: every step. The run (monitor, scorecard) sees every step.
    rate_hz: Optional[Number] = Field(None, gt=0)
    #: the files' floats: float64 (full precision) or float32 (half the size, 9 digits in the CSV)
    precision: Literal["float64", "float32"] = "float64"

    @field_validator("columns")
    @classmethod
    def _columns(cls, v):
        if v is None:
            return v
        valid = tuple(signals.SERIES_GROUPS) + signals.SERIES_COLUMNS
        for k, name in enumerate(v):
            if name not in valid:
                raise At((k,), f"expected a group ({', '.join(signals.SERIES_GROUPS)}) or a column name of "
                               f"the series{suggest(name, valid)}, got {show(name)}")
        return v

    @field_validator("folder")
    @classmethod
    def _folder(cls, v):
        if "\0" in v or any(ord(c) < 32 for c in v):
            raise ValueError(f"expected a folder name without control characters, got {show(v)}")
        return v


class MissionFile(_Strict):
    system: System = Field(default_factory=System)
    trim: Trim = Field(default_factory=Trim)
    atmosphere: Atmosphere = Field(default_factory=Atmosphere)
    mission: FlightPlan = Field(default_factory=FlightPlan)
    output: Output = Field(default_factory=Output)

    @model_validator(mode="after")
    def _geometry(self):
        P = merged_parameters(self)
        bridle(P, ("system", "parameters"))
        if self.mission.controller_model_parameters:
            Pc = dict(P)
            Pc.update(self.mission.controller_model_parameters)
            bridle(Pc, ("mission", "controller_model_parameters"))
        if self.system.rotor_model == "dynamic" and self.mission.plant_flapping != "lagged":
            # the default (as paper_mission.yaml writes it) stands for "not chosen"
            raise At(("mission", "plant_flapping"),
                     f"expected the default 'lagged' with system.rotor_model: dynamic (that plant's flapping "
                     f"is a state; the key chooses the quasi-steady plant's, Eq. 41 or 39), "
                     f"got {show(self.mission.plant_flapping)}")
        if self.system.rotor_model == "dynamic":
            for k in ("mr_inflow_gradient", "mr_inflow_moments"):
                if self.system.aero.uh60.get(k, 1) == 0:
                    raise At(("system", "aero", "uh60", k),
                             f"expected 1 or no entry with system.rotor_model: dynamic (its Pitt-Peters inflow has the "
                             f"skew and the moment forcing, and its trim their steady state; docs/uh60.md 11.7), got 0")
        for k, e in enumerate(self.mission.events):
            if e.kind == "engine_failure" and self.system.engines.model == "none":
                raise At(("mission", "events", k, "kind"), "expected system.engines.model: t700 for an "
                         "engine_failure (the rotor speed a state: docs/engines.md), got system.engines.model: none")
            if e.kind != "engine_failure" and self.system.cables != "elastic":
                raise At(("mission", "events", k, "kind"), f"expected system.cables: elastic for a {e.kind} (the "
                         f"inelastic model's cables are constraints that cannot go slack or break), got "
                         f"system.cables: {self.system.cables}")
        _ground_checks(self)
        self._output()
        for k, g in enumerate(self.atmosphere.gusts):
            if g.start_s > self.mission.end_time_s:
                raise At(("atmosphere", "gusts", k, "start_s"),
                         f"expected a start within the mission (<= mission.end_time_s = "
                         f"{self.mission.end_time_s:g} s), got {g.start_s:g}")
        return self


    def _output(self):
        """output.rate_hz divides the step rate; output.columns names only what this
        mission's series has (drive: with engines; measured: with sensors; events: with events)."""
        from .. import timebase
        o, dt = self.output, self.mission.time_step_s
        if o.rate_hz is not None:
            try:
                timebase.every_of(o.rate_hz, dt, f"with mission.time_step_s = {dt:g} s")
            except ValueError as e:
                raise At(("output", "rate_hz"), str(e)) from None
        have = {"drive": self.system.engines.model != "none", "measured": self.mission.sensors is not None,
                "events": bool(self.mission.events), "ground": self.system.ground is not None}
        why = {"drive": "with system.engines (model other than none)", "measured": "with mission.sensors",
               "events": "with mission.events", "ground": "with system.ground"}
        for k, name in enumerate(o.columns or ()):
            for g in signals.SERIES_OPTIONAL:
                if (name == g or name in signals.SERIES_GROUPS[g]) and not have[g]:
                    raise At(("output", "columns", k), f"expected a column this mission's series has: "
                                                       f"{show(name)} is written only {why[g]}")


TOP_KEYS = tuple(MissionFile.model_fields)


def _ground_checks(cfg: "MissionFile") -> None:
    """trim.load_on_ground's needs (system.ground, elastic cables, a law with the ground phases:
    not lqr (a custom law's use of them is checked when it is loaded: flight.mission), still
    air at rest) and a hanging load clear of the ground."""
    t, s = cfg.trim, cfg.system
    if t.load_on_ground:
        if s.ground is None:
            raise At(("trim", "load_on_ground"), "expected system.ground (the ground the load rests on, "
                     "e.g. system: {ground: {height_ft: 0}}) with load_on_ground: true, got no system.ground")
        if s.cables != "elastic":
            raise At(("trim", "load_on_ground"), f"expected system.cables: elastic with load_on_ground: true "
                     f"(slack cables need Eq. 29's T = max(0, ...)), got system.cables: {s.cables}")
        if cfg.mission.controller.kind == "lqr":
            raise At(("trim", "load_on_ground"), "expected mission.controller.kind: paper, robust or custom with "
                     "load_on_ground: true, got lqr (designed about one airborne trim with the load hanging on taut "
                     "cables: it has no ground phases, docs/controllers.md)")
        if cfg.mission.controller.kind == "python":
            raise At(("trim", "load_on_ground"), "expected mission.controller.kind: paper, robust or custom with "
                     "load_on_ground: true, got python (its function is not given the bridle's carried fraction: "
                     "it has no ground phases, docs/controllers.md)")
        if t.airspeed_kt != 0 or cfg.atmosphere.wind.speed_kt != 0:
            raise At(("trim", "load_on_ground"), "expected still air at rest (trim.airspeed_kt: 0, no "
                     "atmosphere.wind) with load_on_ground: true (the ground trim is a hover)")
    elif t.cable_slack_ft != 1.0 and "cable_slack_ft" in t.model_fields_set:
        # (the default's value given is accepted: a resolved mission, e.g. summary.json's, names every key)
        raise At(("trim", "cable_slack_ft"), "expected trim.load_on_ground: true with cable_slack_ft (the slack "
                 "of a load resting on the ground), got load_on_ground: false")
    elif s.ground is not None:
        bottom = s.ground.contact.get("bottom", tables.values(vocabulary.TABLES["ground"])["bottom"])
        if -t.load_height_ft + bottom > -s.ground.height_ft:
            raise At(("trim", "load_height_ft"), f"expected the hanging load's bottom ({bottom:g} ft below its "
                     f"c.g.) above system.ground.height_ft = {s.ground.height_ft:g} ft, got a c.g. height of "
                     f"{t.load_height_ft:g} ft (or trim.load_on_ground: true)")


def merged_parameters(cfg: MissionFile) -> dict:
    """The multibody parameters of the plant: defaults with system.parameters applied."""
    P = tables.values(vocabulary.TABLES["parameters"])  # twinlift.model.params.defaults()
    P.update(cfg.system.parameters)
    return P
