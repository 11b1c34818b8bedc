"""summary.json: a run scored against the paper's claims, and the project's own checks.

**The paper's claims** are the sentences of its "Simulation Results" section, quoted, each
with a measure, a limit and the limit's reason (the paper's own number where it gives one;
else a stated reading of its words, marked "reading"). Each claim gets a status:
  holds            the measure is within the limit
  fails            it is not
  not reached      the run did not fly what the claim is about (it stopped early, or the
                   claim is about steady state and the mission has no hold after its moves)
  not applicable   the mission has no such phase (no horizontal move, not the paper's mission)
**The project's checks** are twinlift's own requirements (final position, cable residual
with the projection, rank of D at the failure bound, power against the UH-60A's ratings).
**Metrics** is a flat {name: number} of every measured value (campaigns tabulate it).

A claim of the paper about its own mission ("~26 kt", the signs of T1 - T2 in the halves of
the move) is scored only on a mission with the paper's move (2250 ft in 100 s along x).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .. import signals
from ..aero.frames import KT
from ..errors import Interrupted
from ..io import results

HOLDS, FAILS, NOT_REACHED, NOT_APPLICABLE = "holds", "fails", "not reached", "not applicable"
#: a mission must hold this long after its last move for its end to count as "steady state"
#: (s): an engineering choice, the hold of examples/paper_mission_hold.yaml; the lateral
#: deviation decays with a half-life of about 50 s, so "vanishes" is judged at the 1-ft level
STEADY_HOLD_S = 30.0

_SAME = object()  # a Verdict's limit or reason: the rule's own


@dataclass
class Verdict:
    """What a rule found: the measured value (in the rule's unit), the status; the limit and
    the reason when they differ from the rule's (a limit that depends on the mission, a
    claim that does not apply); extra: more figures for summary.json, after the status."""

    value: object
    status: str
    limit: object = _SAME
    reason: object = _SAME
    extra: dict = field(default_factory=dict)


def not_applicable(why: str, value=None) -> Verdict:
    """The mission has no such phase (no limit, the reason is why)."""
    return Verdict(value, NOT_APPLICABLE, limit=None, reason=why)


@dataclass(frozen=True)
class Rule:
    """One entry of the scorecard: a claim of the paper (with its quote) or a check of the
    project's own (quote None): its key in summary.json, the unit of its value, the limit
    that reads the measure and the limit's reason (the paper's number, a "reading" of its
    words, or an engineering choice), and judge(evidence) -> Verdict, or None where a check
    does not apply (it is then left out of summary.json)."""

    key: str
    unit: str
    limit: str | None
    reason: str
    judge: Callable
    quote: str | None = None

    def entry(self, v: Verdict) -> dict:
        """The rule's entry of summary.json."""
        d = {"quote": self.quote} if self.quote is not None else {}
        d.update({"value": _num(v.value), "unit": self.unit,
                  "limit": self.limit if v.limit is _SAME else v.limit,
                  "reason": self.reason if v.reason is _SAME else v.reason, "status": v.status})
        d.update(v.extra)
        return d


#: the paper's claims, in the order they are scored and written (adding a claim is adding
#: one @claim function); the quotes are the paper's words from its "Simulation Results"
CLAIMS: dict[str, Rule] = {}
#: the project's own checks, likewise (@check)
CHECKS: dict[str, Rule] = {}


def _register(table: dict, key, unit, limit, reason, quote=None):
    def register(judge):
        if key in CLAIMS or key in CHECKS:
            raise ValueError(f"scorecard: {key!r} registered twice")
        table[key] = Rule(key, unit, limit, reason, judge, quote)
        return judge
    return register


def claim(key: str, quote: str, unit: str, limit: str | None = None, reason: str = ""):
    """Register judge(evidence) -> Verdict as the paper's claim `key` (summary.json
    paper_claims.key), quoted as `quote`."""
    return _register(CLAIMS, key, unit, limit, reason, quote)


def check(key: str, unit: str, limit: str | None = None, reason: str = ""):
    """Register judge(evidence) -> Verdict (or None: not for this mission) as the project's
    check `key` (summary.json checks.key)."""
    return _register(CHECKS, key, unit, limit, reason)


def _num(v):
    return None if v is None or not np.isfinite(v) else float(v)


def horizontal_moves(segments) -> list[dict]:
    """Horizontal moves: xbar/ybar segments grouped when they overlap in time."""
    segs = sorted((g for g in segments if g.channel in ("xbar", "ybar")), key=lambda g: g.t0)
    moves = []
    for g in segs:
        d = (g.change, 0.0) if g.channel == "xbar" else (0.0, g.change)
        if moves and g.t0 < moves[-1]["t1"] - 1e-9:
            m = moves[-1]
            m["delta"] = (m["delta"][0] + d[0], m["delta"][1] + d[1])
            m["t1"] = max(m["t1"], g.t0 + g.duration)
        else:
            moves.append({"t0": g.t0, "t1": g.t0 + g.duration, "delta": d})
    return [m for m in moves if np.hypot(*m["delta"]) > 0]


def is_paper_move(segments) -> bool:
    """The paper's longitudinal phase: one xbar move of 2250 ft in 100 s, no ybar move."""
    xs = [g for g in segments if g.channel == "xbar"]
    ys = [g for g in segments if g.channel == "ybar"]
    return (len(xs) == 1 and not ys and abs(xs[0].change - 2250.0) < 1e-6 and abs(xs[0].duration - 100.0) < 1e-6)


class _Series:
    """Column access to a flight's data by name."""

    def __init__(self, data):
        self.data = data
        self.index = {c: k for k, c in enumerate(results.columns())}

    def __getitem__(self, name):
        return self.data[:, self.index[name]]


class Evidence:
    """What the rules read: the flown series by column name (``e.s["x4"]``), the prepared
    mission (setup, cfg), the flight, the mission's moves, and `metrics`, which each rule
    fills with the figures it measured (summary.json metrics, in the rules' order)."""

    def __init__(self, setup, flight, s, metrics: dict):
        self.setup, self.flight, self.s, self.metrics = setup, flight, s, metrics
        self.cfg = setup.cfg
        self.t = s["t"]
        self.t_flown = float(self.t[-1])
        self.complete = bool(flight.complete)
        self.segs = setup.segments
        self.moves = horizontal_moves(self.segs)
        self.heights = [g for g in self.segs if g.channel == "height"]
        self.paper = is_paper_move(self.segs)
        self.x0, self.y0, self.h0 = s["x4"][0], s["y4"][0], -s["z4"][0]
        #: the commanded horizontal load position, and the load's
        self.pc = np.vstack([self.x0 + s["xbar_c"] - s["xbar_c"][0], self.y0 + s["ybar_c"] - s["ybar_c"][0]])
        self.pos = np.vstack([s["x4"], s["y4"]])
        self.T = {i: s[f"T{i}"] for i in (1, 2, 3, 4)}

    def reached(self, t_needed: float) -> bool:
        """Whether the run flew up to t_needed (s)."""
        return self.complete or self.t_flown >= t_needed - 1e-9

    def whole_mission(self, ok: bool) -> str:
        """The status of a claim "during the entire mission": a miss counts at once."""
        return (HOLDS if ok else FAILS) if self.complete else (FAILS if not ok else NOT_REACHED)

    @functools.cached_property
    def tracking(self):
        """(the worst move's (ratio, overshoot ft, undershoot ft, length ft, move), the
        cross-track distance at each step ft) along the horizontal moves (None without)."""
        if not self.moves:
            return None
        t, pos, pc, moves = self.t, self.pos, self.pc, self.moves
        err = pos - pc
        worst, cross = None, np.zeros_like(t)
        for k, m in enumerate(moves):
            length = float(np.hypot(*m["delta"]))
            d = np.asarray(m["delta"]) / length
            nxt = moves[k + 1]["t0"] if k + 1 < len(moves) else np.inf
            mid = (m["t0"] + m["t1"]) / 2
            late = (t >= mid) & (t < nxt)
            k1 = min(int(np.searchsorted(t, m["t1"])), t.size - 1)
            over = float(np.max((pos[:, late] - pc[:, [k1]]).T @ d)) if late.any() else 0.0
            early = (t >= m["t0"]) & (t <= mid)
            under = float(np.max(-(pos[:, early] - pos[:, [int(np.argmax(t >= m["t0"]))]]).T @ d)) if early.any() else 0.0
            ratio = max(over, under) / length
            if worst is None or ratio > worst[0]:
                worst = (ratio, over, under, length, m)
            mine = (t >= m["t0"]) & (t < nxt)
            cross[mine] = np.abs(err[0, mine] * d[1] - err[1, mine] * d[0])
        before = t < moves[0]["t0"]
        cross[before] = np.hypot(*err[:, before])
        return worst, cross


def summary(setup, flight, wall_seconds: float, trim_seconds: float) -> dict:
    """The summary of a flight: what was flown, whether it is complete, the scorecard."""
    s = _Series(flight.data)
    cfg = setup.cfg
    n = flight.data.shape[0]
    card = {
        "mission": {"end_time_s": cfg.mission.end_time_s, "time_step_s": setup.dt,
                    "integrator": cfg.mission.integrator, "cables": cfg.system.cables,
                    "plant_flapping": cfg.mission.plant_flapping,
                    "controller_rotor": cfg.mission.controller_rotor,
                    "atmosphere": "calm" if cfg.atmosphere.calm() else "disturbed"},
        "complete": bool(flight.complete),
        "steps": int(flight.steps),
        "flown_s": float(flight.steps * setup.dt),
        "stopped": None,
        "wall_time_s": {"total": wall_seconds, "trim_and_setup": trim_seconds, "flight": flight.wall_seconds},
        "paper_claims": {},
        "checks": {},
        "metrics": {},
        # what happened, by time: the injected events that acted (mission.events,
        # twinlift.flight.events.Schedule.record), merged with any a flight detects
        "events": [] if getattr(setup, "events", None) is None else setup.events.record(int(flight.steps)),
    }
    if flight.failure is not None:
        f = flight.failure
        card["stopped"] = {"cause": f.cause, "kind": f.kind, "time_s": f.time_s,
                           "last_good_time_s": f.last_good_time_s,
                           "last_good_state_internal_units": dict(zip(signals.STATE, map(float, f.state[:signals.NX])))}
    elif flight.interrupted:
        card["stopped"] = {"cause": flight.interrupted, "kind": Interrupted.KIND,
                           "time_s": float(flight.steps * setup.dt)}
    if n < 2:  # stopped at its first step: nothing was flown
        first = Verdict(None, NOT_REACHED, reason="the run stopped at its first step")
        for key, rule in CLAIMS.items():
            card["paper_claims"][key] = dict(rule.entry(dataclasses.replace(first, limit=None)), unit="-")
        final = CHECKS["final_position_error"]
        card["checks"][final.key] = final.entry(dataclasses.replace(first, status=FAILS))
        card["all_paper_claims_hold"] = False
        return card
    e = Evidence(setup, flight, s, card["metrics"])
    for key, rule in CLAIMS.items():
        card["paper_claims"][key] = rule.entry(rule.judge(e))
    for key, rule in CHECKS.items():
        v = rule.judge(e)
        if v is not None:
            card["checks"][key] = rule.entry(v)
    _disturbance_metrics(card["metrics"], s, setup)
    if setup.structure.plant.ground:  # lift-off, touchdown, the snatch load (analysis.phases)
        from . import phases
        phases.add_to(card, setup, flight)
    if setup.warnings:
        card["warnings"] = list(setup.warnings)
    card["all_paper_claims_hold"] = all(v["status"] == HOLDS for v in card["paper_claims"].values()
                                        if v["status"] != NOT_APPLICABLE)
    return card


# ---------------------------------------------------------------- the paper's claims

@claim("tracking_overshoot", unit="ft",
       quote="Figure 5 shows that the load tracking in the longitudinal direction is achieved with extremely "
             "small undershoot and overshoot at the beginning and the end, respectively, of the segment.",
       reason="reading of 'extremely small': invisible at the scale of Fig. 5, whose axis spans the move "
              "(1 % is about one printed line width)")
def _tracking_overshoot(e: Evidence) -> Verdict:
    if e.tracking is None:
        return not_applicable("the mission has no horizontal move")
    (_, over, under, length, m), _ = e.tracking
    lim = 0.01 * length
    status = HOLDS if max(over, under) < lim else FAILS
    if not e.reached(m["t1"]):
        status = NOT_REACHED
    e.metrics["overshoot_ft"], e.metrics["undershoot_ft"] = over, under
    return Verdict(max(over, under), status, limit=f"< {lim:.1f} (1 % of the {length:.0f}-ft move)",
                   extra={"overshoot_ft": over, "undershoot_ft": under})


@claim("lateral_deviation", unit="ft",
       quote="Figure 6 shows small (as compared to load longitudinal position response) deviations in load "
             "lateral position from the zero command value.",
       reason="reading of 'small (as compared to load longitudinal position response)': two orders of "
              "magnitude below the move")
def _lateral_deviation(e: Evidence) -> Verdict:
    if e.tracking is None:
        return not_applicable("the mission has no horizontal move")
    _, cross = e.tracking
    lim = 0.01 * sum(np.hypot(*mm["delta"]) for mm in e.moves)
    peak = float(cross.max())
    e.metrics["cross_track_peak_ft"] = peak
    e.metrics["cross_track_final_ft"] = float(cross[-1])
    status = FAILS if peak >= lim else HOLDS if e.reached(e.moves[-1]["t1"]) else NOT_REACHED
    return Verdict(peak, status, limit=f"< {lim:.1f} (1 % of the moves)")


@claim("lateral_deviation_vanishes", unit="ft", limit="< 1",
       quote="However, this deviation vanishes in steady state.",
       reason="reading of 'vanishes': below 1 ft (a twentieth of the 20-ft container) at the end of the hold")
def _lateral_deviation_vanishes(e: Evidence) -> Verdict:
    if e.tracking is None:
        return not_applicable("the mission has no horizontal move")
    _, cross = e.tracking
    end = e.cfg.mission.end_time_s
    hold = end - e.moves[-1]["t1"]
    if hold < STEADY_HOLD_S:
        return Verdict(cross[-1], NOT_REACHED, extra={"hold_s": hold},
                       reason=f"the mission ends {hold:.0f} s after its last move; steady state needs a hold of "
                              f"{STEADY_HOLD_S:.0f} s or more (examples/paper_mission_hold.yaml)")
    status = (HOLDS if cross[-1] < 1.0 else FAILS) if e.reached(end) else NOT_REACHED
    return Verdict(cross[-1], status, extra={"hold_s": hold})


@claim("peak_load_speed", unit="kt", limit="24.7 to 27.3, within 10 s of the middle of the move",
       quote="The maximum longitudinal speed of ~26 kt is attained by the load at the middle of the "
             "longitudinal command phase.",
       reason="the paper's '~26 kt' read as +-5 %; 'at the middle' as within 10 % of the phase")
def _peak_load_speed(e: Evidence) -> Verdict:
    speed = np.hypot(e.s["xd4"], e.s["yd4"]) / KT
    e.metrics["peak_load_speed_kt"] = float(speed.max())
    if not e.paper:
        return not_applicable("a figure of the paper's own move (2250 ft in 100 s)", speed.max())
    m = e.moves[0]
    k = int(np.argmax(speed))
    mid = (m["t0"] + m["t1"]) / 2
    in_band = 26.0 * 0.95 <= speed[k] <= 26.0 * 1.05
    at_middle = abs(e.t[k] - mid) <= 0.1 * (m["t1"] - m["t0"])
    status = HOLDS if in_band and at_middle else FAILS
    if not e.reached(m["t1"]):
        status = NOT_REACHED
    return Verdict(speed[k], status, extra={"at_time_s": float(e.t[k]), "middle_s": mid})


@claim("vertical_tracking", unit="ft", limit="< 0.5",
       quote="As noticed in Fig. 7, the tracking response for the load vertical position is almost exact.",
       reason="reading of 'almost exact': 2 % of the paper's 25-ft lift")
def _vertical_tracking(e: Evidence) -> Verdict:
    eh = np.abs(e.s["y_z4"] - e.s["yc_z4"])
    e.metrics["height_error_max_ft"] = float(eh.max())
    return Verdict(eh.max(), e.whole_mission(eh.max() < 0.5))


@claim("separations", unit="ft", limit="< 1",
       quote="It is found that the regulation of the Delta x, Delta y, and Delta z loops is achieved with tight "
             "tolerance, which ensures safety during the mission.",
       reason="reading of 'tight tolerance, which ensures safety': 1 % of the 107-ft bar")
def _separations(e: Evidence) -> Verdict:
    sep = {k: float(np.abs(e.s[f"y_{k}"] - e.s[f"yc_{k}"]).max()) for k in ("dx", "dy", "dz")}
    worst = max(sep.values())
    e.metrics.update({f"separation_{k}_error_max_ft": v for k, v in sep.items()})
    return Verdict(worst, e.whole_mission(worst < 1.0), extra={"per_loop_ft": sep})


@claim("attitudes", unit="deg", limit="< 10",
       quote="The angles remain small during the entire mission.",
       reason="reading of 'small': the small-angle range (sin x = x within 1.5 %)")
def _attitudes(e: Evidence) -> Verdict:
    s = e.s
    att = max(np.abs(s[k]).max() for k in ("phi1", "theta1", "phi2", "theta2"))
    kp = e.setup.gains["K_P"][list(signals.HEADINGS)]
    if np.all(kp > 0):
        yaw = max(np.abs(s["psi1"] - s["yc_psi1"]).max(), np.abs(s["psi2"] - s["yc_psi2"]).max())
        yaw_what = "heading error from the Eq. 60 command"
    else:  # Table 3's K_P = 0 on psi: headings are only damped; judged as Fig. 10 shows them
        yaw = max(np.abs(s["psi1"] - s["psi1"][0]).max(), np.abs(s["psi2"] - s["psi2"][0]).max())
        yaw_what = "yaw excursion from the trim heading"
    peak = max(att, yaw)
    e.metrics["attitude_peak_deg"], e.metrics["yaw_peak_deg"] = float(att), float(yaw)
    return Verdict(peak, e.whole_mission(peak < 10.0), extra={
        "roll_pitch_peak_deg": float(att), "yaw_deg": float(yaw), "yaw_measure": yaw_what})


@claim("controls_within_limits", unit="deg", limit="> 0 and no step at a limit",
       quote="Furthermore, all controls stay within their limits throughout the mission.",
       reason="the paper's words (its Table 2 limits)")
def _controls_within_limits(e: Evidence) -> Verdict:
    s, setup = e.s, e.setup
    lo, hi = (np.degrees(v) for v in setup.limits)
    margins = {}
    for i in (1, 2):
        for k, name in enumerate(signals.CONTROL_NAMES):
            u = s[f"{name}_{i}"]
            margins[f"{name}_{i}"] = float(min(u.min() - lo[k], hi[k] - u.max()))
    sat = np.any(np.vstack([s[f"sat_{cn}"] for cn in signals.CONTROLS]) != 0, axis=0)
    sat_steps = int(np.count_nonzero(sat))
    m_min = min(margins.values())
    e.metrics["control_margin_min_deg"], e.metrics["saturated_steps"] = m_min, sat_steps
    e.metrics["saturated_time_s"] = sat_steps * setup.dt
    return Verdict(m_min, e.whole_mission(m_min > 0 and sat_steps == 0),
                   extra={"per_control_margin_deg": margins, "saturated_steps": sat_steps})


@claim("tension_follows_collective", unit="-", limit="> 0.9 (correlation of T1 + T2 with the collectives)",
       quote="During the vertical command phases, the variation in the cable tension forces follows the "
             "variation in the collective control very closely.",
       reason="reading of 'follows ... very closely'")
def _tension_follows_collective(e: Evidence) -> Verdict:
    if not e.heights:
        return not_applicable("the mission has no vertical command phase")
    t, T = e.t, e.T
    coll = e.s["theta0_1"] + e.s["theta0_2"]
    corr = []
    for g in e.heights:
        w = (t >= g.t0) & (t <= g.t0 + g.duration)
        if np.count_nonzero(w) > 3 and np.std(coll[w]) > 0 and np.std(T[1][w] + T[2][w]) > 0:
            corr.append(float(np.corrcoef(coll[w], T[1][w] + T[2][w])[0, 1]))
    last = max(g.t0 + g.duration for g in e.heights)
    if not corr:
        status, value = NOT_REACHED, None
    else:
        value = min(corr)
        status = HOLDS if value > 0.9 and e.reached(last) else FAILS if value <= 0.9 else NOT_REACHED
    return Verdict(value, status, extra={"per_phase": corr})


@claim("tension_sums_constant", unit="%", limit="< 2",
       quote="During the longitudinal command phase, the sum of the tension forces in cables c1 and c2 and the "
             "sum of the tension forces in cables c3 and c4, remain approximately constant, close to their "
             "respective initial values.",
       reason="reading of 'approximately constant, close to their initial values'")
def _tension_sums_constant(e: Evidence) -> Verdict:
    if not e.moves:
        return not_applicable("the mission has no horizontal move")
    t, T, moves = e.t, e.T, e.moves
    if T[3][0] + T[4][0] <= 0:
        return not_applicable("the load starts on slack cables (trim.load_on_ground): no initial tension to keep")
    w = (t >= moves[0]["t0"]) & (t <= moves[-1]["t1"])
    if not w.any():  # stopped before the first move
        return Verdict(None, NOT_REACHED)
    dev = max(float(np.abs(T[1][w] + T[2][w] - (T[1][0] + T[2][0])).max() / (T[1][0] + T[2][0])),
              float(np.abs(T[3][w] + T[4][w] - (T[3][0] + T[4][0])).max() / (T[3][0] + T[4][0])))
    status = ((HOLDS if dev < 0.02 else FAILS) if e.reached(moves[-1]["t1"])
              else (FAILS if dev >= 0.02 else NOT_REACHED))
    e.metrics["tension_sum_change_pct"] = 100 * dev
    return Verdict(100 * dev, status)


@claim("load_aero_small", unit="g", limit="< 0.05",
       quote="The aerodynamic force on the load during the entire mission remains small and negligible compared "
             "to the load weight, as seen in Fig. 12.",
       reason="reading of 'negligible compared to the load weight': below 5 % of it")
def _load_aero_small(e: Evidence) -> Verdict:
    s = e.s
    aero = float(np.sqrt(s["ax4_aero"] ** 2 + s["ay4_aero"] ** 2 + s["az4_aero"] ** 2).max() / e.setup.parameter("g"))
    e.metrics["load_aero_specific_force_peak_g"] = aero
    return Verdict(aero, e.whole_mission(aero < 0.05))


@claim("tension_difference_signs", unit="lb", limit="> 0 (mean in the first half, minus the mean in the second)",
       quote="Notice that during the first half of this phase, the differential cable tension forces T1 - T2 and "
             "T3 - T4 are positive, whereas the same forces are negative during the second half of the phase.",
       reason="the paper's words (the halves taken from 10 % to 45 % and 55 % to 90 % of the move)")
def _tension_difference_signs(e: Evidence) -> Verdict:
    if not e.paper:
        return not_applicable("a property of the paper's move and geometry")
    t, T, m = e.t, e.T, e.moves[0]
    span = m["t1"] - m["t0"]
    first = (t > m["t0"] + 0.1 * span) & (t < m["t0"] + 0.45 * span)
    second = (t > m["t0"] + 0.55 * span) & (t < m["t1"] - 0.1 * span)
    if first.any() and second.any() and e.reached(m["t1"]):
        means = {k: (float(np.mean(a[first] - b[first])), float(np.mean(a[second] - b[second])))
                 for k, (a, b) in {"T1_minus_T2": (T[1], T[2]), "T3_minus_T4": (T[3], T[4])}.items()}
        value = min(min(v[0], -v[1]) for v in means.values())
        status = HOLDS if value > 0 else FAILS
    else:
        means, value, status = {}, None, NOT_REACHED
    return Verdict(value, status, extra={"half_means_lb": means})


@claim("tension_difference_bound", unit="lb", limit="< 1100",
       quote="This difference is bounded by approximately 0.5 ton.",
       reason="the paper's 0.5 ton (1000 lb), +10 % for 'approximately'")
def _tension_difference_bound(e: Evidence) -> Verdict:
    T = e.T
    dT = float(np.abs(T[1] - T[2]).max())
    e.metrics["T1_minus_T2_peak_lb"], e.metrics["T3_minus_T4_peak_lb"] = dT, float(np.abs(T[3] - T[4]).max())
    return Verdict(dT, e.whole_mission(dT < 1100.0))


@claim("D_full_rank", unit="-", limit="8 at every step (numerical rank of the 14 x 8 D)",
       quote="However, in all simulation runs carried out during this study, D was found to be full rank.",
       reason="the paper's words")
def _D_full_rank(e: Evidence) -> Verdict:  # noqa: N802 - the paper's D
    rank = int(e.s["rank_D"].min())
    smin = float(np.nanmin(e.s["sigma_min_D"]))
    e.metrics["D_rank_min"], e.metrics["D_sigma_min"] = rank, smin
    return Verdict(rank, e.whole_mission(rank == signals.NU), extra={"sigma_min": smin})


@claim("time_step_accuracy", unit="ft", limit="< 0.1 (summed over the mission, before the projection)",
       quote="A time step of 0.0125 s was found to result in sufficient numerical accuracy in satisfying the "
             "kinematic constraints given by Eqs. (12) and (19).",
       reason="reading of 'sufficient numerical accuracy': 0.1 % of the 50-ft cables; the sum of each step's "
              "length error bounds what the paper's unstabilized integration accumulates")
def _time_step_accuracy(e: Evidence) -> Verdict:
    if e.cfg.system.cables != "inelastic":
        return not_applicable("elastic cables have no length constraints")
    drift = float(np.sum(e.s["len_drift"]))
    e.metrics["constraint_drift_sum_ft"] = drift
    return Verdict(drift, e.whole_mission(drift < 0.1), extra={
        "time_step_s": e.setup.dt, "per_step_max_ft": float(np.max(e.s["len_drift"]))})


# ---------------------------------------------------------------- the project's checks

def _holds(ok: bool) -> str:
    return HOLDS if ok else FAILS


@check("final_position_error", unit="ft", limit="< 1",
       reason="engineering choice: the load placed within a foot of its target at the end of the mission "
              "(the paper states no such claim)")
def _final_position_error(e: Evidence) -> Verdict:
    s, cfg = e.s, e.cfg
    moves_total = {ch: sum(g.change for g in e.segs if g.channel == ch) for ch in ("xbar", "ybar", "height")}
    V = e.setup.trim.velocity
    tgt = (e.x0 + moves_total["xbar"] + V[0] * cfg.mission.end_time_s,
           e.y0 + moves_total["ybar"] + V[1] * cfg.mission.end_time_s, e.h0 + moves_total["height"])
    ef = math.sqrt((s["x4"][-1] - tgt[0]) ** 2 + (s["y4"][-1] - tgt[1]) ** 2 + (-s["z4"][-1] - tgt[2]) ** 2)
    e.metrics["final_position_error_ft"] = ef
    return Verdict(ef, _holds(ef < 1.0 and e.complete))


@check("cable_length_residual", unit="ft", limit="< 1e-9",
       reason="twinlift projects the state onto the cable constraints after each step "
              "(twinlift.model.project): rounding only")
def _cable_length_residual(e: Evidence) -> Verdict | None:
    if e.cfg.system.cables != "inelastic":
        return None
    le = max(float(np.abs(e.s[f"len_err_{i}"]).max()) for i in (1, 2, 3, 4))
    e.metrics["cable_length_residual_max_ft"] = le
    return Verdict(le, _holds(le < 1e-9))


@check("D_sigma_min", unit="-", reason="the run-time check's bound (mission.failure.min_singular_value)")
def _D_sigma_min(e: Evidence) -> Verdict:  # noqa: N802 - the paper's D
    smin = float(np.nanmin(e.s["sigma_min_D"]))
    bound = e.cfg.mission.failure.min_singular_value
    return Verdict(smin, _holds(smin > bound), limit=f"> {bound:g}")


@check("power_within_ratings", unit="hp",
       reason="the UH-60A's ratings (twinlift/data/ratings.yaml: the transmission's is not verified); rotor shaft "
              "power by the model's own rotor, before drive-train losses")
def _power_within_ratings(e: Evidence) -> Verdict:
    from ..aero import ratings
    r = ratings.values()
    each = [float(np.max(e.s[f"P_mr_{i}"] + e.s[f"P_tr_{i}"])) for i in (1, 2)]  # = metrics power_peak_hp_i
    peak = max(each)
    rating = min(r["transmission_hp"], r["engines_hp"])
    return Verdict(peak, _holds(peak < rating), limit=f"< {rating:,.0f} (transmission {r['transmission_hp']:,.0f}, "
                                                      f"engines {r['engines_hp']:,.0f} shp)",
                   extra={"per_helicopter_hp": each, "helicopters_above": [i + 1 for i in (0, 1) if each[i] >= rating]})


def half_life(t, e, t0: float) -> float:
    """ln 2 / the decay rate of |e| after t0 (s): a least-squares line through the
    logarithms of the peaks of |e| above 0.05 ft; with fewer than three such peaks (a swing
    that dies out within a period or two), the time from the largest |e| after t0 until |e|
    stays below half of it. inf if it does not decay, nan if |e| never exceeds 0.05 ft after
    t0 (engineering choice: a swing under an inch is no swing, and smaller peaks are mostly
    the ripple of faster modes, which would bias the fit)."""
    k = np.asarray(t) > t0
    t, e = np.asarray(t, float)[k], np.abs(np.asarray(e, float)[k])
    peaks = [i for i in range(1, len(e) - 1) if e[i] >= e[i - 1] and e[i] > e[i + 1] and e[i] > 0.05]
    if len(peaks) >= 3:
        slope = np.polyfit(t[peaks], np.log(e[peaks]), 1)[0]
        return float(-np.log(2) / slope) if slope < 0 else float("inf")
    if len(e) == 0 or e.max() <= 0.05:
        return float("nan")
    i = int(np.argmax(e))
    above = np.nonzero(e[i:] > 0.5 * e[i])[0]
    j = i + int(above[-1]) + 1         # the first sample after which |e| stays below half
    return float(t[j] - t[i]) if j < len(e) else float("inf")


def _disturbance_metrics(met, s, setup) -> None:
    """RMS tracking errors, load swing, power: the figures of disturbed flight."""
    for k in ("xbar", "ybar", "z4", "dx", "dy", "dz"):
        met[f"rms_error_{k}_ft"] = float(np.sqrt(np.mean((s[f"y_{k}"] - s[f"yc_{k}"]) ** 2)))
    rel = np.vstack([s["x4"] - s["x3"], s["y4"] - s["y3"]])
    swing = np.hypot(*(rel - rel[:, [0]]))
    met["load_swing_peak_ft"] = float(swing.max())
    # the swing's half-life once the last command has ended: the load relative to the
    # helicopters' mean position, each horizontal axis (nan: no command ends in the run)
    t_end = max((seg.t0 + seg.duration for seg in setup.segments), default=float("nan"))
    for c in "xy":
        e = s[f"{c}4"] - (s[f"{c}1"] + s[f"{c}2"]) / 2
        met[f"swing_half_life_s_{c}"] = half_life(s["t"], e - e[-1], t_end) if t_end < s["t"][-1] else float("nan")
    met["load_swing_rms_ft"] = float(np.sqrt(np.mean(swing ** 2)))
    for i in (1, 2):
        met[f"power_peak_hp_{i}"] = float(np.max(s[f"P_mr_{i}"] + s[f"P_tr_{i}"]))
        # sideslip: the horizontal velocity's angle from the body's x axis, or from its tail
        # when flying rearward (|angle| <= 90 deg); only where the speed is above 15 kt (issue 13)
        vx, vy = s[f"xd{i}"], s[f"yd{i}"]
        speed = np.hypot(vx, vy)
        beta = np.degrees(np.arctan2(vy, vx)) - s[f"psi{i}"]
        beta = (beta + 180) % 360 - 180
        beta = np.where(beta > 90, beta - 180, np.where(beta < -90, beta + 180, beta))
        fast = speed > 15 * KT
        met[f"sideslip_peak_deg_{i}"] = float(np.abs(beta[fast]).max()) if fast.any() else 0.0
        met[f"heading_change_peak_deg_{i}"] = float(np.abs(s[f"psi{i}"] - s[f"psi{i}"][0]).max())
    wind = np.vstack([np.hypot(s[f"wind_u_{n}"], s[f"wind_v_{n}"]) for n in (1, 2, 3, 4)])
    met["wind_peak_fps"] = float(wind.max())


def text(card: dict) -> str:
    """The scorecard for the terminal: the paper's claims, then the project's checks."""
    m = card["mission"]
    lines = [f"flown {card['flown_s']:.2f} s ({card['steps']} steps, {m['integrator']}, {m['cables']} cables, "
             f"{m.get('atmosphere', 'calm')} air) in {card['wall_time_s']['flight']:.2f} s of flight and "
             f"{card['wall_time_s']['total']:.2f} s in all" + ("" if card["complete"] else "  [INCOMPLETE]")]
    tag = {HOLDS: "holds ", FAILS: "FAILS ", NOT_REACHED: "not reached", NOT_APPLICABLE: "n/a   "}
    if card.get("paper_claims"):
        lines.append("the paper's claims (its words; limit and why):")
        for k, v in card["paper_claims"].items():
            if v["status"] == NOT_APPLICABLE:
                continue
            val = "-" if v["value"] is None else f"{v['value']:.3g} {v['unit']}"
            lines.append(f"  {tag[v['status']]:11s} {k:28s} {val:>14s}  limit {v['limit']}")
            lines.append(f"              \"{v['quote']}\"")
            lines.append(f"              ({v['reason']})")
    if card.get("checks"):
        lines.append("the project's own checks:")
        for k, v in card["checks"].items():
            val = "-" if v["value"] is None else f"{v['value']:.3g} {v['unit']}"
            lines.append(f"  {tag[v['status']]:11s} {k:28s} {val:>14s}  limit {v['limit']} ({v['reason']})")
    if card.get("paper_claims"):
        lines.append(verdict(card))
    if card.get("events"):   # summary.json events (mission.events and any a run detects), by time
        lines.append("  events: " + "; ".join(f"{e['kind']} at t = {float(e['time_s']):.3f} s" for e in card["events"]))
    if card.get("stopped"):
        lines.append(f"  stopped: {card['stopped']['cause']} at t = {card['stopped']['time_s']:.3f} s")
    return "\n".join(lines)


def verdict(card: dict) -> str:
    """One line: how many of the paper's claims hold, fail, were not reached."""
    st = [v["status"] for v in card["paper_claims"].values() if v["status"] != NOT_APPLICABLE]
    names = {k: [n for n, v in card["paper_claims"].items() if v["status"] == k] for k in (FAILS, NOT_REACHED)}
    parts = [f"{st.count(HOLDS)} of {len(st)} of the paper's claims hold"]
    for k in (FAILS, NOT_REACHED):
        if names[k]:
            parts.append(f"{len(names[k])} {'fail' if k == FAILS else 'not reached'} ({', '.join(names[k])})")
    return "; ".join(parts)
