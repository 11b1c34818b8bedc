"""Modes of a linear model about a trim, of one helicopter or of the twin-lift system: the
eigenvalues, their figures, their shapes in named coordinates, and a name.

    from twinlift import linear
    ml = linear.modes(linear.linearize(mission, "outer"))   # the twin-lift system
    ml = linear.modes(linear.linearize_helicopter())          # one UH-60A (hover)
    print(linear.table(ml))                                   # markdown
    linear.find(ml, "load pendulum (across")                  # the one mode named so

**One class for both models**, :class:`Mode`: the root, its figures (derived from the root,
defined once as properties), the shape written in named coordinates with each
coordinate's share, the groups' shares, the leading group and the name.

**Figures.** For each real root or complex pair: ``omega_n = |lambda|`` (rad/s), damping
ratio ``zeta = -Re/|lambda|``, damped period ``2 pi / Im`` (s), time constant ``tau =
-1/Re`` (s; negative: the time to grow by e), time to half amplitude ``ln 2 / -Re``
(stable) or to double amplitude ``ln 2 / Re`` (unstable).

**Coordinates.** A shape is compared entry by entry with each coordinate scaled to one
unit of its kind (:data:`UNIT_FT`, :data:`UNIT_DEG`, :data:`UNIT_INFLOW`): 1 ft or 1 ft/s
counts as 1 deg or 1 deg/s, as an inflow ratio of 0.01, as 1 deg of tip-path-plane tilt.
One helicopter's coordinates are its linear model's states (twinlift.linear.single:
u, v, w, p, q, r, phi, theta, psi, and the dynamic rotor's lambda0, lambda1s, lambda1c,
a1, b1). The twin-lift system's are 20 physical coordinates that span the 20
configuration degrees of freedom of the inelastic system (:data:`COORDINATES`, from the
position part ``dx1`` of the eigenvector through the tangent-space basis; their map from
dx1 is invertible on the tangent space, tested): the formation's translation along and
across the spreader bar (helicopter mid-point, ft) and its heave (load height z4), the
helicopters' separation along the bar (**drift-apart**), across it and in height (dx, dy,
dz of Eq. 50 resolved on the bar), the load's and the bar's horizontal offsets from the
helicopters' mid-point (the **load pendulum** along and across the bar; the bar's swing
across), the helicopter attitudes and headings, the bar's yaw and spin and the load's tilt
and yaw. The bar axis is the trim's (psi3; -45 deg in the paper's hover). Elastic cables
add the four cable stretches (ft), the dynamic rotor its states
(twinlift.signals.ROTOR_STATES).

**Groups.** One table, :data:`GROUPS`, names the groups of coordinates of both models; a
model's groups are those with a member among its coordinates, in the table's order.

**Names.** The group with the largest share of the squared scaled shape names the mode
(:attr:`Mode.group`); the kind comes from the root. One helicopter (the names of
docs/sas.md): a second group with at least :data:`SECOND_AXIS_SHARE` is added
("roll-pitch subsidence"); a pair led by surge (sway) with at least
:data:`HOVER_OSC_SHARE` of pitch (roll) is the longitudinal (lateral) hover oscillation; a
pair with zeta of at least :data:`PAIR_SUBSIDENCE_ZETA` a "subsidence pair"; the heading
psi integrates the rates and feeds nothing back, so it is left out of the shares unless
nothing else moves (the heading root, "heading (neutral)"). The twin-lift system (the names
of docs/modes.md): a second group with at least :data:`SECOND_SHARE` is added ("with
..."); the helicopter groups say whether the two helicopters move in phase or opposed (or
which one moves), the load pendulum and the translation whether they move along or across
the bar (oblique when the smaller component is at least 60 % of the larger); the kind is
oscillation (complex pair), subsidence (stable real), divergence (unstable real; an
unstable pair is an "unstable oscillation"), neutral (|lambda| below :data:`NEUTRAL`).
The system's neutral roots are one row: their common invariant subspace is what is named,
as a list of the groups it moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import signals
from ..aero.uh60 import ROTOR_DYNAMIC_STATES
from ..errors import ConfigError

#: |lambda| (1/s) below which a root of the twin-lift system is neutral
NEUTRAL = 1e-4
#: twin-lift system: share from which a second group enters the name
SECOND_SHARE = 0.15
#: twin-lift system: share (of a group's largest entry) from which the other helicopter
#: counts as moving too
BOTH_SHARE = 0.3
#: one helicopter: share from which a second group enters the name
SECOND_AXIS_SHARE = 0.25
#: one helicopter: attitude share from which a velocity-led oscillation is called a hover oscillation
HOVER_OSC_SHARE = 0.10
#: one helicopter: damping ratio from which a complex pair is called a subsidence pair
PAIR_SUBSIDENCE_ZETA = 0.95

#: one unit of each kind of coordinate when shapes are compared (engineering choice, the
#: units of helicopter eigenvector plots: a helicopter 1 deg off level accelerates at 0.56
#: ft/s^2, so 1 ft/s, 1 deg/s and 1 deg are comparable sizes; an inflow ratio of 0.01 is
#: 7 ft/s at the UH-60A's tip speed, a fifth of the hover inflow): ft or ft/s
UNIT_FT = 1.0
#: ... rad or rad/s: one degree (the twin-lift coordinates are written in degrees instead)
UNIT_DEG = math.radians(1.0)
#: ... an inflow ratio
UNIT_INFLOW = 1e-2

#: the twin-lift system's mode coordinates: name -> description (units ft, or rad shown per degree)
COORDINATES = {
    "trans_along": "helicopter mid-point along the bar (ft)",
    "trans_across": "helicopter mid-point across the bar (ft)",
    "heave": "load height z4 (ft)",
    "sep_along": "helicopter separation along the bar (ft)",
    "sep_across": "helicopter separation across the bar (ft)",
    "sep_z": "helicopter separation in height dz (ft)",
    "pend_along": "load offset from the helicopter mid-point along the bar (ft)",
    "pend_across": "load offset from the helicopter mid-point across the bar (ft)",
    "bar_across": "bar offset from the helicopter mid-point across the bar (ft)",
    "phi1": "roll of helicopter 1", "phi2": "roll of helicopter 2",
    "theta1": "pitch of helicopter 1", "theta2": "pitch of helicopter 2",
    "psi1": "heading of helicopter 1", "psi2": "heading of helicopter 2",
    "psi3": "bar yaw", "theta3": "bar spin about its axis",
    "phi4": "load roll", "theta4": "load pitch", "psi4": "load yaw",
}
ANGLES = ("phi1", "phi2", "theta1", "theta2", "psi1", "psi2", "psi3", "theta3", "phi4", "theta4", "psi4")
#: elastic cables: the four cable-length changes (ft)
STRETCH = ("stretch1", "stretch2", "stretch3", "stretch4")
#: the dynamic rotor's states of one helicopter (twinlift.aero.uh60.ROTOR_DYNAMIC_STATES; the
#: system's twinlift.signals.ROTOR_STATES are these with _1, _2): inflow and flapping
_INFLOW = tuple(n for n in ROTOR_DYNAMIC_STATES if n.startswith("lambda"))
_FLAPPING = tuple(n for n in ROTOR_DYNAMIC_STATES if not n.startswith("lambda"))

#: the groups of coordinates that name a mode: group -> its coordinates, for both models (one
#: helicopter's states; the twin-lift system's COORDINATES, STRETCH and rotor states). A model
#: has the groups with a member among its coordinates, in this order (each model's groups
#: keep the order in which they were ranked before the two tables were one: it breaks ties)
GROUPS = {
    # one helicopter: velocity, rate and attitude by axis
    "surge": ("u",),
    "sway": ("v",),
    # the twin-lift system: the suspension and the formation
    "load pendulum": ("pend_along", "pend_across"),
    "drift-apart": ("sep_along",),
    "bar yaw": ("sep_across", "psi3"),
    "relative heave": ("sep_z",),
    "bar swing across": ("bar_across",),
    "translation": ("trans_along", "trans_across"),
    # vertical motion: one helicopter's w, the system's load height
    "heave": ("w", "heave"),
    # one helicopter's rotations (the heading only when nothing else moves)
    "roll": ("p", "phi"),
    "pitch": ("q", "theta"),
    "yaw": ("r",),
    "heading": ("psi",),
    # the twin-lift system's bodies
    "helicopter roll": ("phi1", "phi2"),
    "helicopter pitch": ("theta1", "theta2"),
    "helicopter yaw": ("psi1", "psi2"),
    "bar spin": ("theta3",),
    "load tilt": ("phi4", "theta4"),
    "load yaw": ("psi4",),
    "cable stretch": STRETCH,
    # the dynamic rotor (both models)
    "rotor inflow": _INFLOW + tuple(n for n in signals.ROTOR_STATES if n.startswith(_INFLOW)),
    "rotor flapping": _FLAPPING + tuple(n for n in signals.ROTOR_STATES if n.startswith(_FLAPPING)),
}
#: the dynamic rotor's groups (the part of GROUPS the rotor states make)
ROTOR_GROUPS = {g: GROUPS[g] for g in ("rotor inflow", "rotor flapping")}
_PAIRS = {"helicopter roll": ("phi1", "phi2"), "helicopter pitch": ("theta1", "theta2"),
          "helicopter yaw": ("psi1", "psi2")}
_AXES = {"load pendulum": ("pend_along", "pend_across"), "translation": ("trans_along", "trans_across")}


def groups_of(keys) -> dict:
    """The groups (GROUPS order) of a model whose coordinates are `keys`: group -> its
    coordinates among them."""
    have = set(keys)
    return {g: tuple(k for k in ks if k in have) for g, ks in GROUPS.items() if have.intersection(ks)}


def unit(name: str) -> float:
    """One unit of a coordinate of one helicopter or a rotor state (module docstring): an
    inflow ratio of 0.01, 1 ft/s of velocity (u, v, w), else 1 deg or 1 deg/s."""
    if name.startswith(_INFLOW):
        return UNIT_INFLOW
    return UNIT_FT if name in ("u", "v", "w") else UNIT_DEG


@dataclass(frozen=True)
class Mode:
    """One real root, complex pair (the member with Im > 0) or the neutral roots of a linear
    model (one helicopter or the twin-lift system).

    eig (1/s); name; group: the group (GROUPS) with the largest share; shares {group: share
    of the squared scaled shape} over the model's groups (sums to 1); participation
    {coordinate: share} (sums to 1; one helicopter: its states, the heading left out unless
    nothing else moves; the system: its mode coordinates); coordinates {coordinate: complex
    scaled entry, the largest 1 and real}; multiplicity (a neutral row of the system: how
    many roots); shape: the eigenvector on the model's states (None for a neutral row,
    which stands for an invariant subspace). The figures are properties of eig."""

    eig: complex
    name: str
    group: str
    shares: dict
    participation: dict
    coordinates: dict = field(default_factory=dict)
    multiplicity: int = 1
    shape: np.ndarray | None = field(default=None, repr=False, compare=False)

    @property
    def omega_n(self) -> float:
        """Natural frequency |eig| (rad/s)."""
        return abs(self.eig)

    @property
    def zeta(self) -> float:
        """Damping ratio -Re/|eig| (1 for a stable real root, -1 for an unstable one; nan at 0)."""
        wn = abs(self.eig)
        return -self.eig.real / wn if wn > 1e-12 else float("nan")

    @property
    def period(self) -> float | None:
        """Damped period 2 pi / Im (s); None for a real root."""
        return 2 * math.pi / self.eig.imag if self.eig.imag > 1e-12 else None

    @property
    def tau(self) -> float:
        """Time constant -1/Re (s): negative for an unstable root (the time to grow by e); inf at Re = 0."""
        return -1.0 / self.eig.real if abs(self.eig.real) > 1e-15 else float("inf")

    @property
    def t_half(self) -> float | None:
        """Time to half amplitude ln 2 / -Re (s) of a stable root, else None."""
        return math.log(2) / -self.eig.real if self.eig.real < 0 else None

    @property
    def t_double(self) -> float | None:
        """Time to double amplitude ln 2 / Re (s) of an unstable root, else None."""
        return math.log(2) / self.eig.real if self.eig.real > 0 else None

    @property
    def stable(self) -> bool:
        return self.eig.real < 0

    @property
    def dominant(self) -> str:
        """The coordinate with the largest share ("" when there is none)."""
        return max(self.participation, key=self.participation.get) if self.participation else ""

    @property
    def subspace(self) -> bool:
        """True for a row that stands for an invariant subspace (the system's neutral roots)."""
        return self.shape is None

    def top_groups(self, k: int = 2) -> list[tuple[str, float]]:
        return sorted(self.shares.items(), key=lambda kv: -kv[1])[:k]

    def as_dict(self) -> dict:
        return {"eig_re": float(self.eig.real), "eig_im": float(self.eig.imag), "name": self.name,
                "multiplicity": self.multiplicity, "omega_n_rad_s": _num(self.omega_n), "zeta": _num(self.zeta),
                "period_s": _num(self.period), "t_half_s": _num(self.t_half), "t_double_s": _num(self.t_double),
                "shares": {k: round(float(v), 4) for k, v in self.shares.items() if v >= 0.01}}


def _num(v):
    return None if v is None or not math.isfinite(v) else float(v)


# ------------------------------------------------------------------------------ the twin-lift system

def coordinate_matrix(x0) -> np.ndarray:
    """W (20 x 24): the mode coordinates (COORDINATES order) of a configuration change dx1,
    angles in degrees, about the state x0 (its bar heading)."""
    ix = {n: i for i, n in enumerate(signals.X1)}
    psi = float(x0[ix["psi3"]])
    along = (-math.sin(psi), math.cos(psi))   # the bar's axis j3 (twinlift.model.geometry)
    across = (math.cos(psi), math.sin(psi))

    def horiz(weights, vec):
        r = np.zeros(signals.NX1)
        for body, w in weights.items():
            r[ix[f"x{body}"]] += w * vec[0]
            r[ix[f"y{body}"]] += w * vec[1]
        return r

    def one(name, w=1.0):
        r = np.zeros(signals.NX1)
        r[ix[name]] = w
        return r

    mid = {1: 0.5, 2: 0.5}
    rows = {"trans_along": horiz(mid, along), "trans_across": horiz(mid, across), "heave": one("z4"),
            "sep_along": horiz({1: 1.0, 2: -1.0}, along), "sep_across": horiz({1: 1.0, 2: -1.0}, across),
            "sep_z": one("z1") - one("z2"),
            "pend_along": horiz({1: -0.5, 2: -0.5, 4: 1.0}, along),
            "pend_across": horiz({1: -0.5, 2: -0.5, 4: 1.0}, across),
            "bar_across": horiz({1: -0.5, 2: -0.5, 3: 1.0}, across)}
    for a in ANGLES:
        rows[a] = one(a, 180.0 / math.pi)
    return np.array([rows[k] for k in COORDINATES])


#: the dynamic rotor's states as the system's mode coordinates, each per its unit
ROTOR = signals.ROTOR_STATES
ROTOR_SCALE = np.array([unit(n) for n in ROTOR])


def _extra(n: int) -> tuple:
    """The coordinates after COORDINATES in a shape of length n: the cable stretches (elastic
    cables), the rotor states (dynamic rotor), or both, in that order."""
    k = n - len(COORDINATES)
    return ((STRETCH if k in (len(STRETCH), len(STRETCH) + len(ROTOR)) else ())
            + (ROTOR if k in (len(ROTOR), len(STRETCH) + len(ROTOR)) else ()))


def _keys(n: int) -> list:
    return list(COORDINATES) + list(_extra(n))


def _group_shares(w, keys) -> dict:
    """{group: share} of the weights w (one per coordinate of keys) over the groups of keys."""
    tot = float(np.sum(w))
    ix = {k: i for i, k in enumerate(keys)}
    groups = groups_of(keys)
    if tot <= 0:
        return {g: 0.0 for g in groups}
    return {g: float(sum(w[ix[k]] for k in ks) / tot) for g, ks in groups.items()}


def _shares(c: np.ndarray) -> dict:
    return _group_shares(np.abs(c) ** 2, _keys(len(c)))


def _qualify(group: str, c: np.ndarray) -> str:
    keys = list(COORDINATES)
    if group in _AXES:
        a, b = (abs(c[keys.index(k)]) for k in _AXES[group])
        if min(a, b) >= BOTH_SHARE * max(a, b) * 2:
            return f"{group} (oblique)"
        return f"{group} ({'along' if a > b else 'across'} the bar)"
    if group not in _PAIRS:
        return group
    a, b = (c[keys.index(k)] for k in _PAIRS[group])
    big = max(abs(a), abs(b))
    if min(abs(a), abs(b)) < BOTH_SHARE * big:
        return f"{group} ({'helicopter 1' if abs(a) > abs(b) else 'helicopter 2'})"
    return f"{group} ({'in phase' if (a * np.conj(b)).real > 0 else 'opposed'})"


def name_of(eig: complex, c: np.ndarray) -> str:
    """The twin-lift system's mode name from the root and its scaled coordinates c
    (COORDINATES order, then the stretches and rotor states the model has)."""
    sh = _shares(c)
    ranked = sorted(sh, key=sh.get, reverse=True)
    head = _qualify(ranked[0], c)
    if abs(eig) < NEUTRAL:
        return f"{head} (neutral)"
    if abs(eig.imag) > 1e-9:
        kind = "oscillation" if eig.real < 0 else "unstable oscillation"
    else:
        kind = "subsidence" if eig.real < 0 else "divergence"
    name = f"{head} {kind}"
    if sh[ranked[1]] >= SECOND_SHARE:
        name += f" with {_qualify(ranked[1], c)}"
    return name


def _stretch_rows(lin):
    """Elastic cables: the four cable-length changes (ft) as extra coordinates (group
    "cable stretch"), from the constraint Jacobian (twinlift.linear.constraint_jacobian)."""
    if getattr(lin, "cables", "inelastic") != "elastic" or getattr(lin, "op", None) is None:
        return None
    from . import twin
    return twin.constraint_jacobian(lin.x0, lin.op.p)[:4, :signals.NX1]


def _is_system(model) -> bool:
    return isinstance(model, tuple) or hasattr(model, "basis")


def modes(model, state_names=None, scale=None, ignore=None, *, neutral: float = NEUTRAL) -> list[Mode]:
    """The modes of a linear model, sorted by real part, most damped first.

    model: the twin-lift system (a twinlift.linear.TwinLinearization, or the tuple (A, T,
    x0): state matrix, basis of the configuration part, trim state; the system's neutral
    roots, |lambda| < `neutral`, form one row at the end), or one helicopter (a
    twinlift.linear.HelicopterLinearization, or its state matrix A, e.g. after
    twinlift.linear.single.close_sas, with `state_names`). For one helicopter:
    state_names (default the linearization's), scale (one unit of each state, default
    unit() of each name) and ignore (states left out of the shares unless nothing else
    moves, default the heading psi)."""
    if getattr(model, "dt", 0):
        raise ConfigError("modes: a discrete model (StepLinearization) has no mode analysis here; use its "
                          "eigenvalues() or continuous(), or the continuous twinlift.linear.linearize")
    if _is_system(model):
        if state_names is not None or scale is not None or ignore is not None:
            raise ConfigError("modes: state_names, scale and ignore are for one helicopter's model; the twin-lift "
                             "system's coordinates are COORDINATES")
        return _system_modes(model, neutral)
    A = getattr(model, "A", model)
    names = tuple(getattr(model, "state_names", ()) if state_names is None else state_names)
    A = np.asarray(A, float)
    if len(names) != A.shape[0]:
        raise ConfigError(f"modes: state_names: expected {A.shape[0]} names for a {A.shape[0]} x {A.shape[1]} state matrix, "
                         f"got {len(names)}")
    scale = np.array([unit(n) for n in names]) if scale is None else np.asarray(scale, float)
    return _helicopter_modes(A, names, scale, ("psi",) if ignore is None else tuple(ignore))


def _system_modes(lin, neutral: float) -> list[Mode]:
    if isinstance(lin, tuple):
        A, T, x0 = lin
    else:
        A, T, x0 = lin.A, lin.basis.T, lin.x0
    n = T.shape[1]
    W = coordinate_matrix(x0)
    extra = None if isinstance(lin, tuple) else _stretch_rows(lin)
    if extra is not None:
        W = np.vstack([W, extra])
    names = () if isinstance(lin, tuple) else tuple(lin.state_names)
    rotor = [names.index(r) for r in ROTOR] if ROTOR[0] in names else None
    lam, V = np.linalg.eig(np.asarray(A, float))
    out, zero = [], []
    for k in range(len(lam)):
        e = complex(lam[k])
        if abs(e) < neutral:
            zero.append(k)
            continue
        if e.imag < -1e-12:
            continue
        if abs(e.imag) <= 1e-12:
            e = complex(e.real, 0.0)
        c = W @ (T @ V[:n, k])[:signals.NX1]
        if rotor is not None:
            c = np.r_[c, V[rotor, k] / ROTOR_SCALE]
        scale = np.max(np.abs(c)) if np.max(np.abs(c)) > 0 else 1.0
        c = c / scale
        # phase: the largest entry real and positive
        c = c * np.conj(c[np.argmax(np.abs(c))]) / max(abs(c[np.argmax(np.abs(c))]), 1e-300)
        keys = _keys(len(c))
        w = np.abs(c) ** 2
        sh = _group_shares(w, keys)
        out.append(Mode(e, name_of(e, c), max(sh, key=sh.get), sh, dict(zip(keys, (w / w.sum()).tolist())),
                        dict(zip(keys, c)), 1, V[:, k]))
    out.sort(key=lambda m: (m.eig.real, m.eig.imag))
    if zero:
        out.append(_neutral_row(A, T, W, n, len(zero)))
    return out


def _neutral_row(A, T, W, n, count) -> Mode:
    """The neutral roots as one row: the groups their invariant subspace moves."""
    A = np.asarray(A, float)
    scale = max(1.0, float(np.max(np.abs(A))))
    # the generalized null space (Jordan chains of length <= 3)
    M = np.linalg.matrix_power(A / scale, 3)
    _, s, Vt = np.linalg.svd(M)
    N = Vt[-count:].T
    C = W @ (T @ N[:n])[:signals.NX1]
    Q, R = np.linalg.qr(C)
    keep = np.abs(np.diag(R)) > 1e-9 * max(1.0, float(np.max(np.abs(np.diag(R)))))
    Q = Q[:, keep]
    lev = np.sum(Q ** 2, axis=1)               # leverage of each coordinate (sums to the rank)
    keys = _keys(C.shape[0])
    groups = {g: float(sum(lev[keys.index(k)] for k in ks)) for g, ks in groups_of(keys).items()}
    # by leverage rounded to 0.1 (a fully moved group has ~1.0; ties are common and their
    # order otherwise follows the BLAS), then in the groups' own order
    order = list(groups)
    moved = [g for g, v in sorted(groups.items(), key=lambda kv: (-round(kv[1], 1), order.index(kv[0])))
             if v >= 0.3]
    name = "neutral: " + ", ".join(moved) if moved else "neutral"
    tot = sum(groups.values()) or 1.0
    shares = {g: v / tot for g, v in groups.items()}
    ltot = float(lev.sum()) or 1.0
    return Mode(0j, name, max(shares, key=shares.get), shares, dict(zip(keys, (lev / ltot).tolist())),
                {}, count, None)


# ------------------------------------------------------------------------------ one helicopter

def _helicopter_name(shares: dict, eig: complex) -> tuple[str, str]:
    """(group, name) of one helicopter's mode from its groups' shares and its root (module
    docstring; the names of docs/sas.md)."""
    osc = abs(eig.imag) > 1e-9
    ranked = sorted(shares, key=shares.get, reverse=True)
    group = ranked[0]
    second = ranked[1] if len(ranked) > 1 else None
    if group == "heading" or abs(eig) < 1e-9:
        return group, f"{group} (neutral)"
    if osc and group == "surge" and shares.get("pitch", 0.0) >= HOVER_OSC_SHARE:
        return group, "longitudinal hover oscillation"
    if osc and group == "sway" and shares.get("roll", 0.0) >= HOVER_OSC_SHARE:
        return group, "lateral hover oscillation"
    label = {"surge": "surge velocity", "sway": "sway velocity"}
    head = label.get(group, group)
    if second is not None and shares[second] >= SECOND_AXIS_SHARE:
        head += "-" + label.get(second, second)
    if not osc:
        return group, f"{head} subsidence"
    if -eig.real / abs(eig) >= PAIR_SUBSIDENCE_ZETA:
        return group, f"{head} subsidence pair"
    return group, f"{head} oscillation"


def _helicopter_mode(e: complex, vec, names, scale, ignore) -> Mode:
    a = np.abs(vec) / scale
    keep = np.array([s not in ignore for s in names])
    ak = np.where(keep, a, 0.0)
    if np.sum(ak ** 2) <= 1e-20 * np.sum(a ** 2):
        ak = a  # nothing but ignored states move: the neutral heading root
    part = {s: float(v) for s, v in zip(names, ak ** 2 / np.sum(ak ** 2))}
    shares = {g: sum(part[s] for s in ks) for g, ks in groups_of(names).items()}
    group, name = _helicopter_name(shares, e)
    c = np.asarray(vec) / scale
    big = int(np.argmax(ak))
    c = c * np.conj(c[big]) / max(abs(c[big]) ** 2, 1e-300)   # the dominant entry 1
    return Mode(e, name, group, shares, part, dict(zip(names, c)), 1, np.asarray(vec))


def _helicopter_modes(A, names, scale, ignore) -> list[Mode]:
    lam, V = np.linalg.eig(A)
    out = [_helicopter_mode(complex(lam[k]), V[:, k], names, scale, ignore)
           for k in range(len(lam)) if lam[k].imag >= -1e-12]
    out.sort(key=lambda m: (m.eig.real, m.eig.imag))
    return out


# ------------------------------------------------------------------------------ mode lists

def find(mode_list, text: str) -> Mode:
    """The one mode whose name contains `text` (KeyError otherwise)."""
    hits = [m for m in mode_list if text in m.name]
    if len(hits) != 1:
        raise KeyError(f"{len(hits)} modes named like {text!r}: {[m.name for m in mode_list]}")
    return hits[0]


def find_all(mode_list, text: str) -> list:
    return [m for m in mode_list if text in m.name]


def primary_mode(mode_list, group: str) -> Mode:
    """The mode with the largest share of `group` (e.g. "roll", "heave", "load pendulum")."""
    return max(mode_list, key=lambda m: m.shares.get(group, 0.0))


def slowest_oscillation(mode_list, group: str, max_zeta: float = 1.0) -> Mode:
    """The oscillatory mode with the largest share of `group` among the lightly damped ones
    (zeta below max_zeta), for checks of a named motion."""
    osc = [m for m in mode_list if m.period is not None and m.zeta < max_zeta]
    return max(osc, key=lambda m: m.shares.get(group, 0.0))


def _fmt(v, p: int = 1) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{v:.{p}f}"


def _eigenvalue(m: Mode, digits: int) -> str:
    if m.subspace:
        return f"0 (x{m.multiplicity})"
    e = m.eig
    return f"{e.real:.{digits}f}" + (f" ± {e.imag:.{digits}f}i" if e.imag > 1e-12 else "")


#: the columns table() prints: key -> (header, the text of a Mode; the eigenvalue's digits)
COLUMNS = {
    "eigenvalue": ("eigenvalue (1/s)", _eigenvalue),
    "mode": ("mode", lambda m, d: m.name),
    "dominant": ("dominant state", lambda m, d: m.dominant),
    "zeta": ("zeta", lambda m, d: _fmt(m.zeta, 3)),
    "omega_n": ("omega_n (rad/s)", lambda m, d: _fmt(m.omega_n, 3)),
    "period": ("period (s)", lambda m, d: _fmt(m.period)),
    "tau": ("tau (s)", lambda m, d: "inf" if not math.isfinite(m.tau) else f"{m.tau:.2f}"),
    "t_half": ("t_half (s)", lambda m, d: _fmt(m.t_half)),
    "t_double": ("t_double (s)", lambda m, d: _fmt(m.t_double)),
    "shares": ("main shares", lambda m, d: ", ".join(f"{g} {s:.2f}" for g, s in m.top_groups(2) if s >= 0.05)),
}
#: the twin-lift system's table (twinlift-modes, docs/modes.md)
SYSTEM_COLUMNS = ("eigenvalue", "mode", "zeta", "omega_n", "period", "t_half", "t_double", "shares")
#: one helicopter's table (docs/sas.md), eigenvalues to 3 digits
HELICOPTER_COLUMNS = ("eigenvalue", "mode", "dominant", "zeta", "omega_n", "tau", "period")


def table(mode_list, title: str | None = None, columns=SYSTEM_COLUMNS, digits: int = 4) -> str:
    """Markdown table of a mode list: the columns (keys of COLUMNS; the system's by default,
    HELICOPTER_COLUMNS for one helicopter's table), eigenvalues to `digits` decimals."""
    bad = [c for c in columns if c not in COLUMNS]
    if bad:
        raise ConfigError(f"table: columns: expected keys of modes.COLUMNS ({', '.join(COLUMNS)}), got {bad}")
    lines = [f"**{title}**", ""] if title else []
    lines.append("| " + " | ".join(COLUMNS[c][0] for c in columns) + " |")
    lines.append("|" + "---|" * len(columns))
    for m in mode_list:
        lines.append("| " + " | ".join(COLUMNS[c][1](m, digits) for c in columns) + " |")
    return "\n".join(lines)


def to_json(mode_list) -> list:
    return [m.as_dict() for m in mode_list]


# ------------------------------------------------------------------------------ figure

LOOP_STYLE = {"bare": ("o", "tab:red", "bare airframe"), "sas": ("s", "tab:blue", "with SAS"),
              "outer": ("^", "tab:green", "with outer loop")}


def main_modes(mode_list, k: int = 2) -> list:
    """The modes worth a shape plot: the unstable ones, then the least damped oscillations
    slower than 2 rad/s (the suspension's and the formation's), at most k."""
    unstable = [m for m in mode_list if m.eig.real > 0]
    slow = sorted((m for m in mode_list if m.period is not None and m.eig.real < 0 and m.omega_n < 2.0),
                  key=lambda m: m.zeta)
    return (sorted(unstable, key=lambda m: -m.eig.real) + slow)[:k]


def plot(lins: dict, path, tables: dict | None = None, dpi: int = 110) -> None:
    """Eigenvalues of the loops in the complex plane (all, and the slow region) and the
    shapes (scaled mode coordinates, real part at the largest entry's phase) of the main
    modes of each loop (main_modes)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    tables = tables or {lp: modes(lin) for lp, lin in lins.items()}
    picks = [(lp, m) for lp in lins for m in main_modes(tables[lp])]
    nshape = len(picks)
    fig = plt.figure(figsize=(13, 4.2 + 2.3 * ((nshape + 1) // 2)))
    gs = fig.add_gridspec(1 + (nshape + 1) // 2, 2, height_ratios=[1.6] + [1.0] * ((nshape + 1) // 2))
    for j, (xlim, ylim, title) in enumerate((((None, None), (None, None), "all roots"),
                                             ((-1.0, 0.45), (-0.05, 1.5), "slow roots (Im >= 0)"))):
        ax = fig.add_subplot(gs[0, j])
        for lp, lin in lins.items():
            mk, col, lab = LOOP_STYLE.get(lp, ("x", "k", lp))
            e = lin.eigenvalues()
            e = e[np.abs(e) < 50]  # the discrete step's lag roots are not in the continuous models
            ax.plot(e.real, e.imag, mk, color=col, mfc="none", ms=6, label=f"{lab} ({lin.n_states} states)")
        ax.axvline(0, color="0.6", lw=0.8)
        ax.axhline(0, color="0.6", lw=0.8)
        if xlim[0] is not None:
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
            for k, (lp, m) in enumerate(picks):
                ax.annotate(f"({k + 1})", (m.eig.real, m.eig.imag), fontsize=8,
                            xytext=(4, 4), textcoords="offset points")
        ax.set_xlabel("Re (1/s)")
        ax.set_ylabel("Im (rad/s)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        if j == 0:
            ax.legend(fontsize=8)
    for k, (lp, m) in enumerate(picks):
        ax = fig.add_subplot(gs[1 + k // 2, k % 2])
        keys = list(m.coordinates)
        c = np.array([m.coordinates[n] for n in keys])
        ax.bar(range(len(keys)), c.real, color=LOOP_STYLE.get(lp, ("x", "k", lp))[1])
        ax.set_xticks(range(len(keys)))
        ax.set_xticklabels(keys, rotation=60, fontsize=7)
        ax.axhline(0, color="0.4", lw=0.6)
        per = f", period {m.period:.1f} s" if m.period else ""
        half = f", t_half {m.t_half:.1f} s" if m.t_half else (f", t_double {m.t_double:.1f} s" if m.t_double else "")
        ax.set_title(f"({k + 1}) {lp}: {m.name}\n{m.eig.real:.4f}{'' if not m.period else f' ± {m.eig.imag:.4f}i'}{per}{half}",
                     fontsize=8)
        ax.set_ylabel("shape (1 ft ~ 1 deg)", fontsize=7)
    fig.tight_layout()
    fig.savefig(str(path), dpi=dpi)
    plt.close(fig)
