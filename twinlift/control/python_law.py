"""mission.controller kind python: a law written as an ordinary Python function, for prototypes
that cannot be written with CasADi symbols (issue 28), called at the controller's rate.

The user's function ``control(c)`` gets a :class:`Signals` ``c`` of numpy numbers by name
(internal units: ft, ft/s, rad, rad/s, s) and returns the eight blade angles by name
(signals.CONTROLS, rad), or ``{"u": 8 numbers}``; optionally ``"v"`` (14 numbers, recorded as
the step's output v, as a custom law's). It is called at the samples of mission.controller.rate_hz (every
``step rate / rate_hz`` steps from step 0; without rate_hz every step) and its controls are
held until the next sample (sample and hold, twinlift.control.timing).

How it flies without a plant path of its own: the compiled step is that of one custom law
written here, :func:`held`, whose output is its parameters (``u_held``, ``v_held``): the
controls are a parameter block of the law, and a law's parameters are inputs of the compiled
step (the control vector), so a new value of the controls compiles nothing, and neither does
a change of the user's function or of its parameters (the compile cache is keyed by
:func:`held`'s file, not by the user's). twinlift.flight.fly flies the mission chunk by chunk
as for any law; within a chunk twinlift.flight.sampled.SampledFlight runs it sample by sample: at a sample it
evaluates the signals from the carried state, calls the user's function, writes its
controls into the control vector and flies the steps to the next sample in one fused call
(simulate.Stepper.run_fused of a stepper whose chunk is the sample's length). The step
clips the controls to the blade-angle limits and passes them through the mission's delay
line (mission.controller.delay_s) as it does any law's output.

What the function sees (:class:`Signals`) is what a compiled law sees (interface.Inputs),
at the sample: the measured state (with mission.sensors: the same measurement the step's
law would see), the commands, the step's integral xi, the trim, u_prev, the gains, the
limits, the air the controller may know; and, computed only when the function reads one of
them (one evaluation of the compiled step at the sample's state, its outputs kept and its
state discarded), y, ydot (Eq. 50), u_sas and d_delta (the SAS, Eqs. 43-45), D and fstar
(Eq. 56). ``c.state`` is a dict the function keeps from call to call (its integrators,
filters); ``c.parameters`` its numbers (PythonController(parameters=...), or
mission.controller.parameters).

What differs from a compiled law: the series' sas_, out_ and sat_ columns are computed at
every step against the held control (out = held - u_sas of that step); a compiled law's
states advance every step, the function's ``c.state`` at its samples only (its own business:
``c.period`` is the time between samples).
"""

from __future__ import annotations

import inspect

import numpy as np

from .. import signals
from ..errors import ConfigError
from .interface import Controller


def held(c):
    """The compiled law of kind python: its controls are its parameters ``u_held`` (the eight
    blade angles, rad; written before each sample's steps by flight.sampled.SampledFlight) and ``v_held``
    (the step's output v)."""
    return {"u": c.parameter("u_held", 0.0, (signals.NU,)), "v": c.parameter("v_held", 0.0, (signals.NY,))}


_HELD = None


def held_controller() -> Controller:
    """The Controller of :func:`held` (one for every kind python law: one compiled step)."""
    global _HELD
    if _HELD is None:
        _HELD = Controller(held, kind="python", name="held", origin="twinlift.control.python_law:held")
    return _HELD


_INDEX: dict = {}


def _index(names: tuple) -> dict:
    """{name: position} of a tuple of names (kept: a law's signals are a few tuples)."""
    ix = _INDEX.get(names)
    if ix is None:
        ix = _INDEX[names] = {k: i for i, k in enumerate(names)}
    return ix


class Named:
    """Numbers by name: ``n["x4"]`` one, ``n[["x1", "x2"]]`` an array, ``n.vector`` all of
    them (a copy), ``n.names`` their names in order; ``dict(n.items())``."""

    def __init__(self, vector, names):
        self._v = np.asarray(vector, float)
        self.names = tuple(names)
        self._ix = _index(self.names)

    def __getitem__(self, key):
        if isinstance(key, str):
            try:
                return float(self._v[self._ix[key]])
            except KeyError:
                raise KeyError(f"{key!r}: not a signal here (names: {', '.join(self.names[:8])}, ...)") from None
        return np.array([self[k] for k in key])

    @property
    def vector(self) -> np.ndarray:
        return self._v.copy()

    def items(self):
        return ((n, float(self._v[i])) for i, n in enumerate(self.names))

    def __repr__(self):
        return f"Named({', '.join(f'{n}={v:.6g}' for n, v in list(self.items())[:6])}, ...)"


class Signals:
    """What a kind python law sees at a sample (numpy; internal units; z down). The names of
    interface.Inputs:

    t, step, dt, period  the time (s), the step's index, the step (s), the time between samples (s)
    x          the measured state of the four bodies (signals.STATE)
    u_prev     the control applied over the previous step (signals.CONTROLS, rad)
    xi         the integral of yc - y since the start (the step's, signals.OUTPUTS)
    yc, ycd, ycdd  the commands and their rates (signals.OUTPUTS)
    x_trim, u_trim  the trim state and controls
    u_min, u_max   the blade-angle limits (rad)
    air        the air the controller may know (signals.AIR's controller block, ft/s)
    gains      {"K_P", "K_D", "K_I"}: Eq. 58's, each Named by output; weights (Eq. 57); swing (2, 1/s)
    parameters {name: number or array}: the law's numbers
    state      a dict kept from call to call (the law's own)
    y, ydot, u_sas, d_delta, D, fstar   as interface.Inputs, computed when first read
    """

    def __init__(self, *, t, step, dt, period, x, u_prev, xi, cmd, x_trim, u_trim, u_min, u_max, air, k,
                 parameters, state, probe):
        self.t, self.step, self.dt, self.period = float(t), int(step), float(dt), float(period)
        self.x = Named(x, signals.STATE)
        self.u_prev = Named(u_prev, signals.CONTROLS)
        self.xi = Named(xi, signals.OUTPUTS)
        self.yc, self.ycd, self.ycdd = (Named(cmd[n], signals.OUTPUTS) for n in ("yc", "ycd", "ycdd"))
        self.x_trim = Named(x_trim, signals.STATE)
        self.u_trim = Named(u_trim, signals.CONTROLS)
        self.u_min, self.u_max = Named(u_min, signals.CONTROLS), Named(u_max, signals.CONTROLS)
        self.air = Named(air, signals.AIR.names[signals.AIR.slice("controller")])
        self.gains = {n: Named(k[n], signals.OUTPUTS) for n in ("K_P", "K_D", "K_I")}
        self.weights = Named(k["weights"], signals.OUTPUTS)
        self.swing = np.asarray(k["swing"], float).copy()
        self.parameters = parameters
        self.state = state
        self._probe, self._terms = probe, None

    def _term(self, name):
        if self._terms is None:
            self._terms = self._probe()
        return self._terms[name]

    @property
    def y(self) -> Named:
        return self._term("y")

    @property
    def ydot(self) -> Named:
        return self._term("ydot")

    @property
    def u_sas(self) -> Named:
        return self._term("u_sas")

    @property
    def d_delta(self) -> np.ndarray:
        return self._term("d_delta")

    @property
    def D(self) -> np.ndarray:
        return self._term("D")

    @property
    def fstar(self) -> np.ndarray:
        return self._term("fstar")


def _origin(fn) -> str:
    mod = getattr(fn, "__module__", None) or "?"
    return f"{mod}:{getattr(fn, '__name__', 'control')}"


class PythonController:
    """A law as a Python function for Mission.with_controller / Mission.run(controller=...)
    (kind python; module docstring): ``PythonController(control, parameters={...})``.

    control(c: Signals) -> {control name: rad} (the eight of signals.CONTROLS, or {"u": 8
    numbers}; optional "v": 14). parameters: its numbers by name, given to it as
    c.parameters. Its rate is the mission's mission.controller.rate_hz (every step without
    it), as for every kind. Nothing about it is compiled: its compiled step is
    :func:`held_controller`'s."""

    kind = "python"

    def __init__(self, control, *, parameters: dict | None = None, name: str | None = None,
                 origin: str | None = None):
        if not callable(control):
            raise ConfigError(f"PythonController: expected a callable control(c) returning the eight controls, "
                              f"got {type(control).__name__}")
        try:
            inspect.signature(control).bind(None)
        except TypeError:
            raise ConfigError(f"PythonController: {_origin(control)}: expected a function of one argument "
                              "(the signals c)") from None
        except ValueError:  # a builtin without a signature: let it be
            pass
        self.function = control
        self.name = name or getattr(control, "__name__", "control")
        self.origin = origin or _origin(control)
        self.values = {}
        for n, v in (parameters or {}).items():
            if not isinstance(n, str):
                raise ConfigError(f"mission.controller.parameters: expected names, got {n!r}")
            a = np.asarray(v, float)
            if not np.all(np.isfinite(a)):
                raise ConfigError(f"mission.controller.parameters.{n}: expected a finite number, got {v!r}")
            self.values[n] = float(a) if a.ndim == 0 else a
        self.compiled = held_controller()

    def with_parameters(self, **values) -> "PythonController":
        """The same function with some parameters set (nothing compiles)."""
        return PythonController(self.function, parameters={**self.values, **values}, name=self.name,
                                origin=self.origin)

    def __repr__(self):
        return f"PythonController({self.origin}, parameters {', '.join(self.values) or 'none'})"


def returned(out, origin: str, t: float, v_prev) -> tuple[np.ndarray, np.ndarray]:
    """(u (8), v (14)) of what a kind python law returned, or ConfigError in one line naming
    the law: a mapping of the eight controls (signals.CONTROLS, rad) or {"u": 8 numbers},
    optional "v" (14 numbers; else the previous v), every number finite."""
    where = f"controller law {origin} (kind python) at t = {t:.4g} s"
    if not isinstance(out, dict):
        raise ConfigError(f"{where}: expected a mapping of the controls ({', '.join(signals.CONTROLS)}, rad), "
                          f"got {type(out).__name__}")
    unknown = [n for n in out if n not in (*signals.CONTROLS, "u", "v")]
    if unknown:
        from ..errors import suggest
        hint = suggest(str(unknown[0]), signals.CONTROLS)
        raise ConfigError(f"{where}: {', '.join(map(repr, unknown))}: not a control (expected "
                          f"{', '.join(signals.CONTROLS)} or 'u'; 'v' optional)"
                          + (f"; did you mean {hint!r}?" if hint else ""))
    if "u" in out:
        if any(n in out for n in signals.CONTROLS):
            raise ConfigError(f"{where}: expected 'u' or the controls by name, got both")
        u = _numbers(out["u"], signals.NU, f"{where}: 'u'")
    else:
        missing = [n for n in signals.CONTROLS if n not in out]
        if missing:
            raise ConfigError(f"{where}: the controls {', '.join(missing)} are missing "
                              f"(expected {', '.join(signals.CONTROLS)}, rad)")
        u = np.array([_numbers(out[n], 1, f"{where}: {n!r}")[0] for n in signals.CONTROLS])
    v = _numbers(out["v"], signals.NY, f"{where}: 'v'") if "v" in out else np.asarray(v_prev, float)
    return u, v


def _numbers(value, n: int, where: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: expected {'a number' if n == 1 else f'{n} numbers'}, "
                          f"got {type(value).__name__}") from None
    if a.size != n or (n > 1 and a.ndim > 1 and max(a.shape) != n):
        raise ConfigError(f"{where}: expected {'a number' if n == 1 else f'{n} numbers'}, got shape {a.shape}")
    a = a.ravel()
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{where}: expected finite numbers (rad), got {a.tolist() if n > 1 else float(a[0])}")
    return a
