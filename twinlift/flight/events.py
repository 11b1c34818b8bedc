"""Events of a flight (mission.events): engine failures, cable breaks and the load's release,
as a component of the step with named signals; and the run's list of events (summary.json
``events``).

The component. A step of a structure with events (twinlift.model.structure.Structure.events)
takes one more per-step input, signals.EVENT_INPUTS (8 numbers, 1 = as built):

    engine_n_e  engine e of helicopter n: its share of the rated power (0 once it failed)
    cable_k     cable k: the factor of its stiffness k_k and damping c_k (0 once it broke)

and the plant's parts (twinlift.flight.simulate) use them as numbers, never as branches:

  * the elastic cables' tension (Eq. 29 with its viscous term, T_k = max(0, k_k (|r_k| - l_k)
    + c_k |r_k|')) is computed with k_k cable_k and c_k cable_k (:func:`cable_parameters`):
    a broken cable carries no tension, and the bodies it joined fly on under their own
    loads (the inelastic model's cables are constraints: the schema refuses breaks there);
  * each helicopter's power available (docs/engines.md Eq. 2) is the engines' power times the
    share of its engines running (:func:`engine_shares`: (engine_n_1 + engine_n_2) / 2, each
    engine 1/eng_count of the rated power, two per UH-60A), then the transmission's limit. A
    failed engine's power is gone at once (the engine's spool-down and the pilot's or
    governor's response to the warning are not modelled: an engineering choice, the
    severest case of a sudden failure).

The host side: :class:`Schedule` gives the input for any steps from the mission's events
(set per step, so a change of an event's kind or time recompiles nothing), the series'
columns of the event state (signals.EVENT_COLUMNS) and the run's list of the events that
acted (:meth:`Schedule.record`); :func:`merge` joins lists of event dicts (the injected ones,
events a monitor detects) into one list sorted by time.

An event acts from the first time step that starts at or after its time_s (step j covers
[j dt, (j + 1) dt)); the recorded time_s is that step's start.
"""

from __future__ import annotations

import math

import numpy as np

from .. import signals
from ..errors import ConfigError

N_INPUTS = len(signals.EVENT_INPUTS)


# ---------------------------------------------------------------- the component (in the step)

def cable_parameters(p, ev):
    """The plant's multibody parameters p (signals.PARAMS order, CasADi) with each cable's
    stiffness and damping (signals.ELASTIC_ONLY: k1..k4, c1..c4) times its factor cable_k of
    the events' input ev (signals.EVENT_INPUTS)."""
    import casadi as ca
    rows = [p[i] for i in range(p.shape[0])]
    for k in (1, 2, 3, 4):
        f = ev[signals.EVENT_INPUTS.index(f"cable_{k}")]
        for name in (f"k{k}", f"c{k}"):
            i = signals.PARAMS.index(name)
            rows[i] = f * rows[i]
    return ca.vertcat(*rows)


def engine_shares(ev) -> tuple:
    """Each helicopter's fraction of its engines running, (n = 1, n = 2), from the events'
    input ev (signals.EVENT_INPUTS): (engine_n_1 + engine_n_2) / 2."""
    i = signals.EVENT_INPUTS.index
    return tuple(0.5 * (ev[i(f"engine_{n}_1")] + ev[i(f"engine_{n}_2")]) for n in (1, 2))


# ---------------------------------------------------------------- the host side

def first_step(time_s: float, dt: float) -> int:
    """The first step that starts at or after time_s (step j starts at j dt)."""
    return int(math.ceil(time_s / dt - 1e-9))


class Schedule:
    """The mission's events as the step's per-step input (signals.EVENT_INPUTS).

    events: the mission file's mission.events (twinlift.config.schema.Event: kind, time_s,
    helicopter, engine, cable; each has targets(), the inputs it sets to 0); dt: the time
    step (s)."""

    def __init__(self, events, dt: float):
        self.dt = float(dt)
        self.events = list(events)
        #: (step it acts from, index in mission.events, the event), in time order
        self.acts = sorted(((first_step(e.time_s, dt), k, e) for k, e in enumerate(self.events)),
                           key=lambda a: (a[0], a[1]))

    def inputs(self, steps) -> np.ndarray:
        """The events' input (N_INPUTS x K) at the steps (indices j, step j starting at j dt)."""
        steps = np.asarray(steps, float).ravel()
        v = np.ones((N_INPUTS, steps.size))
        for j, _, e in self.acts:
            for name in e.targets():
                v[signals.EVENT_INPUTS.index(name), steps >= j] = 0.0
        return v

    @staticmethod
    def columns(inputs: np.ndarray) -> np.ndarray:
        """The series' event columns (signals.EVENT_COLUMNS, 6 x K) of inputs (N_INPUTS x K):
        engines out per helicopter (0, 1 or 2), each cable intact (1) or broken (0)."""
        v = np.asarray(inputs, float)
        i = signals.EVENT_INPUTS.index
        out = [2.0 - v[i(f"engine_{n}_1")] - v[i(f"engine_{n}_2")] for n in (1, 2)]
        out += [v[i(f"cable_{k}")] for k in (1, 2, 3, 4)]
        return np.vstack(out)

    def record(self, flown_steps: int) -> list[dict]:
        """The events that acted in a flight of flown_steps steps, as summary.json lists them:
        {kind, time_s (the start of the step it acted from), its helicopter and engine or
        its cables, requested_time_s (the mission file's, when not on a step), source}."""
        out = []
        for j, k, e in self.acts:
            if j >= flown_steps:
                continue
            d = {"kind": e.kind, "time_s": j * self.dt}
            if e.kind == "engine_failure":
                d.update(helicopter=e.helicopter, engine=e.engine)
            else:
                d["cables"] = [int(n.split("_")[1]) for n in e.targets()]
            if abs(j * self.dt - e.time_s) > 1e-9:
                d["requested_time_s"] = float(e.time_s)
            d["source"] = f"mission.events[{k}]"
            out.append(d)
        return out


def describe(event: dict) -> str:
    """One event dict in words: "engine_failure (helicopter 1, engine 2) at 40.00 s"."""
    what = []
    if "helicopter" in event:
        what.append(f"helicopter {event['helicopter']}")
    if "engine" in event:
        what.append(f"engine {event['engine']}")
    if "cables" in event:
        cables = event["cables"]
        what.append(f"cable{'s' if len(cables) > 1 else ''} {' and '.join(map(str, cables))}")
    return f"{event['kind']}{' (' + ', '.join(what) + ')' if what else ''} at {event['time_s']:.2f} s"


def merge(*lists) -> list[dict]:
    """One list of event dicts from several (each dict with at least kind (str) and time_s
    (float, s)), sorted by time_s; events at the same time keep the order of the lists and
    within each list (a stable sort)."""
    out = []
    for k, events in enumerate(lists):
        for e in events:
            if not isinstance(e, dict) or not isinstance(e.get("kind"), str) or \
                    not isinstance(e.get("time_s"), (int, float)) or not math.isfinite(e["time_s"]):
                raise ConfigError(f"events: expected dicts with kind (str) and time_s (finite, s), got {e!r:.80} "
                                 f"in list {k}")
            out.append(e)
    return sorted(out, key=lambda e: float(e["time_s"]))
