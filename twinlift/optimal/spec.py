"""The optimizer's spec file (YAML, validated like a mission file): what move, what is
minimized, under which constraints, on which grid, from which guess, with which solver
settings. Every key is optional but ``move``; examples/optimize_move.yaml shows them all.

    mission: paper_mission.yaml     # the base mission (system, trim, controller, time step);
                                    # relative to the spec file; its segments are not flown
    move: {forward_ft: 2250}        # the load's displacement from the trim (ft; up_ft: height)
    end: {position_tolerance_ft: 1, speed_tolerance_fps: 0.5, hold_s: 10}
    objective: {minimize: time}     # or time_effort_swing with the two weights
    constraints: {blade_angle_margin_deg: 0.5, max_roll_deg: 10, max_pitch_deg: 10,
                  min_tension_lb: 1000}
    grid: {intervals: 40, sample_s: 0.1}
    initial_guess: {kind: quintic, duration_s: 100}
    solver: {max_iterations: 1000, tolerance: 1.0e-8, closed_loop_iterations: 30}

Units are in the key names. Every problem raises ConfigError (exit 2) with one line naming
the file, the key and what was expected (twinlift.config.messages).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import AllowInfNan, BaseModel, ConfigDict, Field, Strict, model_validator

from ..config.messages import At, validate
from ..config.yamlio import read_yaml
from ..errors import ConfigError

Number = Annotated[float, Strict(), AllowInfNan(False)]
Int = Annotated[int, Strict()]

#: the base mission when the spec names none: the paper's (twinlift.examples)
DEFAULT_MISSION = "paper_mission.yaml"
#: at most this many jerk intervals per channel
MAX_INTERVALS = 400


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Move(_Strict):
    """The load's displacement from its trim position: forward (x, ft) and up (height, ft).
    The formation's lateral channel (ybar) is held: a lateral move would turn the
    helicopters (the paper's heading policy, Eq. 60), which the optimizer does not model."""

    forward_ft: Number = Field(0.0, ge=-100_000.0, le=100_000.0)
    up_ft: Number = Field(0.0, ge=-500.0, le=5_000.0)

    @model_validator(mode="after")
    def _some(self):
        if self.forward_ft == 0.0 and self.up_ft == 0.0:
            raise At(("forward_ft",), "expected a displacement (forward_ft or up_ft not 0), got none")
        return self

    def channels(self) -> dict:
        """{command channel: displacement (ft)} of the channels that move."""
        out = {}
        if self.forward_ft != 0.0:
            out["xbar"] = float(self.forward_ft)
        if self.up_ft != 0.0:
            out["height"] = float(self.up_ft)
        return out


class End(_Strict):
    """At rest at the target: from the move's end on and for hold_s, the load within
    position_tolerance_ft of its target (distance, ft) and slower than speed_tolerance_fps
    (its swing; ft/s). The mission written flies the hold too."""

    position_tolerance_ft: Number = Field(1.0, gt=0.0, le=1_000.0)
    speed_tolerance_fps: Number = Field(0.5, gt=0.0, le=100.0)
    hold_s: Number = Field(10.0, ge=1.0, le=600.0)


class Objective(_Strict):
    """minimize: "time" (the move's duration T) or "time_effort_swing": T plus
    effort_weight times the integral of sum (u - u_trim)^2 over both helicopters' 8 blade
    angles (deg^2 s) plus swing_weight times the integral of the load's offset from its trim
    place below the helicopters' mid-point, |(x4, y4) - (xbar, ybar) - trim offset|^2 (ft^2 s)."""

    minimize: Literal["time", "time_effort_swing"] = "time"
    effort_weight_s_per_deg2s: Number = Field(0.0, ge=0.0, le=1e6)
    swing_weight_s_per_ft2s: Number = Field(0.0, ge=0.0, le=1e6)

    @model_validator(mode="after")
    def _weights(self):
        if self.minimize == "time" and (self.effort_weight_s_per_deg2s or self.swing_weight_s_per_ft2s):
            raise At(("minimize",), "expected time_effort_swing with effort or swing weights, got time")
        return self


class Constraints(_Strict):
    """Path constraints, at every sample of the move and the hold: each blade angle at least
    blade_angle_margin_deg inside the base mission's limits (system.limits_deg; paper Table 2
    by default); each helicopter's roll within max_roll_deg and pitch within max_pitch_deg
    (deg, absolute, not from the trim); every cable tension at least min_tension_lb (taut
    cables: the paper's model). Rotor power is not constrained: twinlift has no engine model
    yet (summary.json reports the peak power against the ratings)."""

    blade_angle_margin_deg: Number = Field(0.5, ge=0.0, le=10.0)
    max_roll_deg: Number = Field(10.0, gt=0.0, le=45.0)
    max_pitch_deg: Number = Field(10.0, gt=0.0, le=45.0)
    min_tension_lb: Number = Field(1000.0, ge=0.0, le=1e6)


class Grid(_Strict):
    """intervals: the command's pieces over the move (jerk constant on each, so the commands
    are C2 piecewise cubics); sample_s: the spacing (s) at which the flight is linearized and
    the constraints are checked (at most; the move's samples are intervals x an integer).
    0.1 s: measured (docs/optimize.md): at 0.4 s the sensitivities of a fast move are off
    by a factor of up to 10, at 0.1 s within about 10 %."""

    intervals: Int = Field(40, ge=4, le=MAX_INTERVALS)
    sample_s: Number = Field(0.1, ge=0.01, le=2.0)


class InitialGuess(_Strict):
    """kind "quintic": the paper's command (Eq. 62) of duration_s (s) for each moving
    channel; "linear_model": the minimum-time move of the closed loop linearized about the
    trim (stage 1 of docs/optimize.md), from that quintic, with the attitude limits tightened
    by attitude_margin_deg (the flown loop pitches more than its linear model at speed:
    measured, the linear optimum at 10 deg flies at 13.6 deg, the one at 7 deg within 10)."""

    kind: Literal["quintic", "linear_model"] = "quintic"
    duration_s: Number = Field(100.0, ge=5.0, le=3600.0)
    attitude_margin_deg: Number = Field(3.0, ge=0.0, le=20.0)


class Solver(_Strict):
    """IPOPT's max_iterations and tolerance for each NLP; closed_loop_iterations: flights of
    the refinement at most; time_tolerance_s: it stops at a feasible flight when the duration
    changed by less, or when its trust region allows less change than that; max_wall_s: the estimated wall time above which the spec is refused
    before solving (with the estimated memory against the machine's)."""

    max_iterations: Int = Field(1000, ge=1, le=100_000)
    tolerance: Number = Field(1e-8, gt=0.0, le=1e-2)
    closed_loop_iterations: Int = Field(30, ge=0, le=1000)
    time_tolerance_s: Number = Field(0.05, gt=0.0, le=10.0)
    max_wall_s: Number = Field(3600.0, gt=0.0, le=1e6)


class OptimizeFile(_Strict):
    mission: str = Field(DEFAULT_MISSION, min_length=1, max_length=4096)
    move: Move
    end: End = Field(default_factory=End)
    objective: Objective = Field(default_factory=Objective)
    constraints: Constraints = Field(default_factory=Constraints)
    grid: Grid = Field(default_factory=Grid)
    initial_guess: InitialGuess = Field(default_factory=InitialGuess)
    solver: Solver = Field(default_factory=Solver)


TOP_KEYS = tuple(OptimizeFile.model_fields)


class Spec:
    """A validated spec with where it came from: config (OptimizeFile), source (its file
    name, for messages) and base_dir (the folder its mission path is relative to)."""

    def __init__(self, config: OptimizeFile, source: str = "<spec>", base_dir=None):
        self.config = config
        self.source = str(source)
        self.base_dir = Path(base_dir) if base_dir is not None else Path.cwd()

    @classmethod
    def from_yaml(cls, path) -> "Spec":
        data = read_yaml(path)
        return cls.from_dict(data, str(path), Path(path).parent)

    @classmethod
    def from_dict(cls, d, source: str = "<spec>", base_dir=None) -> "Spec":
        if d is None:
            d = {}
        if not isinstance(d, dict):
            raise ConfigError(f"{source}: expected a mapping at the top level ({', '.join(TOP_KEYS)}), "
                              f"got {type(d).__name__}")
        return cls(validate(OptimizeFile, d, source), source, base_dir)

    def mission_path(self) -> Path:
        """The base mission's file: relative to the spec's folder, or twinlift's examples
        when the spec names none."""
        name = self.config.mission
        if name == DEFAULT_MISSION and "mission" not in self.config.model_fields_set:
            from importlib import resources  # twinlift.examples (examples/ in the wheel)
            return Path(str(resources.files("twinlift.examples").joinpath("paper_mission.yaml")))
        p = Path(name)
        return p if p.is_absolute() else self.base_dir / p

    def to_dict(self) -> dict:
        return self.config.model_dump(mode="json")


def load(spec) -> Spec:
    """A Spec from a path, a mapping or a Spec."""
    if isinstance(spec, Spec):
        return spec
    if isinstance(spec, OptimizeFile):
        return Spec(spec)
    if isinstance(spec, dict):
        return Spec.from_dict(spec)
    return Spec.from_yaml(spec)


