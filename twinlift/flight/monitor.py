"""The run-time checks of a flight, chunk by chunk, and the failure kinds they report.

A run stops at the first offending step and keeps what it flew; the command line exits
with status 4 (RunFailure.kind, a twinlift.errors.FailureKind, in brackets; one function
of CHECKS each, tried in that order): non-finite state or control [non_finite];
cable-length residual above failure.max_length_error_ft (inelastic cables)
[length_error]; D's smallest singular value below failure.min_singular_value (rank loss)
[rank]; a cable tension at or below failure.min_tension_lb with elastic cables (the
paper's models assume taut cables; with system.ground only c1 and c2: the bridle is slack
while the load rests on the ground) [slack]; a helicopter roll or pitch beyond
failure.max_attitude_deg [attitude]; a helicopter speed beyond failure.max_airspeed_kt
[airspeed] (both outside the envelope the quasi-steady model is used in); a heading
error beyond failure.max_heading_error_deg [heading]; rotor power beyond
failure.max_power_hp [power]; with system.engines, a main rotor below
failure.min_rotor_speed_fraction of its nominal speed [rotor_speed]; controls saturated for longer than failure.max_saturation_s
[saturation]. With mission.events (twinlift.flight.events) a stop's cause names the events
that acted before it ("...; it followed engine_failure (helicopter 1, engine 1) at 40.00
s"), and a broken cable (its factor 0) is not a slack one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .. import signals
from ..aero.frames import DEG, KT
from ..errors import FailureKind


def singular_values(D_flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(smallest singular value, numerical rank) of D at each step (NaN and 0 where D is not
    finite); the rank counts singular values above sigma_max max(14, 8) eps, numpy's rule."""
    D = D_flat.T.reshape(-1, signals.NU, signals.NY).transpose(0, 2, 1)  # column-major 14 x 8 per step
    smin = np.full(D.shape[0], np.nan)
    rank = np.zeros(D.shape[0])
    ok = np.all(np.isfinite(D), axis=(1, 2))
    if ok.any():
        sv = np.linalg.svd(D[ok], compute_uv=False)
        smin[ok] = sv.min(axis=1)
        tol = sv.max(axis=1, keepdims=True) * max(signals.NY, signals.NU) * np.finfo(float).eps
        rank[ok] = np.count_nonzero(sv > tol, axis=1)
    return smin, rank


@dataclass
class Chunk:
    """What the checks of one chunk read: its times t, the state at the start of each step
    X (internal units), the step's outputs out (flight.simulate.split_outputs, with
    sigma_min), the commands yc; the mission's failure limits f; and the saturation runs
    that carry over from the chunks before (steps saturated in a row at each step, since
    when and which control first)."""

    t: np.ndarray
    X: np.ndarray
    out: dict
    yc: np.ndarray
    f: object                  # the mission file's mission.failure
    monitor: "Monitor"
    sat_runs: np.ndarray
    sat_since: list


#: the run-time checks by the kind of failure they report: fn(chunk) -> (mask over the
#: chunk's steps, why(k) -> the one-line cause at step k), or None when the check does not
#: apply to the mission. Monitor.check tries them in the order of FailureKind.
CHECKS: dict[FailureKind, Callable] = {}


def check(kind: FailureKind):
    """Register fn as the run-time check that reports `kind` (one per kind)."""
    def register(fn):
        if kind in CHECKS:
            raise ValueError(f"two run-time checks report {kind!r}")
        CHECKS[kind] = fn
        return fn
    return register


@check(FailureKind.NON_FINITE)
def _non_finite(c: Chunk):
    finite = np.isfinite(c.X[:signals.NX])
    finite_u = np.isfinite(c.out["u"])
    finite_D = np.isfinite(c.out["sigma_min"])
    bad = ~np.all(finite, axis=0) | ~np.all(finite_u, axis=0) | ~finite_D

    def why(k):
        names = [signals.STATE[i] for i in np.flatnonzero(~finite[:, k])]
        names += [signals.CONTROLS[i] for i in np.flatnonzero(~finite_u[:, k])]
        names += [] if finite_D[k] else ["D"]
        more = f" and {len(names) - 4} more" if len(names) > 4 else ""
        return f"non-finite state or control (the closed loop diverged): {', '.join(names[:4])}{more}"
    return bad, why


@check(FailureKind.LENGTH_ERROR)
def _length_error(c: Chunk):
    if c.monitor.setup.structure.plant.cables != "inelastic":
        return None
    le, f = np.abs(c.out["length_error"]), c.f
    return le.max(axis=0) > f.max_length_error_ft, lambda k: (
        f"cable-length residual {le[:, k].max():.3g} ft (cable {int(np.argmax(le[:, k])) + 1}) above "
        f"failure.max_length_error_ft = {f.max_length_error_ft:g} ft")


@check(FailureKind.RANK)
def _rank(c: Chunk):
    sv, f = c.out["sigma_min"], c.f
    return sv < f.min_singular_value, lambda k: (
        f"D lost rank: smallest singular value {sv[k]:.3g} below failure.min_singular_value = "
        f"{f.min_singular_value:g}")


@check(FailureKind.SLACK)
def _slack(c: Chunk):
    if c.monitor.setup.structure.plant.cables != "elastic":
        return None
    T, f = c.out["T"], c.f
    if "events" in c.out:  # a broken cable (mission.events) carries nothing: not a slack one
        cut = c.out["events"][[signals.EVENT_INPUTS.index(f"cable_{k}") for k in (1, 2, 3, 4)]] == 0.0
        T = np.where(cut, np.inf, T)
    if c.monitor.setup.structure.plant.ground:  # the bridle c3, c4 goes slack on the ground (system.ground)
        T = T[:2]
    return T.min(axis=0) <= f.min_tension_lb, lambda k: (
        f"cable {int(np.argmin(T[:, k])) + 1} went slack: tension {T[:, k].min():.4g} lb at or below "
        f"failure.min_tension_lb = {f.min_tension_lb:g} lb (the elastic model assumes taut cables)")


@check(FailureKind.ATTITUDE)
def _attitude(c: Chunk):
    att, f = c.X[list(signals.ATTITUDES), :] / DEG, c.f

    def why(k):
        j = int(np.argmax(np.abs(att[:, k])))
        return (f"{signals.ATTITUDE_NAMES[j]} = {_past(att[j, k], f.max_attitude_deg)} deg beyond "
                f"failure.max_attitude_deg = "
                f"{f.max_attitude_deg:g} deg (outside the model's envelope)")
    return np.abs(att).max(axis=0) > f.max_attitude_deg, why


@check(FailureKind.AIRSPEED)
def _airspeed(c: Chunk):
    V, f = np.vstack([np.linalg.norm(c.X[sl], axis=0) for sl in signals.HELI_VELOCITY]) / KT, c.f
    return V.max(axis=0) > f.max_airspeed_kt, lambda k: (
        f"helicopter {int(np.argmax(V[:, k])) + 1} speed {_past(V[:, k].max(), f.max_airspeed_kt)} kt beyond "
        f"failure.max_airspeed_kt = {f.max_airspeed_kt:g} kt (outside the model's envelope)")


@check(FailureKind.HEADING)
def _heading(c: Chunk):
    psi, f = c.X[[signals.STATE.index("psi1"), signals.STATE.index("psi2")], :], c.f
    if c.monitor.heading_stiff:
        ref, what = c.yc[list(signals.HEADINGS)], "from its command"
    else:
        ref, what = c.monitor.psi_trim[:, None], "from the trim heading (headings only damped: Table 3's K_P = 0)"
    herr = np.degrees(np.abs((psi - ref + np.pi) % (2 * np.pi) - np.pi))
    return herr.max(axis=0) > f.max_heading_error_deg, lambda k: (
        f"helicopter {int(np.argmax(herr[:, k])) + 1} heading {_past(herr[:, k].max(), f.max_heading_error_deg)} "
        f"deg {what}, beyond "
        f"failure.max_heading_error_deg = {f.max_heading_error_deg:g} deg")


@check(FailureKind.POWER)
def _power(c: Chunk):
    f = c.f
    if f.max_power_hp is None:
        return None
    p = c.out["power"]
    P = np.vstack([p[0] + p[1], p[2] + p[3]]) / 550.0
    return P.max(axis=0) > f.max_power_hp, lambda k: (
        f"helicopter {int(np.argmax(P[:, k])) + 1} needs {P[:, k].max():,.0f} hp, beyond "
        f"failure.max_power_hp = {f.max_power_hp:g} hp")


@check(FailureKind.ROTOR_SPEED)
def _rotor_speed(c: Chunk):
    setup = c.monitor.setup
    if not setup.structure.plant.drive:
        return None
    from ..model import system  # the aerodynamic data's layout
    nominal = float(setup.plant_aero[system.AERO.names.index("mr_omega")])
    om, f = c.out["drive"][0:2], c.f
    low = om < f.min_rotor_speed_fraction * nominal
    return low.any(axis=0), lambda k: (
        f"helicopter {int(np.argmin(om[:, k])) + 1}'s main rotor at {om[:, k].min():.3g} rad/s, "
        f"{100 * om[:, k].min() / nominal:.1f} % of nominal ({nominal:g} rad/s), below "
        f"failure.min_rotor_speed_fraction = {f.min_rotor_speed_fraction:g} (power required beyond the "
        "power available: system.engines)")


@check(FailureKind.SATURATION)
def _saturation(c: Chunk):
    sat, f, dt = c.out["saturated"], c.f, c.monitor.setup.dt

    def why(k):
        at = [_at_limit(sat, i, k) for i in np.flatnonzero(sat[:, k])]
        return (f"controls saturated for {c.sat_runs[k] * dt:.3g} s, longer than failure.max_saturation_s = "
                f"{f.max_saturation_s:g} s ({', '.join(at)})")
    return c.sat_runs * dt > f.max_saturation_s, why


def _at_limit(sat: np.ndarray, i: int, k: int) -> str:
    return f"{signals.CONTROLS[i]} at its {'upper' if sat[i, k] > 0 else 'lower'} limit"


class Monitor:
    """The run-time checks of a flight (CHECKS, the module docstring), over chunks: the state
    of a saturation run (how many steps, since when, which control first) carries from
    chunk to chunk."""

    def __init__(self, setup):
        self.setup = setup
        self.f = setup.cfg.mission.failure
        self.sat_steps = 0
        self.sat_since = None          # (time s, "theta0_1 at its upper limit")
        kp = setup.gains["K_P"][list(signals.HEADINGS)]
        self.heading_stiff = bool(np.all(kp > 0))
        self.psi_trim = setup.trim.x[[signals.STATE.index("psi1"), signals.STATE.index("psi2")]]

    def check(self, t, X, out, yc):
        """(first failing step or None, cause, FailureKind) of a chunk; t: its times."""
        runs, since = self._saturation_runs(t, out["saturated"])
        c = Chunk(t, X, out, yc, self.f, self, runs, since)
        hit, cause, kind = None, None, None
        for what_kind in FailureKind:
            found = CHECKS[what_kind](c)
            if found is None:
                continue
            mask, why = found
            idx = np.flatnonzero(mask)
            if idx.size and (hit is None or idx[0] < hit):
                hit, cause, kind = int(idx[0]), why(int(idx[0])), what_kind
        if hit is not None and kind != FailureKind.SATURATION and since[hit] is not None:
            t0, which = since[hit]
            cause += f"; the controls had been saturated since t = {t0:.2f} s ({which} first)"
        schedule = getattr(self.setup, "events", None)
        if hit is not None and schedule is not None:  # what had happened (mission.events)
            from .events import describe
            acted = schedule.record(int(round(t[hit] / self.setup.dt)) + 1)
            if acted:
                cause += f"; it followed {', '.join(describe(e) for e in acted)}"
        return hit, cause, kind

    def _saturation_runs(self, t, sat):
        """(steps saturated in a row at each step, (since when, which control first) or None),
        continuing the run of the chunk before; the run carried on to the next chunk."""
        sat_any = np.any(np.abs(sat) > 0, axis=0)
        n = sat_any.size
        runs = np.zeros(n, int)
        since = [None] * n
        run, first = self.sat_steps, self.sat_since
        for k in range(n):
            if sat_any[k]:
                if run == 0:
                    first = (float(t[k]), _at_limit(sat, int(np.flatnonzero(sat[:, k])[0]), k))
                run += 1
            else:
                run, first = 0, None
            runs[k], since[k] = run, first
        self.sat_steps, self.sat_since = run, first
        return runs, since


def _past(value: float, limit: float) -> str:
    """value with 3 significant digits, or as many more as it takes (up to 8) to read
    different from the limit it has passed ("6.0004", not "6", beyond 6)."""
    for digits in range(3, 9):
        text = f"{value:.{digits}g}"
        if float(text) != float(f"{abs(limit):.{digits}g}") * (1 if value >= 0 else -1):
            return text
    return text
