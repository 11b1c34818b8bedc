"""The ground phases of a flight, found in its series: lift-off, touchdown and the snatch load
(system.ground; docs/mission.md "Pick-up and set-down").

The series' ``phase`` column (twinlift.io.results.PHASES: 0 airborne, 1 on_ground: the ground
carries some of the load) changes at lift-off (1 -> 0) and touchdown (0 -> 1). A change counts when
the new phase then lasts at least DWELL_S (a bounce shorter than that is part of the
transition), at the first step of the new phase.

The snatch load: the peak bridle tension T3 + T4 of a pick-up (from the first step the bridle
carries tension to SNATCH_WINDOW_S after lift-off) over the static bridle tension of the load
hanging at rest (twinlift.model.geometry.static_tensions of the loaded cables, Eq. 59's
statics): snatch_ratio (1 for a lift that never overshoots the static tension).
"""

from __future__ import annotations

import numpy as np

from ..io import results

#: a phase must last this long to count as a change (s; engineering choice: longer than the
#: contact's heave period, 2 pi / 60 rad/s = 0.1 s, shorter than any deliberate pause)
DWELL_S = 0.2
#: the pick-up's window after lift-off for the peak tension (s; engineering choice: ten periods
#: of the load's bounce on stiff cables, about 0.5 s, and a few of the default cables, 1.3 s)
SNATCH_WINDOW_S = 5.0
PHASES = results.PHASES


def transitions(t, phase, dwell: float = DWELL_S) -> list:
    """[(time_s, index, new phase code)] of the phase changes that last at least `dwell` s (or
    to the end of the series)."""
    t, phase = np.asarray(t, float), np.rint(np.asarray(phase, float)).astype(int)
    out, current, k = [], phase[0] if phase.size else 0, 1
    while k < phase.size:
        if phase[k] != current:
            j = k
            while j < phase.size and phase[j] == phase[k]:
                j += 1
            if j == phase.size or t[j - 1] - t[k] >= dwell - 1e-12:
                out.append((float(t[k]), k, int(phase[k])))
                current = phase[k]
            k = j
        else:
            k += 1
    return out


def detect(series, static_bridle_lb: float, weight_lb: float) -> tuple[list, dict]:
    """(events, metrics) of a series (a mapping of columns: t, phase, T1..T4, contact_N,
    load_bottom_ft, zd4; edge units) with the static bridle tension T3 + T4 of the load hanging
    at rest (lb) and the load's weight (lb).

    events: {"kind": "lift_off" | "touchdown", "time_s", ...}: lift_off with the pick-up's peak
    bridle tension (lb), the static one, the snatch ratio and the peak of each cable;
    touchdown with the load's sink rate (ft/s, down) and the peak contact force in the
    following DWELL_S (lb). metrics (the scorecard's, numbers for the campaigns' tables):
    lift_off_s, touchdown_s (the first of each; NaN without), snatch_ratio and
    peak_bridle_tension_lb (the largest over the pick-ups), final_bridle_weight_fraction (the
    bridle's vertical pull at the end over the weight: about 0 at rest on the ground; its
    tensions' sum is an upper bound used here), final_load_bottom_ft (the lowest corner above
    the ground at the end)."""
    t = np.asarray(series["t"], float)
    bridle = np.asarray(series["T3"], float) + np.asarray(series["T4"], float)
    events, lift, touch, ratios, peaks = [], [], [], [], []
    for time_s, k, code in transitions(t, series["phase"]):
        if PHASES[code] == "airborne":
            taut = np.flatnonzero(bridle[:k] <= 0)
            start = int(taut[-1]) + 1 if taut.size else 0
            end = int(np.searchsorted(t, time_s + SNATCH_WINDOW_S, side="right"))
            j = start + int(np.argmax(bridle[start:end]))
            peak = float(bridle[j])
            ratio = peak / static_bridle_lb
            ratios.append(ratio)
            peaks.append(peak)
            lift.append(time_s)
            events.append({"kind": "lift_off", "time_s": time_s, "peak_bridle_tension_lb": peak,
                           "peak_time_s": float(t[j]), "static_bridle_tension_lb": float(static_bridle_lb),
                           "snatch_ratio": ratio,
                           "peak_T3_lb": float(np.max(np.asarray(series["T3"], float)[start:end])),
                           "peak_T4_lb": float(np.max(np.asarray(series["T4"], float)[start:end])),
                           "take_up_s": float(t[start])})
        else:
            end = int(np.searchsorted(t, time_s + DWELL_S, side="right"))
            touch.append(time_s)
            events.append({"kind": "touchdown", "time_s": time_s,
                           "sink_rate_fps": float(np.asarray(series["zd4"], float)[max(k - 1, 0)]),
                           "peak_contact_force_lb": float(np.max(np.asarray(series["contact_N"], float)[k:end]))})
    metrics = {"lift_off_s": lift[0] if lift else float("nan"), "touchdown_s": touch[0] if touch else float("nan"),
               "snatch_ratio": max(ratios) if ratios else float("nan"),
               "peak_bridle_tension_lb": max(peaks) if peaks else float("nan"),
               "final_bridle_weight_fraction": float(bridle[-1] / weight_lb),
               "final_load_bottom_ft": float(np.asarray(series["load_bottom_ft"], float)[-1])}
    return events, metrics


def add_to(card: dict, setup, flight) -> None:
    """Put a ground flight's events (merged into card["events"], sorted by time) and metrics
    (card["metrics"]) into a summary (twinlift.analysis.scorecard.summary)."""
    from ..flight.trim import loaded_lengths
    from ..model import geometry
    P = setup.mission.parameters
    static = geometry.static_tensions(loaded_lengths(P, setup.structure.plant.cables))
    series = {c: flight.data[:, k] for k, c in enumerate(flight.columns)}
    events, metrics = detect(series, float(static[2] + static[3]), P["m4"] * P["g"])
    card["metrics"].update(metrics)
    from ..flight.events import merge
    card["events"] = merge(card.get("events") or [], events)
