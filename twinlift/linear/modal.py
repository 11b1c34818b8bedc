"""Modes of the twin-lift linear model: eigenvalues, their figures and an automated name.

    from twinlift import linear, modes
    lin = twin.linearize(mission, "outer")
    ml = modes.modes(lin)              # [Mode], slowest-decaying last
    print(modes.table(ml))             # markdown
    modes.find(ml, "load pendulum across")

**Figures.** For each real root or complex pair: ``omega_n = |lambda|`` (rad/s), damping
ratio ``zeta = -Re/|lambda|``, damped period ``2 pi / Im`` (s), time to half amplitude
``ln 2 / -Re`` (stable) or to double amplitude ``ln 2 / Re`` (unstable).

**Mode coordinates.** A mode is named from its shape on the configuration (the position
part ``dx1`` of the eigenvector, through the tangent-space basis), written in 20 physical
coordinates that span the 20 configuration degrees of freedom of the inelastic system
(:data:`COORDINATES`; their map from dx1 is invertible on the tangent space, tested): the
formation's translation along and across the spreader bar (helicopter mid-point, ft) and
its heave (load height z4), the helicopters' separation along the bar (**drift-apart**),
across it and in height (dx, dy, dz of Eq. 50 resolved on the bar), the load's and the
bar's horizontal offsets from the helicopters' mid-point (the **load pendulum** along and
across the bar; the bar's swing across), the helicopter attitudes and headings, the bar's
yaw and spin and the load's tilt and yaw. Entries are scaled so that 1 ft ~ 1 deg (as
twinlift.linear.single does for one helicopter). The bar axis is the trim's (psi3; -45 deg in
the paper's hover). Elastic cables add the four cable stretches (ft, group "cable stretch"),
the dynamic rotor its states (groups "rotor inflow" and "rotor flapping"; an inflow ratio of
0.01 and 1 deg of tip-path-plane tilt count as 1 ft).

**Name.** The group (:data:`GROUPS`) with the largest share of the squared scaled shape
names the mode; a second group with at least :data:`SECOND_SHARE` is added ("with ...");
the helicopter groups say whether the two helicopters move in phase or opposed (or which
one moves), the load pendulum and the translation whether they move along or across the
bar (oblique when the smaller component is at least 60 % of the larger). The kind
comes from the root: oscillation (complex pair), subsidence (stable real), divergence
(unstable real; an unstable pair is an "unstable oscillation"), neutral (|lambda| below
:data:`NEUTRAL`). Neutral roots are one row: their common invariant subspace is what is
named, as a list of the groups it moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import signals

#: |lambda| (1/s) below which a root is neutral
NEUTRAL = 1e-4
#: share from which a second group enters the name
SECOND_SHARE = 0.15
#: share (of a group's largest entry) from which the other helicopter counts as moving too
BOTH_SHARE = 0.3

#: the mode coordinates: name -> description (units ft, or rad shown per degree)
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

#: naming groups: group -> coordinates
GROUPS = {
    "load pendulum": ("pend_along", "pend_across"),
    "drift-apart": ("sep_along",),
    "bar yaw": ("sep_across", "psi3"),
    "relative heave": ("sep_z",),
    "bar swing across": ("bar_across",),
    "translation": ("trans_along", "trans_across"),
    "heave": ("heave",),
    "helicopter roll": ("phi1", "phi2"),
    "helicopter pitch": ("theta1", "theta2"),
    "helicopter yaw": ("psi1", "psi2"),
    "bar spin": ("theta3",),
    "load tilt": ("phi4", "theta4"),
    "load yaw": ("psi4",),
}
_PAIRS = {"helicopter roll": ("phi1", "phi2"), "helicopter pitch": ("theta1", "theta2"),
          "helicopter yaw": ("psi1", "psi2")}
_AXES = {"load pendulum": ("pend_along", "pend_across"), "translation": ("trans_along", "trans_across")}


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


@dataclass
class Mode:
    """One real root, complex pair (the member with Im > 0) or the neutral roots of a model.

    eig (1/s); multiplicity (neutral row: how many roots); omega_n (rad/s), zeta, period (s,
    damped; None for a real root), t_half / t_double (s; None when it does not apply);
    shares {group: share of the scaled shape}; coordinates {coordinate: complex scaled
    entry, largest 1}; name; shape (the eigenvector on the reduced states)."""

    eig: complex
    name: str
    omega_n: float
    zeta: float
    period: float | None
    t_half: float | None
    t_double: float | None
    shares: dict
    coordinates: dict
    multiplicity: int = 1
    shape: np.ndarray | None = field(default=None, repr=False)

    @property
    def stable(self) -> bool:
        return self.eig.real < 0

    def top_groups(self, k: int = 2) -> list[tuple[str, float]]:
        return sorted(self.shares.items(), key=lambda kv: -kv[1])[:k]

    def as_dict(self) -> dict:
        return {"eig_re": float(self.eig.real), "eig_im": float(self.eig.imag), "name": self.name,
                "multiplicity": self.multiplicity, "omega_n_rad_s": _num(self.omega_n), "zeta": _num(self.zeta),
                "period_s": _num(self.period), "t_half_s": _num(self.t_half), "t_double_s": _num(self.t_double),
                "shares": {k: round(float(v), 4) for k, v in self.shares.items() if v >= 0.01}}


def _num(v):
    return None if v is None or not math.isfinite(v) else float(v)


STRETCH = ("stretch1", "stretch2", "stretch3", "stretch4")
#: the dynamic rotor's states as mode coordinates (signals.ROTOR_STATES), scaled as one
#: helicopter's (twinlift.linear.single.DYNAMIC_MODE_SCALE): an inflow ratio of 0.01 and 1 deg of
#: tip-path-plane tilt count as 1 ft
ROTOR = signals.ROTOR_STATES
ROTOR_SCALE = np.array([0.01 if n.startswith("lambda") else math.radians(1.0) for n in ROTOR])
ROTOR_GROUPS = {"rotor inflow": tuple(n for n in ROTOR if n.startswith("lambda")),
                "rotor flapping": tuple(n for n in ROTOR if n.startswith(("a1", "b1")))}


def _extra(n: int) -> tuple:
    """The coordinates after COORDINATES in a shape of length n: the cable stretches (elastic
    cables), the rotor states (dynamic rotor), or both, in that order."""
    k = n - len(COORDINATES)
    return ((STRETCH if k in (len(STRETCH), len(STRETCH) + len(ROTOR)) else ())
            + (ROTOR if k in (len(ROTOR), len(STRETCH) + len(ROTOR)) else ()))


def _keys(n: int) -> list:
    return list(COORDINATES) + list(_extra(n))


def _groups(n: int) -> dict:
    extra = _extra(n)
    return {**GROUPS, **({"cable stretch": STRETCH} if STRETCH[0] in extra else {}),
            **(ROTOR_GROUPS if ROTOR[0] in extra else {})}


def _shares(c: np.ndarray) -> dict:
    w = np.abs(c) ** 2
    tot = float(w.sum())
    keys = _keys(len(c))
    groups = _groups(len(c))
    if tot <= 0:
        return {g: 0.0 for g in groups}
    return {g: float(sum(w[keys.index(k)] for k in ks) / tot) for g, ks in groups.items()}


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
    """The mode name from the root and its scaled coordinates c (COORDINATES order)."""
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


def _figures(e: complex):
    wn = abs(e)
    zeta = -e.real / wn if wn > 0 else float("nan")
    period = 2 * math.pi / e.imag if e.imag > 1e-12 else None
    t_half = math.log(2) / -e.real if e.real < 0 else None
    t_double = math.log(2) / e.real if e.real > 0 else None
    return wn, zeta, period, t_half, t_double


def _stretch_rows(lin):
    """Elastic cables: the four cable-length changes (ft) as extra coordinates (group
    "cable stretch"), from the constraint Jacobian (twinlift.linear.constraint_jacobian)."""
    if getattr(lin, "cables", "inelastic") != "elastic" or getattr(lin, "op", None) is None:
        return None
    from . import twin
    return twin.constraint_jacobian(lin.x0, lin.op.p)[:4, :signals.NX1]


def modes(lin, neutral: float = NEUTRAL) -> list:
    """The modes of a twinlift.linear.TwinLinearization (or of (A, T, x0): state matrix,
    basis of the configuration part, trim state), sorted by real part, most damped first;
    the neutral roots form one row at the end."""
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
        wn, zeta, period, th, td = _figures(e)
        out.append(Mode(e, name_of(e, c), wn, zeta, period, th, td, _shares(c),
                        dict(zip(_keys(len(c)), c)), 1, V[:, k]))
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
    groups = {g: float(sum(lev[keys.index(k)] for k in ks)) for g, ks in _groups(C.shape[0]).items()}
    # by leverage rounded to 0.1 (a fully moved group has ~1.0; ties are common and their
    # order otherwise follows the BLAS), then in the groups' own order
    order = list(groups)
    moved = [g for g, v in sorted(groups.items(), key=lambda kv: (-round(kv[1], 1), order.index(kv[0])))
             if v >= 0.3]
    name = "neutral: " + ", ".join(moved) if moved else "neutral"
    tot = sum(groups.values()) or 1.0
    return Mode(0j, name, 0.0, float("nan"), None, None, None, {g: v / tot for g, v in groups.items()},
                {}, count, None)


def find(mode_list, text: str) -> Mode:
    """The one mode whose name contains `text` (KeyError otherwise)."""
    hits = [m for m in mode_list if text in m.name]
    if len(hits) != 1:
        raise KeyError(f"{len(hits)} modes named like {text!r}: {[m.name for m in mode_list]}")
    return hits[0]


def find_all(mode_list, text: str) -> list:
    return [m for m in mode_list if text in m.name]


def slowest_oscillation(mode_list, group: str, max_zeta: float = 1.0) -> Mode:
    """The oscillatory mode with the largest share of `group` among the lightly damped ones
    (zeta below max_zeta), for checks of a named motion."""
    osc = [m for m in mode_list if m.period is not None and m.zeta < max_zeta]
    return max(osc, key=lambda m: m.shares.get(group, 0.0))


def table(mode_list, title: str | None = None) -> str:
    """Markdown table: eigenvalue, name, zeta, omega_n, period, time to half / double, shares."""
    lines = [f"**{title}**", ""] if title else []
    lines.append("| eigenvalue (1/s) | mode | zeta | omega_n (rad/s) | period (s) | t_half (s) | t_double (s) | main shares |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for m in mode_list:
        e = m.eig
        if m.multiplicity > 1 or abs(e) < NEUTRAL:
            ev = f"0 (x{m.multiplicity})"
        else:
            ev = f"{e.real:.4f}" + (f" ± {e.imag:.4f}i" if e.imag > 0 else "")
        f = lambda v, p=1: "-" if v is None or not math.isfinite(v) else f"{v:.{p}f}"  # noqa: E731
        shares = ", ".join(f"{g} {s:.2f}" for g, s in m.top_groups(2) if s >= 0.05)
        lines.append(f"| {ev} | {m.name} | {f(m.zeta, 3)} | {f(m.omega_n, 3)} | {f(m.period)} | "
                     f"{f(m.t_half)} | {f(m.t_double)} | {shares} |")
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
