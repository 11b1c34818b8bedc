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

import math

import numpy as np

from ..io import results
from .. import signals
from ..aero.frames import KT

HOLDS, FAILS, NOT_REACHED, NOT_APPLICABLE = "holds", "fails", "not reached", "not applicable"
#: a mission must hold this long after its last move for its end to count as "steady state"
#: (s): an engineering choice, the hold of examples/paper_mission_hold.yaml; the lateral
#: deviation decays with a half-life of about 50 s, so "vanishes" is judged at the 1-ft level
STEADY_HOLD_S = 30.0

#: the paper's words, quoted from its "Simulation Results" section
QUOTES = {
    "tracking_overshoot": "Figure 5 shows that the load tracking in the longitudinal direction is achieved with "
                          "extremely small undershoot and overshoot at the beginning and the end, respectively, "
                          "of the segment.",
    "peak_load_speed": "The maximum longitudinal speed of ~26 kt is attained by the load at the middle of the "
                       "longitudinal command phase.",
    "lateral_deviation": "Figure 6 shows small (as compared to load longitudinal position response) deviations "
                         "in load lateral position from the zero command value.",
    "lateral_deviation_vanishes": "However, this deviation vanishes in steady state.",
    "vertical_tracking": "As noticed in Fig. 7, the tracking response for the load vertical position is almost exact.",
    "separations": "It is found that the regulation of the Delta x, Delta y, and Delta z loops is achieved with "
                   "tight tolerance, which ensures safety during the mission.",
    "attitudes": "The angles remain small during the entire mission.",
    "controls_within_limits": "Furthermore, all controls stay within their limits throughout the mission.",
    "tension_follows_collective": "During the vertical command phases, the variation in the cable tension forces "
                                  "follows the variation in the collective control very closely.",
    "tension_sums_constant": "During the longitudinal command phase, the sum of the tension forces in cables c1 and "
                             "c2 and the sum of the tension forces in cables c3 and c4, remain approximately "
                             "constant, close to their respective initial values.",
    "load_aero_small": "The aerodynamic force on the load during the entire mission remains small and negligible "
                       "compared to the load weight, as seen in Fig. 12.",
    "tension_difference_signs": "Notice that during the first half of this phase, the differential cable tension "
                                "forces T1 - T2 and T3 - T4 are positive, whereas the same forces are negative during "
                                "the second half of the phase.",
    "tension_difference_bound": "This difference is bounded by approximately 0.5 ton.",
    "D_full_rank": "However, in all simulation runs carried out during this study, D was found to be full rank.",
    "time_step_accuracy": "A time step of 0.0125 s was found to result in sufficient numerical accuracy in "
                          "satisfying the kinematic constraints given by Eqs. (12) and (19).",
}


def _num(v):
    return None if v is None or not np.isfinite(v) else float(v)


def _claim(key, value, unit, limit, reason, status, **extra):
    d = {"quote": QUOTES[key], "value": _num(value), "unit": unit, "limit": limit, "reason": reason,
         "status": status}
    d.update(extra)
    return d


def _check(value, unit, limit, reason, ok, **extra):
    d = {"value": _num(value), "unit": unit, "limit": limit, "reason": reason, "status": HOLDS if ok else FAILS}
    d.update(extra)
    return d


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
    }
    if flight.failure is not None:
        f = flight.failure
        card["stopped"] = {"cause": f.cause, "kind": f.kind, "time_s": f.time_s,
                           "last_good_time_s": f.last_good_time_s,
                           "last_good_state_internal_units": dict(zip(signals.STATE, map(float, f.state[:signals.NX])))}
    elif flight.interrupted:
        card["stopped"] = {"cause": flight.interrupted, "kind": "interrupted",
                           "time_s": float(flight.steps * setup.dt)}
    if n < 2:  # stopped at its first step: nothing was flown
        for key in QUOTES:
            card["paper_claims"][key] = _claim(key, None, "-", None, "the run stopped at its first step",
                                               NOT_REACHED)
        card["checks"]["final_position_error"] = _check(None, "ft", "< 1", "the run stopped at its first step",
                                                        False)
        card["all_paper_claims_hold"] = False
        return card
    _score(card, setup, flight, s)
    card["all_paper_claims_hold"] = all(v["status"] == HOLDS for v in card["paper_claims"].values()
                                        if v["status"] != NOT_APPLICABLE)
    return card


def _score(card, setup, flight, s) -> None:  # noqa: C901 - one claim after the other
    cfg = setup.cfg
    c, chk, met = card["paper_claims"], card["checks"], card["metrics"]
    t = s["t"]
    t_flown = float(t[-1])
    complete = bool(flight.complete)

    def reached(t_needed):
        return complete or t_flown >= t_needed - 1e-9

    segs = setup.segments
    moves = horizontal_moves(segs)
    heights = [g for g in segs if g.channel == "height"]
    paper = is_paper_move(segs)
    x0, y0, h0 = s["x4"][0], s["y4"][0], -s["z4"][0]
    pc = np.vstack([x0 + s["xbar_c"] - s["xbar_c"][0], y0 + s["ybar_c"] - s["ybar_c"][0]])
    pos = np.vstack([s["x4"], s["y4"]])
    err = pos - pc

    # --- tracking along the moves: undershoot, overshoot; lateral deviation
    if moves:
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
        ratio, over, under, length, m = worst
        lim = 0.01 * length
        status = HOLDS if max(over, under) < lim else FAILS
        if not reached(m["t1"]):
            status = NOT_REACHED
        c["tracking_overshoot"] = _claim(
            "tracking_overshoot", max(over, under), "ft", f"< {lim:.1f} (1 % of the {length:.0f}-ft move)",
            "reading of 'extremely small': invisible at the scale of Fig. 5, whose axis spans the move "
            "(1 % is about one printed line width)", status, overshoot_ft=over, undershoot_ft=under)
        met["overshoot_ft"], met["undershoot_ft"] = over, under
        span = sum(np.hypot(*mm["delta"]) for mm in moves)
        lim = 0.01 * span
        peak = float(cross.max())
        last_end = moves[-1]["t1"]
        c["lateral_deviation"] = _claim(
            "lateral_deviation", peak, "ft", f"< {lim:.1f} (1 % of the moves)",
            "reading of 'small (as compared to load longitudinal position response)': two orders of magnitude "
            "below the move", FAILS if peak >= lim else HOLDS if reached(last_end) else NOT_REACHED)
        met["cross_track_peak_ft"] = peak
        met["cross_track_final_ft"] = float(cross[-1])
        hold = cfg.mission.end_time_s - last_end
        if hold < STEADY_HOLD_S:
            status, why = NOT_REACHED, (f"the mission ends {hold:.0f} s after its last move; steady state needs a "
                                        f"hold of {STEADY_HOLD_S:.0f} s or more (examples/paper_mission_hold.yaml)")
        else:
            status = (HOLDS if cross[-1] < 1.0 else FAILS) if reached(cfg.mission.end_time_s) else NOT_REACHED
            why = "reading of 'vanishes': below 1 ft (a twentieth of the 20-ft container) at the end of the hold"
        c["lateral_deviation_vanishes"] = _claim("lateral_deviation_vanishes", cross[-1], "ft", "< 1", why, status,
                                                 hold_s=hold)
    else:
        for key in ("tracking_overshoot", "lateral_deviation", "lateral_deviation_vanishes"):
            c[key] = _claim(key, None, "ft", None, "the mission has no horizontal move", NOT_APPLICABLE)

    # --- peak speed, the paper's mission only
    speed = np.hypot(s["xd4"], s["yd4"]) / KT
    met["peak_load_speed_kt"] = float(speed.max())
    if paper:
        m = moves[0]
        k = int(np.argmax(speed))
        mid = (m["t0"] + m["t1"]) / 2
        in_band = 26.0 * 0.95 <= speed[k] <= 26.0 * 1.05
        at_middle = abs(t[k] - mid) <= 0.1 * (m["t1"] - m["t0"])
        status = HOLDS if in_band and at_middle else FAILS
        if not reached(m["t1"]):
            status = NOT_REACHED
        c["peak_load_speed"] = _claim(
            "peak_load_speed", speed[k], "kt", "24.7 to 27.3, within 10 s of the middle of the move",
            "the paper's '~26 kt' read as +-5 %; 'at the middle' as within 10 % of the phase", status,
            at_time_s=float(t[k]), middle_s=mid)
    else:
        c["peak_load_speed"] = _claim("peak_load_speed", speed.max(), "kt", None,
                                      "a figure of the paper's own move (2250 ft in 100 s)", NOT_APPLICABLE)

    # --- vertical tracking, separations, attitudes
    eh = np.abs(s["y_z4"] - s["yc_z4"])

    def whole_mission(ok):  # claims "during the entire mission": a miss counts at once
        return (HOLDS if ok else FAILS) if complete else (FAILS if not ok else NOT_REACHED)
    c["vertical_tracking"] = _claim("vertical_tracking", eh.max(), "ft", "< 0.5",
                                    "reading of 'almost exact': 2 % of the paper's 25-ft lift", whole_mission(eh.max() < 0.5))
    met["height_error_max_ft"] = float(eh.max())
    sep = {k: float(np.abs(s[f"y_{k}"] - s[f"yc_{k}"]).max()) for k in ("dx", "dy", "dz")}
    worst_sep = max(sep.values())
    c["separations"] = _claim("separations", worst_sep, "ft", "< 1",
                              "reading of 'tight tolerance, which ensures safety': 1 % of the 107-ft bar",
                              whole_mission(worst_sep < 1.0), per_loop_ft=sep)
    met.update({f"separation_{k}_error_max_ft": v for k, v in sep.items()})
    att = max(np.abs(s[k]).max() for k in ("phi1", "theta1", "phi2", "theta2"))
    kp = setup.gains["K_P"][list(signals.HEADINGS)]
    if np.all(kp > 0):
        yaw = max(np.abs(s["psi1"] - s["yc_psi1"]).max(), np.abs(s["psi2"] - s["yc_psi2"]).max())
        yaw_what = "heading error from the Eq. 60 command"
    else:  # Table 3's K_P = 0 on psi: headings are only damped; judged as Fig. 10 shows them
        yaw = max(np.abs(s["psi1"] - s["psi1"][0]).max(), np.abs(s["psi2"] - s["psi2"][0]).max())
        yaw_what = "yaw excursion from the trim heading"
    peak = max(att, yaw)
    c["attitudes"] = _claim("attitudes", peak, "deg", "< 10",
                            "reading of 'small': the small-angle range (sin x = x within 1.5 %)",
                            whole_mission(peak < 10.0), roll_pitch_peak_deg=float(att), yaw_deg=float(yaw),
                            yaw_measure=yaw_what)
    met["attitude_peak_deg"], met["yaw_peak_deg"] = float(att), float(yaw)

    # --- controls within limits
    lo, hi = (np.degrees(v) for v in setup.limits)
    margins = {}
    for i in (1, 2):
        for k, name in enumerate(signals.CONTROL_NAMES):
            u = s[f"{name}_{i}"]
            margins[f"{name}_{i}"] = float(min(u.min() - lo[k], hi[k] - u.max()))
    sat = np.any(np.vstack([s[f"sat_{cn}"] for cn in signals.CONTROLS]) != 0, axis=0)
    sat_steps = int(np.count_nonzero(sat))
    m_min = min(margins.values())
    c["controls_within_limits"] = _claim("controls_within_limits", m_min, "deg", "> 0 and no step at a limit",
                                         "the paper's words (its Table 2 limits)", whole_mission(m_min > 0 and sat_steps == 0),
                                         per_control_margin_deg=margins, saturated_steps=sat_steps)
    met["control_margin_min_deg"], met["saturated_steps"] = m_min, sat_steps
    met["saturated_time_s"] = sat_steps * setup.dt

    # --- tensions
    T = {i: s[f"T{i}"] for i in (1, 2, 3, 4)}
    coll = s["theta0_1"] + s["theta0_2"]
    if heights:
        corr = []
        for g in heights:
            w = (t >= g.t0) & (t <= g.t0 + g.duration)
            if np.count_nonzero(w) > 3 and np.std(coll[w]) > 0 and np.std(T[1][w] + T[2][w]) > 0:
                corr.append(float(np.corrcoef(coll[w], T[1][w] + T[2][w])[0, 1]))
        last = max(g.t0 + g.duration for g in heights)
        if not corr:
            status, value = NOT_REACHED, None
        else:
            value = min(corr)
            status = HOLDS if value > 0.9 and reached(last) else FAILS if value <= 0.9 else NOT_REACHED
        c["tension_follows_collective"] = _claim(
            "tension_follows_collective", value, "-", "> 0.9 (correlation of T1 + T2 with the collectives)",
            "reading of 'follows ... very closely'", status, per_phase=corr)
    else:
        c["tension_follows_collective"] = _claim("tension_follows_collective", None, "-", None,
                                                 "the mission has no vertical command phase", NOT_APPLICABLE)
    if moves:
        w = (t >= moves[0]["t0"]) & (t <= moves[-1]["t1"])
        if w.any():
            dev = max(float(np.abs(T[1][w] + T[2][w] - (T[1][0] + T[2][0])).max() / (T[1][0] + T[2][0])),
                      float(np.abs(T[3][w] + T[4][w] - (T[3][0] + T[4][0])).max() / (T[3][0] + T[4][0])))
            status = ((HOLDS if dev < 0.02 else FAILS) if reached(moves[-1]["t1"])
                      else (FAILS if dev >= 0.02 else NOT_REACHED))
            met["tension_sum_change_pct"] = 100 * dev
        else:  # stopped before the first move
            dev, status = None, NOT_REACHED
        c["tension_sums_constant"] = _claim("tension_sums_constant", None if dev is None else 100 * dev, "%",
                                            "< 2", "reading of 'approximately constant, close to their initial "
                                            "values'", status)
    else:
        c["tension_sums_constant"] = _claim("tension_sums_constant", None, "%", None,
                                            "the mission has no horizontal move", NOT_APPLICABLE)
    aero = float(np.sqrt(s["ax4_aero"] ** 2 + s["ay4_aero"] ** 2 + s["az4_aero"] ** 2).max() / setup.P["g"])
    c["load_aero_small"] = _claim("load_aero_small", aero, "g", "< 0.05",
                                  "reading of 'negligible compared to the load weight': below 5 % of it",
                                  whole_mission(aero < 0.05))
    met["load_aero_specific_force_peak_g"] = aero
    if paper:
        m = moves[0]
        span = m["t1"] - m["t0"]
        first = (t > m["t0"] + 0.1 * span) & (t < m["t0"] + 0.45 * span)
        second = (t > m["t0"] + 0.55 * span) & (t < m["t1"] - 0.1 * span)
        if first.any() and second.any() and reached(m["t1"]):
            means = {k: (float(np.mean(a[first] - b[first])), float(np.mean(a[second] - b[second])))
                     for k, (a, b) in {"T1_minus_T2": (T[1], T[2]), "T3_minus_T4": (T[3], T[4])}.items()}
            value = min(min(v[0], -v[1]) for v in means.values())
            status = HOLDS if value > 0 else FAILS
        else:
            means, value, status = {}, None, NOT_REACHED
        c["tension_difference_signs"] = _claim(
            "tension_difference_signs", value, "lb", "> 0 (mean in the first half, minus the mean in the second)",
            "the paper's words (the halves taken from 10 % to 45 % and 55 % to 90 % of the move)", status,
            half_means_lb=means)
    else:
        c["tension_difference_signs"] = _claim("tension_difference_signs", None, "lb", None,
                                               "a property of the paper's move and geometry", NOT_APPLICABLE)
    dT = float(np.abs(T[1] - T[2]).max())
    c["tension_difference_bound"] = _claim("tension_difference_bound", dT, "lb", "< 1100",
                                           "the paper's 0.5 ton (1000 lb), +10 % for 'approximately'",
                                           whole_mission(dT < 1100.0))
    met["T1_minus_T2_peak_lb"], met["T3_minus_T4_peak_lb"] = dT, float(np.abs(T[3] - T[4]).max())

    # --- D, the time step
    rank = int(s["rank_D"].min())
    c["D_full_rank"] = _claim("D_full_rank", rank, "-", "8 at every step (numerical rank of the 14 x 8 D)",
                              "the paper's words", whole_mission(rank == signals.NU),
                              sigma_min=float(np.nanmin(s["sigma_min_D"])))
    met["D_rank_min"], met["D_sigma_min"] = rank, float(np.nanmin(s["sigma_min_D"]))
    if cfg.system.cables == "inelastic":
        drift = float(np.sum(s["len_drift"]))
        c["time_step_accuracy"] = _claim(
            "time_step_accuracy", drift, "ft", "< 0.1 (summed over the mission, before the projection)",
            "reading of 'sufficient numerical accuracy': 0.1 % of the 50-ft cables; the sum of each step's "
            "length error bounds what the paper's unstabilized integration accumulates",
            whole_mission(drift < 0.1), time_step_s=setup.dt, per_step_max_ft=float(np.max(s["len_drift"])))
        met["constraint_drift_sum_ft"] = drift
    else:
        c["time_step_accuracy"] = _claim("time_step_accuracy", None, "ft", None,
                                         "elastic cables have no length constraints", NOT_APPLICABLE)

    # --- the project's checks
    moves_total = {ch: sum(g.change for g in segs if g.channel == ch) for ch in ("xbar", "ybar", "height")}
    V = setup.trim.velocity
    tgt = (x0 + moves_total["xbar"] + V[0] * cfg.mission.end_time_s,
           y0 + moves_total["ybar"] + V[1] * cfg.mission.end_time_s, h0 + moves_total["height"])
    ef = math.sqrt((s["x4"][-1] - tgt[0]) ** 2 + (s["y4"][-1] - tgt[1]) ** 2 + (-s["z4"][-1] - tgt[2]) ** 2)
    chk["final_position_error"] = _check(ef, "ft", "< 1", "engineering choice: the load placed within a foot "
                                         "of its target at the end of the mission (the paper states no such claim)",
                                         ef < 1.0 and complete)
    met["final_position_error_ft"] = ef
    if cfg.system.cables == "inelastic":
        le = max(float(np.abs(s[f"len_err_{i}"]).max()) for i in (1, 2, 3, 4))
        chk["cable_length_residual"] = _check(le, "ft", "< 1e-9", "twinlift projects the state onto the cable "
                                              "constraints after each step (twinlift.model.project): rounding only",
                                              le < 1e-9)
        met["cable_length_residual_max_ft"] = le
    smin = float(np.nanmin(s["sigma_min_D"]))
    bound = cfg.mission.failure.min_singular_value
    chk["D_sigma_min"] = _check(smin, "-", f"> {bound:g}", "the run-time check's bound "
                                "(mission.failure.min_singular_value)", smin > bound)
    _disturbance_metrics(met, s, setup)
    from ..aero import ratings
    r = ratings.values()
    peak = max(met["power_peak_hp_1"], met["power_peak_hp_2"])
    chk["power_within_ratings"] = _check(
        peak, "hp", f"< {min(r['transmission_hp'], r['engines_hp']):,.0f} (transmission {r['transmission_hp']:,.0f}, "
        f"engines {r['engines_hp']:,.0f} shp)", "the UH-60A's ratings (twinlift/data/ratings.yaml: the transmission's "
        "is not verified); rotor shaft power by the model's own rotor, before drive-train losses",
        peak < min(r["transmission_hp"], r["engines_hp"]))
    if setup.warnings:
        card["warnings"] = list(setup.warnings)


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
