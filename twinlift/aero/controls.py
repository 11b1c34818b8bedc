"""UH-60A cockpit controls: mixing, pitch bias actuator, stabilator schedule, limits (``uh60-model.md`` 5.5, 7).

Blade angles ``u = (theta0, A1s, B1s, theta0TR)`` (rad; paper Eq. 36) from stick inches
``delta = (delta_c, delta_e, delta_a, delta_p)`` (paper Eq. 45, ``u = L delta + b``), with
TM-85890's gains and mechanical mixing (Tables 1-2 as transcribed by coasho/DecisionDRLTest):

    theta0   = C5 + C6 delta_c
    A1s      = CK2 (delta_a - 0.16 delta_c + 1.3 q)
    B1s      = CK1 (-delta_e + 0.164 delta_c + 0.5746 delta_p + 0.88 p + delta_PBA)
    theta0TR = C7 + C8 (delta_p - 0.2889 delta_c)

Senses (TM-84281/85890): ``delta_c`` from full down, + up (10 in travel); ``delta_e``
longitudinal from centre, **+ aft**; ``delta_a`` lateral, + right; ``delta_p`` pedal, + right.
``delta_PBA`` is the pitch bias actuator's stick-equivalent input (in, + forward), which moves
the swashplate without moving the stick. ``p, q`` (rad/s) enter through the rate cross-feeds.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .. import vocabulary
from . import frames as fr


def mixing(P):
    """``(L, b)`` of paper Eq. 45, ``u = L delta + b`` (rad/in, rad), without rate and PBA terms.

    Rows ``(theta0, A1s, B1s, theta0TR)``, columns ``(delta_c, delta_e, delta_a, delta_p)``.
    Numbers give numpy arrays; CasADi symbols among the values give CasADi matrices (the
    compiled closed loop takes the UH-60 data as run-time inputs).
    """
    keys = ("ck1", "ck2", "c6", "c8", "mix_coll_lat", "mix_coll_long", "mix_ped_long", "mix_coll_ped", "c5", "c7")
    symbolic = any(isinstance(P[k], (ca.SX, ca.MX)) for k in keys)
    get = (lambda k: P[k]) if symbolic else (lambda k: float(P[k]))
    ck1, ck2, c6, c8 = (get(k) for k in ("ck1", "ck2", "c6", "c8"))
    rows = [[c6, 0.0, 0.0, 0.0],
            [ck2 * get("mix_coll_lat"), 0.0, ck2, 0.0],
            [ck1 * get("mix_coll_long"), -ck1, 0.0, ck1 * get("mix_ped_long")],
            [c8 * get("mix_coll_ped"), 0.0, 0.0, c8]]
    bias = [get("c5"), 0.0, 0.0, get("c7")]
    if symbolic:
        kind = ca.MX if any(isinstance(P[k], ca.MX) for k in keys) else ca.SX
        return kind(ca.vertcat(*[ca.horzcat(*r) for r in rows])), kind(ca.vertcat(*bias))
    return np.array(rows), np.array(bias)


def _rate_and_pba_offset(P, pba_in, p, q):
    """Blade-angle offset (rad) of the PBA input and the rate cross-feeds."""
    return np.array([
        0.0,
        float(P["ck2"]) * float(P["xfeed_q_lat"]) * q,
        float(P["ck1"]) * (float(P["xfeed_p_long"]) * p + pba_in),
        0.0,
    ])


def stick_to_blade(delta, P, pba_in=0.0, p=0.0, q=0.0):
    """Blade angles ``u`` (rad) from stick inches ``delta``; ``pba_in`` in (+ forward), rates rad/s."""
    L, b = mixing(P)
    return L @ np.asarray(delta, dtype=float) + b + _rate_and_pba_offset(P, pba_in, p, q)


def blade_to_stick(u, P, pba_in=0.0, p=0.0, q=0.0):
    """Stick inches ``delta = (delta_c, delta_e, delta_a, delta_p)`` that give blade angles ``u`` (rad)."""
    L, b = mixing(P)
    return np.linalg.solve(L, np.asarray(u, dtype=float) - b - _rate_and_pba_offset(P, pba_in, p, q))


def pba_steady(theta, q, airspeed_kt, P):
    """Steady pitch-bias-actuator input (in, + forward stick equivalent), TM-85890 Fig. 11.

    Command (% of actuator) ``c = -0.375 clip(theta_deg, +-20) - 0.13125 clip(q_deg/s, +-34.5)
    + 0.0525 clip(V - 80, 0, 100) - 4.9``, limited to +-15 %; input ``-0.1 c`` in. At steady state
    the 10/(s+10) actuator and its 3 %/s rate limit have settled. ``theta`` rad, ``q`` rad/s.
    Works on floats and CasADi expressions.
    """
    th = fr.clip(theta / fr.DEG, -P["pba_theta_lim_deg"], P["pba_theta_lim_deg"])
    qd = fr.clip(q / fr.DEG, -P["pba_q_lim_dps"], P["pba_q_lim_dps"])
    vv = fr.clip(airspeed_kt - P["pba_v0_kt"], 0.0, P["pba_v_span_kt"])
    cmd = P["pba_theta"] * th + P["pba_q"] * qd + P["pba_v"] * vv + P["pba_bias_pct"]
    return -P["pba_in_per_pct"] * fr.clip(cmd, -P["pba_lim_pct"], P["pba_lim_pct"])


def stabilator_incidence(airspeed_kt, collective_in, q, P):
    """Steady stabilator incidence (rad, + trailing edge down), TM-85890 Fig. 10.

    ``i = 42 + 0.16 q_deg/s - Pi50 (0.67 + 0.003286 (C1 + C2)) - 0.1119 clip(V - 80, 0, 67)``,
    ``Pi50 = clip(V - 30, 0, 50)``, ``C1 = clip(70 - coll%, 0, 20)``, ``C2 = clip(50 - coll%, 0, 50)``,
    limited to [-8, 39] deg. Quasi-steady: the servo and rate limit have settled. The
    lateral-acceleration term is left out (zero in steady straight flight; the sources disagree on
    its units, [REF] 5.5). ``airspeed_kt`` kt, ``collective_in`` in, ``q`` rad/s.
    """
    coll_pct = 100.0 * collective_in / P["collective_travel_in"]
    pi50 = fr.clip(airspeed_kt - P["hs_sched_v0_kt"], 0.0, P["hs_sched_v_span_kt"])
    c1 = fr.clip(P["hs_sched_c1_ref_pct"] - coll_pct, 0.0, P["hs_sched_c1_span_pct"])
    c2 = fr.clip(P["hs_sched_c2_ref_pct"] - coll_pct, 0.0, P["hs_sched_c2_span_pct"])
    hi = fr.clip(airspeed_kt - P["hs_sched_hi_kt"], 0.0, P["hs_sched_hi_span_kt"])
    cmd = (P["hs_sched_bias_deg"] + P["hs_sched_q"] * q / fr.DEG
           - pi50 * (P["hs_sched_coll0"] + P["hs_sched_coll1"] * (c1 + c2))
           + P["hs_sched_hi_gain"] * hi)
    return fr.clip(cmd, P["hs_inc_min_deg"], P["hs_inc_max_deg"]) * fr.DEG


def collective_stick(theta0, P):
    """Collective stick (in from full down) of root collective ``theta0`` (rad)."""
    return (theta0 - P["c5"]) / P["c6"]


def control_limits(P):
    """Blade-angle limits ``(lo, hi)`` (rad, numpy) of ``(theta0, A1s, B1s, theta0TR)``, paper Table 2."""
    lim = vocabulary.blade_limits_deg(P)
    lo = np.array([v[0] for v in lim.values()], dtype=float)
    hi = np.array([v[1] for v in lim.values()], dtype=float)
    return lo * fr.DEG, hi * fr.DEG
