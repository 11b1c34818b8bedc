"""The chunk loop of a flight: a prepared mission flown step by step on the compiled step.

fly(setup) flies a twinlift.flight.mission.Setup chunk by chunk (the fused path by
default; with a kind python law, each chunk sample by sample: twinlift.control.python_law),
streaming rows to sinks, checking each chunk for the run-time failures of
twinlift.flight.monitor, and returns a Flight (the series, complete or not, the failure).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .. import signals
from ..errors import ConfigError, FailureKind, RunFailure
from ..io import results
from ..model import system
from . import simulate
from .monitor import Monitor, singular_values


@dataclass
class Flight:
    data: np.ndarray           # the series, steps x columns (results.columns())
    complete: bool
    failure: RunFailure | None = None
    interrupted: str | None = None
    wall_seconds: float = 0.0
    steps: int = 0
    final_state: np.ndarray | None = None
    extras: dict = field(default_factory=dict)
    #: the series' column names (results.columns(drive))
    columns: tuple = field(default_factory=results.columns)

    def column(self, name: str) -> np.ndarray:
        return self.data[:, self.columns.index(name)]



#: the step loops fly() can use: the fused chunk loop or one call per step (twinlift-sim --path)
PATHS = ("fused", "steps")


def check_arguments(path, sinks, what: str = "fly") -> tuple:
    """The sinks as a tuple, or ConfigError (one line) for a path not in PATHS or a sink
    without a write(rows) method (issue 27 item 16: path="bogus" flew the step loop,
    sinks=[1] ended in an AttributeError after the trim)."""
    if not isinstance(path, str) or path not in PATHS:
        raise ConfigError(f"{what}: path: expected one of {', '.join(map(repr, PATHS))}, got {path!r}")
    try:
        sinks = tuple(sinks)
    except TypeError:
        raise ConfigError(f"{what}: sinks: expected a list of objects with write(rows), "
                          f"got {type(sinks).__name__}") from None
    for k, sink in enumerate(sinks):
        if not callable(getattr(sink, "write", None)):
            raise ConfigError(f"{what}: sinks[{k}]: expected an object with write(rows) (such as "
                              f"twinlift.io.results.CsvWriter), got {type(sink).__name__} {sink!r:.40}")
    return sinks


def fly(setup, sinks=(), path: str = "fused", progress=None, stop_flag=None) -> Flight:
    """Fly a prepared mission (a twinlift.flight.mission.Setup, from Mission.prepare).
    sinks: objects with write(rows) (e.g. results.CsvWriter), fed each chunk's rows;
    progress(t, t_end) (its begin(t0), if it has one, is called when the flight starts);
    stop_flag(): a reason string to stop (interrupt) or None.

    The series has a row per step (the state at the step's start, the control applied over
    it) and, when the run is complete or interrupted, a last row with the state it ended in
    and the control the controller would apply there: a 112-s mission at 0.0125 s has 8,961
    rows, from t = 0 to t = 112 s."""
    sinks = check_arguments(path, sinks)
    st = setup.stepper
    K = st.chunk
    drive = st.structure.plant.drive
    sensed = st.structure.sensors
    evented = setup.events is not None
    grounded = st.structure.plant.ground
    ncols = len(results.columns(drive, sensed, evented, grounded))
    data = np.empty((setup.n_steps + 1, ncols))  # preallocated: no copy at the end
    s = simulate.carried_state(st.structure, setup.trim.x, setup.trim.u, setup.plant_aero, setup.rho,
                               setup.air(np.zeros(1))[signals.AIR.slice("plant"), 0])
    gen = setup.command_generator()
    monitor = Monitor(setup)
    t0 = time.perf_counter()
    if callable(getattr(progress, "begin", None)):
        progress.begin(t0)  # the bar's seconds are this flight's (Flight.wall_seconds)
    failure, interrupted = None, None
    done = 0
    m4 = setup.parameter("m4")
    run = st.run_fused if path == "fused" else st.run_steps
    python_law = None
    if getattr(setup, "python_law", None) is not None:  # kind python: the chunk sample by sample
        from .sampled import SampledFlight as PythonFlight
        python_law = PythonFlight(setup, setup.python_law)
    const = setup.constants()
    system.check_options(st.structure.plant, setup.plant_aero, "the plant's aerodynamic data (setup.plant_aero)")
    system.check_options(st.structure.plant, setup.controller_aero,
                         "the controller's aerodynamic data (setup.controller_aero)")
    last_good, t_good = s[:signals.NX].copy(), 0.0  # the trim: good by construction
    rows = 0

    def chunk(s, t, final=False):
        yc, ycd, ycdd = gen(t)
        airs = setup.air(t)
        steps = np.rint(t / setup.dt)
        sens = {} if not st.structure.sensors else {"sensors": setup.sensors.errors(steps)}
        if setup.timing is not None:
            sens.update(setup.timing.inputs(steps))
        if evented:  # the engines' and cables' factors of these steps (twinlift.flight.events)
            sens["events"] = setup.events.inputs(steps)
        if python_law is not None:
            S, OUT = python_law.run(s, np.vstack([yc, ycd, ycdd]), airs, const, steps, final, **sens)
        else:
            S, OUT = (st.run_steps if final else run)(s, np.vstack([yc, ycd, ycdd]), airs, const, **sens)
        out = simulate.split_outputs(OUT)
        out["sigma_min"], out["rank_D"] = singular_values(out["D"])
        X = np.hstack([s[:, None], S[:, :-1]])  # the state at the start of each step
        if sensed:  # what the law saw: the series' measured_ columns
            delay = 0 if setup.timing is None else setup.timing.sensor_delay
            out["measured"] = setup.sensors.measured(X, steps, st.carried, delay)
        if evented:
            out["events"] = sens["events"]
        if grounded:  # the contact's signals: the series' GROUND_COLS (twinlift.model.contact)
            out["ground"] = ground_rows(X, setup.plant_aero)
        return S, out, X, airs, yc

    while done < setup.n_steps:
        n = min(K, setup.n_steps - done)
        t = (done + np.arange(n)) * setup.dt
        S, out, X, airs, yc = chunk(s, t)
        first, cause, kind = monitor.check(t, X, out, yc)
        if first is not None:
            n = first + 1  # keep the offending step: it shows the problem
            X, t, airs = X[:, :n], t[:n], airs[:, :n]
            out = {k: v[..., :n] for k, v in out.items()}
            yc = yc[:, :n]
        block = results.rows(t, X, out, yc, setup.trim.u, m4, airs, drive, out.get("measured"), out.get("events"),
                             out.get("ground"))
        for sink in sinks:
            sink.write(block)
        data[rows:rows + block.shape[0]] = block
        rows += block.shape[0]
        done += n
        if first is not None:
            if first > 0:
                last_good, t_good = X[:signals.NX, first - 1], float(t[first - 1])
            failure = RunFailure(cause, float(t[-1]), last_good, kind, t_good)
            break
        last_good, t_good = X[:signals.NX, -1], float(t[-1])
        s = S[:, n - 1]
        if progress is not None:
            progress(done * setup.dt, setup.n_steps * setup.dt)
        if stop_flag is not None and done < setup.n_steps:
            interrupted = stop_flag()
            if interrupted:
                break
    if failure is None:
        if not np.all(np.isfinite(s[:signals.NX])):
            failure = RunFailure("non-finite state at the end of the last step (the closed loop diverged)",
                                 done * setup.dt, last_good, FailureKind.NON_FINITE, t_good)
        else:  # the last row: the state the run ended in (t_end, or the interruption)
            t = np.array([done * setup.dt])
            _, out, X, airs, yc = chunk(s, t, final=True)
            block = results.rows(t, X, out, yc, setup.trim.u, m4, airs, drive, out.get("measured"), out.get("events"),
                             out.get("ground"))
            for sink in sinks:
                sink.write(block)
            data[rows:rows + 1] = block
            rows += 1
    return Flight(data=data[:rows], complete=failure is None and not interrupted, failure=failure,
                  interrupted=interrupted, wall_seconds=time.perf_counter() - t0, steps=done,
                  final_state=s, columns=results.columns(drive, sensed, evented, grounded))


def ground_rows(X, a) -> np.ndarray:
    """The GROUND_COLS rows (3 x K) of states X (48+ x K, internal units): the contact's total
    normal force (lb), the load's lowest corner above the ground (ft) and the phase code
    (results.PHASES: 1 on_ground while the ground carries some of the load, N > 0, else 0
    airborne)."""
    from ..model import contact
    f = contact.function().map(X.shape[1])
    g = np.asarray(a, float)[system.AERO.slice("ground")]
    _, _, N, n, h = (np.array(v) for v in f(X[:signals.NX], g))
    return np.vstack([N.ravel(), h.ravel(), (N.ravel() > 0).astype(float)])
