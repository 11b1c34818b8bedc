"""Names and layouts of every signal twinlift passes around, defined once.

Where the derivation defines a name (the state x1, x2 of Eqs. 34-35, the outputs of Eq. 50,
the wrench and the multibody parameters), it is read from ``generated/manifest.json``,
which ``make generate`` writes from ``modeling/``; everything else is defined here. Other
modules import these names and slices instead of retyping lists or indices.

A :class:`Layout` is an ordered set of named blocks packed into one vector (the compiled
functions' inputs and outputs): ``L.size``, ``L.block_names``, ``L.slice(name)``, ``L.pack(**blocks)``,
``L.unpack(vector)`` and ``L.split(matrix)`` (rows of a per-step output matrix).

Units inside are the paper's: ft, slug, s, lb, rad (z down).
"""

from __future__ import annotations

import json
from importlib import resources

import numpy as np


def _manifest_names() -> dict:
    """The name lists of generated/manifest.json (read without checking the files'
    hashes; twinlift.artifacts checks them before any generated function is used)."""
    from .errors import InstallationError
    try:
        path = resources.files("twinlift.generated").joinpath("manifest.json")
        data = json.loads(path.read_text())
        return {k: tuple(data[k]) for k in ("x1_names", "x2_names", "output_names", "param_names", "w_names")}
    except (OSError, ModuleNotFoundError) as exc:
        raise InstallationError(f"generated/manifest.json cannot be read ({type(exc).__name__}): "
                                "run `make generate` (or reinstall twinlift)") from None
    except (ValueError, KeyError, TypeError) as exc:
        raise InstallationError(f"generated/manifest.json is not a twinlift manifest ({exc}): "
                                "run `make generate`") from None


_M = _manifest_names()


class Layout:
    """Named blocks of a vector, in order. blocks: ((name, size) or (name, names), ...)."""

    def __init__(self, blocks):
        self.blocks = []
        self.names = []          # the name of every entry, when the blocks name them
        start = 0
        self._slices = {}
        for name, spec in blocks:
            if isinstance(spec, int):
                size, entry_names = spec, [f"{name}[{i}]" for i in range(spec)]
            else:
                entry_names = list(spec)
                size = len(entry_names)
            self.blocks.append((name, size))
            self._slices[name] = slice(start, start + size)
            self.names += entry_names
            start += size
        self.size = start

    def __len__(self) -> int:
        return self.size

    def slice(self, name: str) -> slice:
        return self._slices[name]

    @property
    def block_names(self) -> tuple:
        """The blocks' names, in order."""
        return tuple(n for n, _ in self.blocks)

    def block_size(self, name: str) -> int:
        s = self._slices[name]
        return s.stop - s.start

    def pack(self, **parts) -> np.ndarray:
        """One vector from every block (each given as an array of the block's size)."""
        missing = [n for n, _ in self.blocks if n not in parts]
        extra = [n for n in parts if n not in self._slices]
        if missing or extra:
            raise ValueError(f"blocks missing: {missing}, unknown: {extra}")
        out = np.empty(self.size)
        for name, size in self.blocks:
            v = np.asarray(parts[name], float).ravel()
            if v.size != size:
                raise ValueError(f"{name} must have {size} entries, got {v.size}")
            out[self._slices[name]] = v
        return out

    def unpack(self, vec) -> dict:
        """{block: vector (or CasADi slice)} of one packed vector."""
        return {name: vec[self._slices[name]] for name, _ in self.blocks}

    def split(self, rows) -> dict:
        """{block: rows} of a matrix whose rows follow this layout (one column per step)."""
        return {name: rows[self._slices[name]] for name, _ in self.blocks}


def index(names, *which) -> list[int]:
    """Positions of `which` in `names`."""
    names = list(names)
    return [names.index(w) for w in which]


# ---------------------------------------------------------------- the multibody model
#: x1 (Eq. 34): positions (ft, z down) and Euler angles (rad) of bodies 1-4
X1 = _M["x1_names"]
#: x2 (Eq. 35): inertial velocities (ft/s) and body rates (rad/s)
X2 = _M["x2_names"]
STATE = X1 + X2
NX1, NX = len(X1), len(STATE)
#: the external wrench of the multibody model: per body, force (inertial, lb) then moment (body, ft lb)
WRENCH = _M["w_names"]
#: multibody parameters (m1 ... g), in the order of the generated functions' parameter vector
PARAMS = _M["param_names"]
#: the parameters only elastic cables use
ELASTIC_ONLY = ("k1", "k2", "k3", "k4", "c1", "c2", "c3", "c4")
BODIES = ("helicopter 1", "helicopter 2", "spreader bar", "load")

ATTITUDES = tuple(index(STATE, "phi1", "theta1", "phi2", "theta2"))  # helicopter roll, pitch
ATTITUDE_NAMES = ("roll phi1 of helicopter 1", "pitch theta1 of helicopter 1",
                  "roll phi2 of helicopter 2", "pitch theta2 of helicopter 2")
HELI_VELOCITY = (slice(NX1 + 0, NX1 + 3), slice(NX1 + 6, NX1 + 9))  # xd, yd, zd of 1 and 2


def body_position(n: int) -> slice:
    """x_n, y_n, z_n of body n = 1..4 in the state."""
    return slice(6 * (n - 1), 6 * (n - 1) + 3)


def body_angles(n: int) -> slice:
    return slice(6 * (n - 1) + 3, 6 * n)


def body_velocity(n: int) -> slice:
    return slice(NX1 + 6 * (n - 1), NX1 + 6 * (n - 1) + 3)


def body_rates(n: int) -> slice:
    return slice(NX1 + 6 * (n - 1) + 3, NX1 + 6 * n)


# ---------------------------------------------------------------- controls (Eq. 36)
CONTROL_NAMES = ("theta0", "A1s", "B1s", "theta0TR")     # per helicopter, rad inside
CONTROLS = tuple(f"{c}_{i}" for i in (1, 2) for c in CONTROL_NAMES)
NU = len(CONTROLS)
STICK_NAMES = ("delta_c", "delta_e", "delta_a", "delta_p")  # cockpit, in (Eq. 45)

# ---------------------------------------------------------------- outputs (Eq. 50)
OUTPUTS = _M["output_names"]
NY = len(OUTPUTS)
HEADINGS = tuple(index(OUTPUTS, "psi1", "psi2"))
#: outputs 7 and 8 of Eq. 50: the load's offset from the helicopters' mid-point
LOAD_OFFSETS = tuple(index(OUTPUTS, "x4_minus_xbar", "y4_minus_ybar"))
OUTPUT_ANGLES = tuple(index(OUTPUTS, "phi1", "theta1", "psi1", "phi2", "theta2", "psi2"))

#: command channels of a mission (segments): xbar, ybar (ft), the load height (ft, up)
CHANNELS = ("xbar", "ybar", "height")
CHANNEL_OUTPUT = {"xbar": OUTPUTS.index("xbar"), "ybar": OUTPUTS.index("ybar"), "height": OUTPUTS.index("z4")}

# ---------------------------------------------------------------- rotor state and flapping
#: the flapping of Eq. 40 per helicopter (rad)
FLAPPING_NAMES = ("a0", "a1", "b1", "a1TR", "b1TR")
FLAPPING = tuple(f"{a}_{i}" for i in (1, 2) for a in FLAPPING_NAMES)

# ---------------------------------------------------------------- air velocity inputs
#: the points where each body meets the air: per helicopter the main-rotor hub (mr), the
#: tail-rotor hub (tr), the fuselage reference point (fus), the stabilator (hs) and the fin
#: (vf), then the bar and the load c.g.s
HELI_AIR_POINTS = ("mr", "tr", "fus", "hs", "vf")
AIR_POINTS = tuple(f"{p}_{i}" for i in (1, 2) for p in HELI_AIR_POINTS) + ("bar", "load")
NAIR = 3 * len(AIR_POINTS)
AIR = Layout([("plant", tuple(f"{p}_{c}" for p in AIR_POINTS for c in "uvw")),
              ("controller", tuple(f"{p}_{c}_model" for p in AIR_POINTS for c in "uvw"))])


def air_point(name: str) -> slice:
    """The 3 entries (inertial air velocity, ft/s) of one point in a plant or model air vector."""
    k = AIR_POINTS.index(name)
    return slice(3 * k, 3 * k + 3)


# ---------------------------------------------------------------- the closed-loop step
#: the dynamic main rotor's states of helicopter n = 1, 2 (twinlift.aero.uh60.ROTOR_DYNAMIC_STATES:
#: induced inflow lambda0, lambda1s, lambda1c, + down, and the tip-path plane a1, b1, rad)
ROTOR_STATES = tuple(f"{r}_{n}" for n in (1, 2) for r in ("lambda0", "lambda1s", "lambda1c", "a1", "b1"))
NR = len(ROTOR_STATES)
#: the drive train's states of helicopter n = 1, 2 (twinlift.model.drivetrain, system.engines):
#: main-rotor speed (rad/s), the engine lag's output (hp), the governor's integral state (rad)
DRIVE_STATES = tuple(f"{d}_{n}" for n in (1, 2) for d in ("omega_mr", "P_lag", "gov_int"))
ND = len(DRIVE_STATES)
#: what the drive train gives per step: each main rotor's speed (rad/s), the power available (hp)
DRIVE_OUT = ("omega_mr_1", "omega_mr_2", "P_avail_1", "P_avail_2")
#: the events' per-step input (mission.events; twinlift.flight.events): engine e of
#: helicopter n's share of its rated power, engine_n_e (1 running, 0 failed), and cable k's
#: stiffness and damping factor, cable_k (1 intact, 0 broken; cable k as in
#: modeling/bodies.py: 1 heli 1 to bar, 2 heli 2 to bar, 3 and 4 bar to load)
EVENT_INPUTS = ("engine_1_1", "engine_1_2", "engine_2_1", "engine_2_2", "cable_1", "cable_2", "cable_3", "cable_4")
#: the cables that carry the load (what a release cuts)
LOAD_CABLES = (3, 4)
#: the series' columns of the events' state: engines out per helicopter (0, 1, 2), each cable intact (1) or not (0)
EVENT_COLUMNS = ("engines_out_1", "engines_out_2", "cable_intact_1", "cable_intact_2", "cable_intact_3",
                 "cable_intact_4")
#: carried state s of the closed loop: x (48), the lagged control u(t - dt) (8), the
#: outer loop's integral states (14), the dynamic rotor's states (10; carried unchanged by
#: the quasi-steady plant: structure.Plant.rotor_model), the drive train's states (6; carried
#: unchanged without engines: structure.Plant.engines)
CARRIED = Layout([("x", STATE), ("u_prev", tuple(f"{c}_prev" for c in CONTROLS)),
                  ("xi", tuple(f"xi_{y}" for y in OUTPUTS)), ("r", ROTOR_STATES), ("drive", DRIVE_STATES)])
#: per-step command input: yc, yc', yc'' (Eqs. 58, 60-62)
COMMAND = Layout([("yc", OUTPUTS), ("ycd", tuple(f"{y}_dot" for y in OUTPUTS)),
                  ("ycdd", tuple(f"{y}_ddot" for y in OUTPUTS))])
#: control-law parameters: gains (Eq. 58, Table 3), least-squares weights (Eq. 57), SAS
#: gains and authority (Eq. 44), control limits, the trim the SAS works from, the load-swing
#: damping gains (1/s; 0 in the paper's controller)
CTRL = Layout([("K_P", NY), ("K_D", NY), ("K_I", NY), ("weights", NY), ("sas_gains", 6),
               ("sas_authority", 4), ("u_min", NU), ("u_max", NU), ("sas_trim", 12), ("u_trim", NU),
               ("swing", ("swing_along", "swing_across"))])
#: per-step outputs of the step (at the start of the step, the control applied over it);
#: power: main- then tail-rotor shaft power of helicopter 1, then 2 (ft lb/s); drift: each
#: cable's length error at the end of the step before the projection (ft; inelastic cables);
#: drive: DRIVE_OUT (zeros without engines)
STEP_OUT = Layout([("u", NU), ("u_in", NU), ("u_out", NU), ("sas_delta_in", NU), ("T", 4),
                   ("flapping", FLAPPING), ("y", NY), ("ydot", NY), ("v", NY), ("fstar", NY),
                   ("load_aero_force", 3), ("length_error", 4), ("saturated", NU), ("D", NY * NU),
                   ("power", ("P_mr_1", "P_tr_1", "P_mr_2", "P_tr_2")),
                   ("drift", ("drift_1", "drift_2", "drift_3", "drift_4")), ("drive", DRIVE_OUT)])

# ---------------------------------------------------------------- the series' columns
#: the series' columns (timeseries.csv, .parquet; twinlift.io.results.columns) by group, in
#: the series' order: the words `output.columns` of a mission file may use beside single
#: column names. "drive" is there only with engines (structure.Plant.drive), "measured"
#: only with sensors (structure.Structure.sensors), "events" only with mission.events
#: (structure.Structure.events), "ground" only with system.ground (structure.Plant.ground);
#: "t" is always written.
SERIES_GROUPS = {
    "time": ("t",),
    "state": STATE,
    "tensions": ("T1", "T2", "T3", "T4"),
    "controls": CONTROLS,
    "commands": ("xbar_c", "ybar_c", "z4_c"),
    "outputs": tuple(f"y_{n}" for n in OUTPUTS),
    "output_commands": tuple(f"yc_{n}" for n in OUTPUTS),
    "flapping": FLAPPING,
    "sas": tuple(f"sas_{c}" for c in CONTROLS),
    "outer": tuple(f"out_{c}" for c in CONTROLS),
    "load_aero": ("Fx4_aero", "Fy4_aero", "Fz4_aero", "ax4_aero", "ay4_aero", "az4_aero"),
    "health": ("sigma_min_D", "rank_D", "len_err_1", "len_err_2", "len_err_3", "len_err_4", "len_drift"),
    "saturation": tuple(f"sat_{c}" for c in CONTROLS),
    "air": tuple(f"wind_{c}_{n}" for n in (1, 2, 3, 4) for c in "uvw"),
    "power": ("P_mr_1", "P_tr_1", "P_mr_2", "P_tr_2"),
    "drive": DRIVE_OUT,
    "measured": tuple(f"measured_{n}" for n in STATE),
    "events": EVENT_COLUMNS,
    "ground": ("contact_N", "load_bottom_ft", "phase"),
}
#: the groups a series has only with engines (drive), sensors (measured), events (events)
#: or the ground (system.ground: the load's contact force lb, its bottom's height ft, the phase)
SERIES_OPTIONAL = ("drive", "measured", "events", "ground")
#: every column a series can have
SERIES_COLUMNS = tuple(c for cols in SERIES_GROUPS.values() for c in cols)
