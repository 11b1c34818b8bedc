"""The controller interface: a control law as a component with named signals, compiled into
the fused step with the plant.

A :class:`Controller` is a law written with CasADi symbols: a function ``build(c)`` of an
:class:`Inputs` ``c`` (the signals it may see, by name, internal units: ft, ft/s, rad, rad/s,
s, lb) that returns the eight blade-angle controls by name (signals.CONTROLS: theta0_1, A1s_1,
B1s_1, theta0TR_1, then helicopter 2; rad). A law may declare

- parameters, ``c.parameter(name, default, shape)``: its numbers (gains, weights); they are an
  input of the compiled step (the control vector's ``parameters`` block), so a change of a
  number never recompiles;
- states of its own, ``c.state(name, initial)`` and ``c.update(name, next_value)``
  (integrators, filters, observers: discrete, advanced once per step of dt), carried in the
  step's s after the paper's blocks (simulate.carried_layout).

The step clips the law's controls to the blade-angle limits (the plant's actuator limits,
mission file ``system.limits_deg``). The compiled step is cached under the law's key: its
kind, name and the sha256 of its source file (a law importing helpers from other files is
keyed by its own file only: edit the law's file, or pass ``source=``, to rebuild).

The paper's law (kind "paper") is not built through this module: it is
twinlift.flight.simulate.control_law as it always was, so its runs are byte-identical.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import inspect
import re
import sys
from pathlib import Path

import casadi as ca
import numpy as np

from .. import signals
from ..errors import ConfigError

#: the blocks of a non-paper law's control vector after the paper's (signals.CTRL: SAS gains
#: and authority, limits, trim controls, Table 3 or the mission's gains): the trim state and
#: the time step, then the law's parameters
EXTRA_BLOCKS = (("x_trim", signals.NX), ("dt", 1))


class Named:
    """Named entries of a CasADi column: ``n["x4"]`` one entry, ``n[["x1", "x2"]]`` a column,
    ``n.vector`` the whole; ``n.names`` their names in order."""

    def __init__(self, vector, names):
        self.vector, self.names = vector, tuple(names)
        self._ix = {k: i for i, k in enumerate(self.names)}

    def __getitem__(self, key):
        if isinstance(key, str):
            try:
                return self.vector[self._ix[key]]
            except KeyError:
                raise KeyError(f"{key!r}: not a signal here (names: {', '.join(self.names[:8])}, ...)") from None
        return ca.vertcat(*[self[k] for k in key])


class Inputs:
    """What a law sees, as CasADi SX symbols (internal units; z down):

    x          the measured state of the four bodies (signals.STATE: x1 ... r4; ft, rad, ft/s, rad/s)
    u_prev     the control applied over the previous step (signals.CONTROLS, rad)
    y, ydot    the outputs of Eq. 50 and their rates, from the measured state (signals.OUTPUTS)
    yc, ycd, ycdd  the commands and their first two rates (Eqs. 60-62)
    xi         the integral of yc - y since the start (carried by the step; unit s times y's)
    x_trim, u_trim  the trim state and controls (the mission's initial condition)
    u_sas      the trim controls plus the SAS (Eqs. 43-45) at the measured state: the
               paper's inner loop, for a law that keeps it (u = u_sas + its own correction)
    d_delta    the SAS's stick perturbations (in)
    u_min, u_max  the blade-angle limits (rad)
    air        the air the controller may know (atmosphere.controller_knows) at the nominal
               points (signals.AIR's controller block, inertial, ft/s)
    D, fstar   the design model's Eq. 56 terms (14 x 8 and 14) at the measured state:
               y'' = fstar + D (u - u_sas)
    gains      K_P, K_D, K_I of Eq. 58 (mission.gains, Table 3 by default), each Named by output
    weights    the least-squares weights of Eq. 57 (Named by output)
    swing      the swing-damping gains along and across the bar (1/s)
    dt         the step (s)
    carried    the fraction sigma of the load's weight the bridle cables carry, 0 - 1, from
               their stretch (control.ground_phases.supported_fraction, a hook load cell):
               with system.ground the phase signal (0: the load rests on the ground on slack
               cables, 1: it hangs); 1 without a ground. With a ground D and fstar are
               already the ground phases' design model (the load's mass scaled by sigma)
    """

    def __init__(self, terms: dict, ctrl, extra, params, states):
        k = signals.CTRL.unpack(ctrl)
        e = {n: extra[s] for n, s in _EXTRA.items()}
        self.x = Named(terms["x"], signals.STATE)
        self.u_prev = Named(terms["u_prev"], signals.CONTROLS)
        self.y = Named(terms["y"], signals.OUTPUTS)
        self.ydot = Named(terms["ydot"], signals.OUTPUTS)
        cm = terms["cmd"]
        self.yc, self.ycd, self.ycdd = (Named(cm[n], signals.OUTPUTS) for n in ("yc", "ycd", "ycdd"))
        self.xi = Named(terms["xi"], signals.OUTPUTS)
        self.x_trim = Named(e["x_trim"], signals.STATE)
        self.u_trim = Named(k["u_trim"], signals.CONTROLS)
        self.u_sas = Named(terms["u_in"], signals.CONTROLS)
        self.d_delta = terms["d_delta"]
        self.u_min, self.u_max = Named(k["u_min"], signals.CONTROLS), Named(k["u_max"], signals.CONTROLS)
        self.air = Named(terms["air_c"], signals.AIR.names[signals.AIR.slice("controller")])
        self.D, self.fstar = terms["D"], terms["fstar"]
        self.gains = {n: Named(k[n], signals.OUTPUTS) for n in ("K_P", "K_D", "K_I")}
        self.weights = Named(k["weights"], signals.OUTPUTS)
        self.swing = k["swing"]
        self.dt = e["dt"]
        self.carried = terms.get("carried", 1.0)
        self._params, self._states = params, states
        self._updates: dict = {}

    def parameter(self, name: str, default=0.0, shape=None):
        """A number of the law (a scalar, or an array of `shape`), an input of the compiled
        step; `default` until the mission (mission.controller.parameters) or
        Controller.with_parameters sets it."""
        return self._params.declare(name, default, shape)

    def state(self, name: str, initial=0.0):
        """A state of the law (scalar), carried from step to step; its value at the start is
        `initial`. Give its next value with :meth:`update` (else it stays constant)."""
        return self._states.declare(name, initial)

    def update(self, name: str, value) -> None:
        """The value of the state `name` at the next step."""
        if name not in self._states.names:
            raise ConfigError(f"update({name!r}): no such state (declare it with state({name!r}))")
        self._updates[name] = value


class _Declared:
    """The parameters or states a law declares while it is built, in order."""

    def __init__(self, kind: str):
        self.kind = kind
        self.names: list[str] = []
        self.shapes: dict = {}
        self.defaults: dict = {}
        self.symbol = None      # the SX column of all of them (after the dry build)
        self._used = 0

    def declare(self, name, default, shape=None):
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z_]\w*", name):
            raise ConfigError(f"{self.kind} name: expected an identifier, got {name!r}")
        if name in self.shapes:
            raise ConfigError(f"{self.kind} {name!r} declared twice")
        d = np.asarray(default, float)
        shape = tuple(shape) if shape is not None else d.shape
        if len(shape) > 2:
            raise ConfigError(f"{self.kind} {name!r}: expected a scalar, vector or matrix, got shape {shape}")
        d = np.broadcast_to(d, shape).astype(float)
        n = int(np.prod(shape)) if shape else 1
        self.names.append(name)
        self.shapes[name], self.defaults[name] = shape, d
        if self.symbol is None:
            s = ca.SX.sym(name, *(shape if len(shape) == 2 else (n, 1)))
        else:
            col = self.symbol[self._used:self._used + n]
            s = ca.reshape(col, *(shape if len(shape) == 2 else (n, 1)))
        self._used += n
        return s[0] if not shape else s

    @property
    def size(self) -> int:
        return int(sum(int(np.prod(self.shapes[n])) if self.shapes[n] else 1 for n in self.names))

    def pack(self, values: dict | None = None) -> np.ndarray:
        """Column-major numbers of every declaration ((values or defaults)."""
        values = values or {}
        out = []
        for n in self.names:
            v = np.broadcast_to(np.asarray(values.get(n, self.defaults[n]), float), self.shapes[n])
            out.append(np.asarray(v, float).reshape(-1, order="F"))
        return np.concatenate(out) if out else np.zeros(0)


_EXTRA = {}
_start = 0
for _n, _size in EXTRA_BLOCKS:
    _EXTRA[_n] = slice(_start, _start + _size)
    _start += _size
NEXTRA = _start


def _source_hash(law, source) -> str:
    if source is not None:
        text = source.encode() if isinstance(source, str) else bytes(source)
    else:
        try:
            text = Path(inspect.getsourcefile(law)).read_bytes()
        except (TypeError, OSError):
            try:
                text = inspect.getsource(law).encode()
            except (TypeError, OSError):
                raise ConfigError(f"controller law {getattr(law, '__name__', law)!r}: its source cannot be "
                                  "read to key the compile cache; pass source= (its text)") from None
    return hashlib.sha256(text).hexdigest()


class Controller:
    """A control law for twinlift.Mission.run and Mission.with_controller (module docstring).

    law: build(c: Inputs) -> {control name: expression} (the eight of signals.CONTROLS, or
    ``{"u": 8-vector}``; optional "v": a 14-vector recorded as the series' v). kind: "custom"
    (a user's law) or "lqr" (twinlift.control.lqr). name: for messages and the compiled
    step's name. parameters: {name: value} for the law's declared parameters (else their
    defaults). source: the text whose sha256 keys the compile cache (default: the law's file).

    Two controllers are equal when their laws are (kind, name, source hash): the numbers
    are inputs, never part of the key."""

    def __init__(self, law, *, kind: str = "custom", name: str | None = None, parameters: dict | None = None,
                 source=None, origin: str | None = None):
        if not callable(law):
            raise ConfigError(f"Controller: expected a callable build(c) returning the eight controls, got "
                              f"{type(law).__name__}")
        self.law, self.kind = law, kind
        self.name = name or getattr(law, "__name__", "law")
        self.origin = origin or f"{getattr(law, '__module__', '?')}:{self.name}"
        self.sha = _source_hash(law, source)
        self.values = dict(parameters or {})
        self._layout = None
        self.layout()          # a law that cannot be built fails here, in one line
        self._check_values()

    # identity: the law, not its numbers
    def key(self) -> str:
        return f"{self.kind}:{self.name}:{self.sha[:20]}"

    def ident(self) -> str:
        """A C identifier for the compiled step's name."""
        return f"{self.kind}_{re.sub(r'[^A-Za-z0-9]', '_', self.name)[:24]}_{self.sha[:10]}"

    def __eq__(self, other):
        return isinstance(other, Controller) and other.key() == self.key()

    def __hash__(self):
        return hash(self.key())

    def __repr__(self):
        return f"Controller({self.kind}: {self.origin}, parameters {', '.join(self.layout()[0].names) or 'none'})"

    def with_parameters(self, **values) -> "Controller":
        """The same law with some parameters set (nothing recompiles)."""
        c = object.__new__(Controller)
        c.__dict__.update(self.__dict__)
        c.values = {**self.values, **values}
        c._check_values()
        return c

    # what the law declares, found by building it once on fresh symbols
    def layout(self):
        """(parameters, states): the law's declarations (_Declared)."""
        if self._layout is None:
            params, states = _Declared("parameter"), _Declared("state")
            t = _dry_terms()
            u, _, nxt = _build(self, t, ca.SX.sym("c", signals.CTRL.size), ca.SX.sym("e", NEXTRA), params, states)
            self._reads_carried = bool(ca.depends_on(ca.vertcat(u, nxt), t["carried"]))
            self._layout = (params, states)
        return self._layout

    @property
    def reads_carried(self) -> bool:
        """Whether the law's controls or next states depend on ``c.carried`` (the ground
        phases' signal, Inputs): a law that does not cannot fly trim.load_on_ground."""
        self.layout()
        return self._reads_carried

    def _check_values(self):
        if not self.values:
            return
        names = self.layout()[0].names
        from ..errors import suggest
        for n in self.values:
            if n not in names:
                hint = suggest(n, names)
                raise ConfigError(f"mission.controller.parameters.{n}: not a parameter of the law {self.origin} "
                                  f"({', '.join(names) or 'it declares none'})" + (f"; did you mean {hint!r}?" if hint else ""))

    def vector(self, ctrl, x_trim, dt) -> np.ndarray:
        """The law's control vector: the paper's (signals.CTRL), the trim state, dt, then
        its parameters' numbers."""
        params, _ = self.layout()
        return np.r_[np.asarray(ctrl, float), np.asarray(x_trim, float), float(dt), params.pack(self.values)]

    def initial_states(self) -> np.ndarray:
        return self.layout()[1].pack()

    @property
    def n_parameters(self) -> int:
        return self.layout()[0].size

    @property
    def n_states(self) -> int:
        return self.layout()[1].size


def _dry_terms() -> dict:
    """Symbols standing for the step's signals (a dry build only counts declarations)."""
    nm = {"x": signals.NX, "u_prev": signals.NU, "y": signals.NY, "ydot": signals.NY, "xi": signals.NY,
          "u_in": signals.NU, "d_delta": signals.NU, "air_c": signals.NAIR, "fstar": signals.NY}
    t = {k: ca.SX.sym(k, n) for k, n in nm.items()}
    t["D"] = ca.SX.sym("D", signals.NY, signals.NU)
    t["carried"] = ca.SX.sym("carried")
    t["cmd"] = signals.COMMAND.unpack(ca.SX.sym("cmd", signals.COMMAND.size))
    return t


def _build(ctl: Controller, terms, ctrl, extra, params, states):
    """Call the law on the signals; (u (8), v (14), next states)."""
    c = Inputs(terms, ctrl, extra, params, states)
    try:
        out = ctl.law(c)
    except ConfigError:
        raise
    except Exception as exc:  # a user's law: say whose and what, in one line
        raise ConfigError(f"controller law {ctl.origin}: building it failed: {type(exc).__name__}: "
                          f"{' '.join(str(exc).split())[:300]}") from None
    if not isinstance(out, dict):
        raise ConfigError(f"controller law {ctl.origin}: expected a mapping of the controls "
                          f"({', '.join(signals.CONTROLS)}), got {type(out).__name__}")
    if "u" in out:
        u = ca.vertcat(out["u"])
        if u.shape != (signals.NU, 1):
            raise ConfigError(f"controller law {ctl.origin}: 'u': expected 8 controls, got shape {u.shape}")
    else:
        missing = [n for n in signals.CONTROLS if n not in out]
        if missing:
            raise ConfigError(f"controller law {ctl.origin}: the controls {', '.join(missing)} are missing "
                              f"(expected {', '.join(signals.CONTROLS)}, rad)")
        u = ca.vertcat(*[out[n] for n in signals.CONTROLS])
    unknown = [n for n in out if n not in (*signals.CONTROLS, "u", "v")]
    if unknown:
        raise ConfigError(f"controller law {ctl.origin}: {', '.join(map(repr, unknown))}: not a control "
                          f"(expected {', '.join(signals.CONTROLS)}; 'v' optional)")
    v = ca.vertcat(out["v"]) if "v" in out else ca.SX.zeros(signals.NY)
    nxt = [c._updates.get(n, states.symbol[i] if states.symbol is not None else 0)
           for i, n in enumerate(states.names)]
    return u, v, (ca.vertcat(*nxt) if nxt else ca.SX(0, 1))


def law_function(structure, terms_of, name: str) -> ca.Function:
    """SX function of a non-paper law in the step: the inputs of simulate.control_law and the
    law's states cs -> the outputs of control_law and cs_next. terms_of(x, u_prev, air_c, pc,
    ac, rho, k) gives the design-model terms (simulate.design_terms)."""
    ctl = structure.controller
    params0, states0 = ctl.layout()
    x = ca.SX.sym("x", signals.NX)
    u_prev = ca.SX.sym("u_prev", signals.NU)
    xi = ca.SX.sym("xi", signals.NY)
    cmd = ca.SX.sym("cmd", signals.COMMAND.size)
    air_c = ca.SX.sym("air_c", signals.NAIR)
    pc = ca.SX.sym("pc", len(signals.PARAMS))
    from ..model import system
    ac = ca.SX.sym("ac", system.NA)
    rho = ca.SX.sym("rho")
    nc = signals.CTRL.size + NEXTRA + params0.size
    c = ca.SX.sym("c", nc)
    cs = ca.SX.sym("cs", states0.size)
    ctrl, extra = c[:signals.CTRL.size], c[signals.CTRL.size:signals.CTRL.size + NEXTRA]
    params, states = _Declared("parameter"), _Declared("state")
    params.symbol, states.symbol = c[signals.CTRL.size + NEXTRA:], cs
    k = signals.CTRL.unpack(ctrl)
    t = terms_of(x, u_prev, air_c, pc, ac, rho, k)
    t.update(x=x, u_prev=u_prev, xi=xi, cmd=signals.COMMAND.unpack(cmd), air_c=air_c)
    u_raw, v, cs_next = _build(ctl, t, ctrl, extra, params, states)
    if params.names != params0.names or states.names != states0.names:
        raise ConfigError(f"controller law {ctl.origin}: it declares other parameters or states on a second "
                          "build (a law must declare the same ones every time)")
    u = ca.fmin(ca.fmax(u_raw, k["u_min"]), k["u_max"])
    sat = ca.if_else(u_raw < k["u_min"], -1, 0) + ca.if_else(u_raw > k["u_max"], 1, 0)
    u_in = t["u_in"]
    return ca.Function(name, [x, u_prev, xi, cmd, air_c, pc, ac, rho, c, cs],
                       [u, u_in, u_raw - u_in, t["d_delta"], t["y"], t["ydot"], v, t["fstar"], t["D"], sat, cs_next],
                       ["x", "u_prev", "xi", "cmd", "air_c", "controller_parameters", "controller_aero", "rho",
                        "control_vector", "controller_states"],
                       ["u", "u_in", "u_out", "d_delta", "y", "ydot", "v", "fstar", "D", "sat", "controller_states_next"])


# ------------------------------------------------------------------ a law named in a mission file

def load_law(ref: str, base: Path | None = None):
    """The function named by a mission file's mission.controller.law: ``file.py:function``
    (relative to `base`, the mission file's folder) or ``package.module:function``;
    (function, its source file). ConfigError naming what is wrong."""
    where = "mission.controller.law"
    mod_ref, _, fn = ref.rpartition(":")
    if mod_ref.endswith(".py"):
        path = Path(mod_ref)
        if not path.is_absolute() and base is not None:
            path = base / path
        if not path.is_file():
            raise ConfigError(f"{where}: expected a Python file, {path} does not exist")
        modname = f"twinlift_law_{hashlib.sha256(str(path.resolve()).encode()).hexdigest()[:12]}"
        spec = importlib.util.spec_from_file_location(modname, path)
        module = importlib.util.module_from_spec(spec)
        try:
            spec.loader.exec_module(module)
        except Exception as exc:
            raise ConfigError(f"{where}: {path} cannot be imported: {type(exc).__name__}: "
                              f"{' '.join(str(exc).split())[:300]}") from None
        sys.modules.setdefault(modname, module)
    else:
        try:
            module = importlib.import_module(mod_ref)
        except Exception as exc:
            raise ConfigError(f"{where}: the module {mod_ref!r} cannot be imported: {type(exc).__name__}: "
                              f"{' '.join(str(exc).split())[:300]}") from None
        path = Path(getattr(module, "__file__", "") or "")
    law = getattr(module, fn, None)
    if not callable(law):
        raise ConfigError(f"{where}: {mod_ref} has no function {fn!r}")
    return law, path
