"""Closed-loop simulation: one control step as a compiled CasADi function, and two ways to run it.

A step (fixed dt, control held over it):
  1. the controller's rotor state z_c from the lagged control u(t - dt) (Eq. 41), with the
     controller's model (its parameters pc, ac and the air it knows of);
  2. SAS, u_in = u_trim + L d_delta (Eqs. 43-45);
  3. M, r, S of Eq. 38 linearized about the lagged control (design "quasi_steady"; or at
     fixed z_c, design "frozen"); r~ = r + S u_in; D, f* (Eq. 56); v (Eq. 58);
     u_out by least squares (Eq. 57); u = clip(u_in + u_out, limits);
  4. the plant integrated over dt with u held: the paper's scheme or RK4
     (twinlift.flight.integrators), with the plant's own parameters p, a and the air at its
     points; inside the step the rotor state follows the state with the lagged control,
     and with u at the step's end (Eq. 41 with controls held over each step), or, for the
     "physical" plant, with u throughout (Eq. 39);
  5. inelastic cables: projection onto the cable constraints (twinlift.model);
  6. the integral states advance by dt (yc - y).

The step is three compiled parts joined by a small function: the control law (1-3), the
plant's first stage and the rest of its step (4-5), which a cold start compiles in
parallel (twinlift.compiled.Parts).

Inputs of the step (twinlift.signals): s (CARRIED), cmd (COMMAND), air (AIR: the plant's air
velocity at its points, then the air the controller's model assumes), p and pc (multibody
parameters of the plant and of the controller's model), a and ac (aerodynamic data, AERO),
rho (slug/ft^3), c (CTRL), dt (s). Outputs: s_next and out (STEP_OUT). Every number is an
input: a new mass, coefficient, wind or seed never recompiles.

Paths: ``Stepper.run_steps`` calls the compiled step from Python once per step;
``Stepper.run_fused`` runs chunks of many steps inside one compiled call (CasADi mapaccum).
Both evaluate the same step function, so their results agree to rounding.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .. import compiled, signals
from ..control import feedback, sas
from . import integrators
from ..model import equations, system
from ..aero import uh60
from ..errors import InstallationError

NS = signals.CARRIED.size
NCMD = signals.COMMAND.size
NCTRL = signals.CTRL.size
NOUT = signals.STEP_OUT.size
NP, NA, NAIR = system.NP, system.NA, signals.NAIR

#: the step's inputs, in order
STEP_INPUTS = ("s", "cmd", "air", "p", "pc", "a", "ac", "rho", "c", "dt")
#: inputs that change every step (the others are constant over a run)
PER_STEP = ("cmd", "air")
#: inputs that are constant over a run: what depends on them alone is computed once per run
RUN_CONSTANTS = STEP_INPUTS[3:]
#: the length of each step input
STEP_SIZES = {"s": NS, "cmd": NCMD, "air": signals.AIR.size, "p": NP, "pc": NP, "a": NA, "ac": NA, "rho": 1,
              "c": NCTRL, "dt": 1}


def _step_symbols(kind) -> dict:
    """{name: symbol} of the step's inputs (kind ca.SX or ca.MX)."""
    return {n: kind.sym(n, STEP_SIZES[n]) for n in STEP_INPUTS}


def carried_state(plant: system.Plant, x, u, a, rho, air_plant=None) -> np.ndarray:
    """The carried state s (signals.CARRIED) of a run that starts at rest in (x, u): the
    trim's control as the lagged one, zero integral states and, for the dynamic plant, its
    rotor states at rest (system's rotor_rest; zeros for the quasi-steady plant, which
    carries them unchanged). air_plant: the plant's air input at the start (still air if None)."""
    r = np.zeros(signals.NR)
    if plant.dynamic:
        air = system.still_air() if air_plant is None else np.asarray(air_plant, float)
        r = np.array(system.functions(plant)["rotor_rest"](x, u, a, rho, air)).ravel()
    return np.r_[np.asarray(x, float), np.asarray(u, float), np.zeros(signals.NY), r]


def split_outputs(out: np.ndarray) -> dict:
    """Per-step output rows (NOUT x K) -> {name: array (size x K)}."""
    return signals.STEP_OUT.split(out)


DESIGNS = ("quasi_steady", "frozen")
OUTPUT_SETS = ("paper", "attachment")
FLAPPING = ("lagged", "physical")


def step_name(plant: system.Plant, scheme: str, flapping: str, design: str, outputs: str) -> str:
    if plant.dynamic:  # the plant's rotor has its own states: no lagged or physical flapping
        return f"step_{plant.cables}_{scheme}_dynamic_{design}_{outputs}"
    return f"step_{plant.cables}_{scheme}_{flapping}_{design}_{outputs}"


@functools.lru_cache(maxsize=8)
def control_law(design: str = "quasi_steady", outputs: str = "paper", name: str = "control_law",
                options: tuple | None = None, rotor_model: str = "quasi_steady") -> ca.Function:
    """SX function of steps 1-3: (x, u_prev, xi, cmd, air_c, pc, ac, rho, c) -> (u, u_in,
    u_out, d_delta, y, y', v, f*, D, saturated).

    The controller's model has inelastic cables even when the plant's are elastic: with
    elastic cables the load's accelerations do not depend on the controls at once (its rows
    of D vanish: relative degree 4), so the paper's inversion needs the rigid-cable model.

    design "frozen" is the paper's Eq. 41 read literally: S = dr/du with the rotor state
    held at its lagged value. With TM-84281's rotor this loop is unstable at the first
    steps (docs/controller.md): with the flapping frozen, cyclic pitch acts only through
    the aerodynamic shear at the hinges, a quarter turn out of phase with its real effect
    through the flapping, and the step-to-step iteration of the inversion has spectral
    radius 1.49 at the trim. design "quasi_steady" (default) keeps the paper's structure but
    builds r and S from Eq. 38 with Eq. 39 substituted, linearized about the lagged
    control: r + S u = r(u_prev) + dr/du(u_prev) (u - u_prev), flapping response included.

    outputs "paper" are Eq. 50 (y = C1 x1, with the generated grad_x1(E x2)); "attachment"
    replaces the helicopter c.g.s by their attachment points (feedback.hold_outputs),
    for the trim's hold loop. options: the model options of the controller's model
    (system.Plant.options; None: run-time inputs). rotor_model: the plant's; against the
    dynamic rotor the design model is that plant's quasi-steady limit (the steady inflow
    gradient with the moment forcing, uh60.DYNAMIC_STEADY_OPTIONS, as its trim), not the uniform
    inflow a mission's data may say: otherwise the controller would not hold the plant's own trim in forward flight.
    """
    if outputs not in OUTPUT_SETS:
        raise ValueError(f"outputs must be one of {OUTPUT_SETS}, got {outputs!r}")
    if design not in DESIGNS:
        raise ValueError(f"design must be one of {DESIGNS}, got {design!r}")
    law_plant = system.Plant(cables="inelastic", options=options, rotor_model=rotor_model)
    f = system.functions(law_plant)
    x = ca.SX.sym("x", signals.NX)
    u_prev = ca.SX.sym("u_prev", signals.NU)
    xi = ca.SX.sym("xi", signals.NY)
    cmd = ca.SX.sym("cmd", NCMD)
    air_c = ca.SX.sym("air_c", NAIR)
    pc = ca.SX.sym("pc", NP)
    ac = ca.SX.sym("ac", NA)
    rho = ca.SX.sym("rho")
    c = ca.SX.sym("c", NCTRL)
    k = signals.CTRL.unpack(c)
    if design == "frozen":
        z = f["rotor_state"](x, u_prev, ac, rho, air_c)
        M, r0, S = f["affine"](x, z, pc, ac, rho, air_c)
    else:
        M, r0, S = f["affine_qs"](x, u_prev, pc, ac, rho, air_c)
    L, _ = uh60.mixing(system.aero_tables(law_plant.aero(ac))[0])
    R = system.body_rotations(x[:signals.NX1])
    u_in, dd = sas.u_in(x, R[0], R[1], k["sas_trim"], k["u_trim"], L, k["sas_gains"], k["sas_authority"])
    r_tilde = r0 + ca.mtimes(S, u_in)
    y_out = None if outputs == "paper" else feedback.hold_outputs(x[:signals.NX1], pc)
    y, ydot, D, fstar = feedback.feedback_terms(x, M, r_tilde, S, y_out)
    cm = signals.COMMAND.unpack(cmd)
    v = feedback.outer_loop(y, ydot, xi, cm["yc"], cm["ycd"], cm["ycdd"], k["K_P"], k["K_D"], k["K_I"],
                              k["swing"], x[signals.X1.index("psi3")])
    u_out = feedback.least_squares(D, v - fstar, k["weights"])
    u_raw = u_in + u_out
    u = ca.fmin(ca.fmax(u_raw, k["u_min"]), k["u_max"])
    sat = ca.if_else(u_raw < k["u_min"], -1, 0) + ca.if_else(u_raw > k["u_max"], 1, 0)
    return ca.Function(name, [x, u_prev, xi, cmd, air_c, pc, ac, rho, c],
                       [u, u_in, u_out, dd, y, ydot, v, fstar, D, sat],
                       ["x", "u_prev", "xi", "cmd", "air_c", "pc", "ac", "rho", "c"],
                       ["u", "u_in", "u_out", "d_delta", "y", "ydot", "v", "fstar", "D", "sat"])


def _plant_symbols():
    return (ca.SX.sym("x", signals.NX), ca.SX.sym("u", signals.NU), ca.SX.sym("u_prev", signals.NU),
            ca.SX.sym("air", NAIR), ca.SX.sym("p", NP), ca.SX.sym("a", NA), ca.SX.sym("rho"))


def _rotor(f, flapping, u, u_prev, a, rho, air):
    """The plant's rotor state at a stage (Eq. 41): at time t + tau dt it follows
    u(t + tau dt - dt), the previous step's control until the end of the step and this
    step's at its end (controls held over each step); Eq. 39 ("physical"): it follows u."""
    def rotor(xs, tau):
        if flapping == "lagged" and tau < 1.0:
            return f["rotor_state"](xs, u_prev, a, rho, air)
        return f["rotor_state"](xs, u, a, rho, air)
    return rotor


def plant_first_stage(plant: system.Plant, flapping: str = "lagged", name: str = "plant_first") -> ca.Function:
    """SX function of the plant at the step's start: (x, u, u_prev, air, p, a, rho) ->
    (x2', T, flapping, load aerodynamic force, cable-length error, rotor powers): the
    integrator's first stage and the outputs recorded for the step. The dynamic plant
    (plant.rotor_model) takes the rotor states r as one more input and gives r' too."""
    if flapping not in FLAPPING:
        raise ValueError(f"flapping must be one of {FLAPPING}, got {flapping!r}")
    if plant.dynamic:
        return _dynamic_first_stage(plant, name)
    f = system.functions(plant)
    x, u, u_prev, air, p, a, rho = _plant_symbols()
    z0 = _rotor(f, flapping, u, u_prev, a, rho, air)(x, 0.0)
    x2dot0, T = f["accel"](x, u, z0, p, a, rho, air)
    w, power = f["wrench"](x, u, z0, a, rho, air)
    len_err = equations.fn("length_error")(x[:signals.NX1], p)
    nz = system.NZ
    flap = ca.vertcat(uh60.flapping(z0[:nz]), uh60.flapping(z0[nz:]))
    return ca.Function(name, [x, u, u_prev, air, p, a, rho], [x2dot0, T, flap, w[18:21], len_err, power],
                       ["x", "u", "u_prev", "air", "p", "a", "rho"],
                       ["x2dot", "T", "flapping", "load_aero_force", "length_error", "power"])


def _dynamic_first_stage(plant, name):
    """plant_first_stage of the dynamic plant: (x, u, u_prev, air, p, a, rho, r) -> (x2', T,
    flapping, load aerodynamic force, cable-length error, rotor powers, r'). The rotor follows
    the control held over the step (u); u_prev is not used."""
    f = system.functions(plant)
    x, u, u_prev, air, p, a, rho = _plant_symbols()
    r = ca.SX.sym("r", signals.NR)
    r_dot, z0, hm = f["rotor_dynamics"](x, u, r, a, rho, air)
    x2dot0, T, w, power = f["accel_h"](x, u, z0, hm, p, a, rho, air)
    len_err = equations.fn("length_error")(x[:signals.NX1], p)
    nz = system.NZ
    flap = ca.vertcat(uh60.flapping(z0[:nz]), uh60.flapping(z0[nz:]))
    return ca.Function(name, [x, u, u_prev, air, p, a, rho, r], [x2dot0, T, flap, w[18:21], len_err, power, r_dot],
                       ["x", "u", "u_prev", "air", "p", "a", "rho", "r"],
                       ["x2dot", "T", "flapping", "load_aero_force", "length_error", "power", "r_dot"])


def _dynamic_rest(plant, scheme, name):
    """plant_rest of the dynamic plant: (x, u, u_prev, air, p, a, rho, dt, x2' and r' of the
    first stage, r) -> (x_next, drift, r_next): the rotor states are integrated with the
    velocities (the scheme's second-order part), by the same stages."""
    f = system.functions(plant)
    x, u, u_prev, air, p, a, rho = _plant_symbols()
    dt = ca.SX.sym("dt")
    x2dot0 = ca.SX.sym("x2dot0", signals.NX - signals.NX1)
    r = ca.SX.sym("r", signals.NR)
    r_dot0 = ca.SX.sym("r_dot0", signals.NR)
    n2 = signals.NX - signals.NX1
    x1, x2e = x[:signals.NX1], ca.vertcat(x[signals.NX1:], r)

    def kin(x1_, x2e_):
        return ca.mtimes(equations.fn("E")(x1_), x2e_[:n2])

    def acc(x1_, x2e_, tau):
        if x1_ is x1 and x2e_ is x2e:
            return ca.vertcat(x2dot0, r_dot0)
        xs = ca.vertcat(x1_, x2e_[:n2])
        rs = x2e_[n2:]
        rd, z, hm = f["rotor_dynamics"](xs, u, rs, a, rho, air)
        return ca.vertcat(f["accel_h"](xs, u, z, hm, p, a, rho, air)[0], rd)

    x1n, x2en = integrators.step(kin, acc, x1, x2e, dt, scheme)
    xn = ca.vertcat(x1n, x2en[:n2])
    drift = equations.fn("length_error")(x1n, p)
    if plant.cables == "inelastic":
        xn = equations.projection_function()(xn, p)
    return ca.Function(name, [x, u, u_prev, air, p, a, rho, dt, x2dot0, r_dot0, r], [xn, drift, x2en[n2:]],
                       ["x", "u", "u_prev", "air", "p", "a", "rho", "dt", "x2dot0", "r_dot0", "r"],
                       ["x_next", "drift", "r_next"])


def plant_rest(plant: system.Plant, scheme: str = "paper", flapping: str = "lagged",
               name: str = "plant_rest") -> ca.Function:
    """SX function of the rest of the plant's step: (x, u, u_prev, air, p, a, rho, dt, x2'
    of the first stage) -> (x_next, drift): the other stages of the scheme
    (twinlift.flight.integrators), and, for inelastic cables, the projection onto the constraints
    (twinlift.model); drift is each cable's length error before the projection. The
    dynamic plant: :func:`_dynamic_rest`."""
    if plant.dynamic:
        return _dynamic_rest(plant, scheme, name)
    f = system.functions(plant)
    x, u, u_prev, air, p, a, rho = _plant_symbols()
    dt = ca.SX.sym("dt")
    x2dot0 = ca.SX.sym("x2dot0", signals.NX - signals.NX1)
    rotor = _rotor(f, flapping, u, u_prev, a, rho, air)
    x1, x2 = x[:signals.NX1], x[signals.NX1:]

    def kin(x1_, x2_):
        return ca.mtimes(equations.fn("E")(x1_), x2_)

    def acc(x1_, x2_, tau):
        if x1_ is x1 and x2_ is x2:
            return x2dot0
        xs = ca.vertcat(x1_, x2_)
        return f["accel"](xs, u, rotor(xs, tau), p, a, rho, air)[0]

    x1n, x2n = integrators.step(kin, acc, x1, x2, dt, scheme)
    xn = ca.vertcat(x1n, x2n)
    drift = equations.fn("length_error")(x1n, p)  # what the projection removes (Eqs. 12, 19)
    if plant.cables == "inelastic":
        xn = equations.projection_function()(xn, p)
    return ca.Function(name, [x, u, u_prev, air, p, a, rho, dt, x2dot0], [xn, drift],
                       ["x", "u", "u_prev", "air", "p", "a", "rho", "dt", "x2dot0"], ["x_next", "drift"])


def plant_step(first_f, rest_f, dynamic: bool, x, u, u_prev, air, p, a, rho, dt, r):
    """The plant's step from its two parts (plant_first_stage, plant_rest): ``(x_next, r_next,
    drift, (x2', T, flapping, load aerodynamic force, cable-length error, rotor powers))`` of the
    first stage; the quasi-steady plant carries the rotor states r as they are."""
    if dynamic:
        *first, r_dot0 = first_f(x, u, u_prev, air, p, a, rho, r)
        xn, drift, rn = rest_f(x, u, u_prev, air, p, a, rho, dt, first[0], r_dot0, r)
        return xn, rn, drift, tuple(first)
    first = first_f(x, u, u_prev, air, p, a, rho)
    xn, drift = rest_f(x, u, u_prev, air, p, a, rho, dt, first[0])
    return xn, r, drift, tuple(first)


def _join(law_f, first_f, rest_f, name: str, h_sizes=None, dynamic: bool = False) -> ca.Function:
    """The MX step over its three parts (callables): (s, cmd, air, p, pc, a, ac, rho, c, dt)
    -> (s_next, out); with h_sizes (the hoisted parts of step_parts_hoisted), one more input
    h, the three parts' run-constant values one after the other."""
    sym = _step_symbols(ca.MX)
    s, cmd, air, p, pc, a, ac, rho, c, dt = (sym[n] for n in STEP_INPUTS)
    ins, names = [sym[n] for n in STEP_INPUTS], list(STEP_INPUTS)
    if h_sizes is not None:
        h = ca.MX.sym("h", sum(h_sizes))
        ins.append(h)
        names.append("h")
        cut = np.cumsum([0, *h_sizes])
        hs = [h[int(i):int(j)] for i, j in zip(cut[:-1], cut[1:])]

        def with_h(f, hk):
            return lambda *args: f(*args, hk)
        law_f, first_f, rest_f = (with_h(f, hk) for f, hk in zip((law_f, first_f, rest_f), hs))
    sv = signals.CARRIED.unpack(s)
    x, u_prev, xi, r = sv["x"], sv["u_prev"], sv["xi"], sv["r"]
    ai = signals.AIR.unpack(air)
    u, u_in, u_out, dd, y, ydot, v, fstar, D, sat = law_f(x, u_prev, xi, cmd, ai["controller"], pc, ac, rho, c)
    xn, r, drift, (_, T, flap, f_load, len_err, power) = plant_step(first_f, rest_f, dynamic, x, u, u_prev,
                                                                  ai["plant"], p, a, rho, dt, r)
    yc = signals.COMMAND.unpack(cmd)["yc"]
    s_next = ca.vertcat(xn, u, xi + dt * (yc - y), r)
    out = ca.vertcat(u, u_in, u_out, dd, T, flap, y, ydot, v, fstar, f_load, len_err, sat,
                     ca.reshape(D, -1, 1), power, drift)
    return ca.Function(name, ins, [s_next, out], names, ["s_next", "out"])


def step_parts(plant: system.Plant, scheme: str = "paper", flapping: str = "lagged",
               design: str = "quasi_steady", outputs: str = "paper") -> compiled.Parts:
    """The step as compiled.Parts: the control law, the plant's first stage and the rest of
    its step, joined by glue. Three parts of about 35k, 14k and 17k operations: on two
    cores the largest compiles while the other two follow each other."""
    name = step_name(plant, scheme, flapping, design, outputs)
    # the largest part first: its compiler starts while the others are built
    return compiled.Parts([lambda: control_law(design, outputs, name=f"{name}_law", options=plant.options,
                                               rotor_model=plant.rotor_model),
                           lambda: plant_first_stage(plant, flapping, name=f"{name}_first"),
                           lambda: plant_rest(plant, scheme, flapping, name=f"{name}_rest")],
                          lambda parts: _join(*parts, name, dynamic=plant.dynamic))


def hoist(f: ca.Function) -> tuple[ca.Function, ca.Function]:
    """(core, par) of an SX part f of the step: ``par`` maps f's run constants (the inputs
    named in RUN_CONSTANTS) to h, every subexpression of f that depends on them alone
    (CasADi's extract_parametric, after common-subexpression elimination); ``core`` is f
    with h as one more input: core(inputs, par(constants)) = f(inputs). Such are the
    coefficients of the closed-form flapping (rotor.flapping_system) and anything else
    computed from the data alone, e.g. the Lock number from rho."""
    ins, names = f.sx_in(), f.name_in()
    par_in = [(n, x) for n, x in zip(names, ins) if n in RUN_CONSTANTS]
    ret, syms, vals = ca.extract_parametric(ca.cse(f.call(ins)), [x for _, x in par_in])
    h = ca.vertcat(*syms) if syms else ca.SX(0, 1)
    core = ca.Function(f.name(), [*ins, h], ret, [*names, "h"], f.name_out())
    par = ca.Function(f"{f.name()}_par", [x for _, x in par_in], [ca.vertcat(*vals) if vals else ca.SX(0, 1)],
                      [n for n, _ in par_in], ["h"])
    return core, par


def step_parts_hoisted(plant: system.Plant, scheme: str = "paper", flapping: str = "lagged",
                       design: str = "quasi_steady", outputs: str = "paper"):
    """(parts, par): the step with what depends on the run's constants alone taken out of
    it (:func:`hoist`), computed once per run instead of once per step.

    parts: compiled.Parts of the three hoisted parts, whose glue is the step with one more
    input: (s, cmd, air, p, pc, a, ac, rho, c, dt, h) -> (s_next, out). par: a zero-argument
    callable that builds the function (p, pc, a, ac, rho, c, dt) -> h (from the parts built
    in this process if any, else it builds them)."""
    base = step_parts(plant, scheme, flapping, design, outputs)
    name = step_name(plant, scheme, flapping, design, outputs)
    made = {}

    def split(k, make):
        def build():
            if k not in made:
                made[k] = hoist(make())
            return made[k][0]
        return build
    builders = [split(k, make) for k, make in enumerate(base.parts)]

    def glue(cores):
        return _join(*cores, name, [int(f.size1_in(f.n_in() - 1)) for f in cores], dynamic=plant.dynamic)

    def par() -> ca.Function:
        for b in builders:
            b()
        pars = [made[k][1] for k in range(len(builders))]
        syms = _step_symbols(ca.SX)
        h = ca.vertcat(*[f(*[syms[n] for n in f.name_in()]) for f in pars])
        return ca.Function(f"{name}_par", [syms[n] for n in RUN_CONSTANTS], [h], list(RUN_CONSTANTS), ["h"])
    return compiled.Parts(builders, glue), par


def step_function(plant: system.Plant, scheme: str = "paper", flapping: str = "lagged",
                  design: str = "quasi_steady", outputs: str = "paper") -> ca.Function:
    """The control step as one CasADi function (CasADi's VM): (s, cmd, air, p, pc, a, ac,
    rho, c, dt) -> (s_next, out)."""
    parts = step_parts(plant, scheme, flapping, design, outputs)
    return parts.glue(parts.functions())


@dataclass
class Stepper:
    """A compiled control step and its fused multi-step form."""

    plant: system.Plant
    scheme: str = "paper"
    flapping: str = "lagged"
    design: str = "quasi_steady"
    outputs: str = "paper"
    chunk: int = 400
    jit: bool = True
    step: object = None  # a step function to use as it is (benchmarks); default: compiled
    #: the step's run constants -> h, when the step takes h (step_parts_hoisted): the
    #: compiled step's; None for a step given as it is or in CasADi's VM (jit False)
    par: object = None
    tiered: bool = False  # a cold compile flies on -O0 while -O1 is built (twinlift.compiled)
    #: other work of the caller done while the step compiles (e.g. the trim), once in any
    #: case; its wall time is then meanwhile_seconds
    meanwhile: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        t0 = time.perf_counter()
        name = step_name(self.plant, self.scheme, self.flapping, self.design, self.outputs)

        # Only the step is compiled; the fused form maps the compiled step over a chunk in
        # CasADi's own loop (mapaccum), so a chunk is one call from Python. A cache hit
        # loads the compiled step without building its graph. What depends on the run's
        # constants alone (par) is computed once per chunk, not once per step.
        parts, par = step_parts_hoisted(self.plant, self.scheme, self.flapping, self.design, self.outputs)
        self.meanwhile_seconds = 0.0

        def meanwhile():
            if self.meanwhile is not None:
                t = time.perf_counter()
                self.meanwhile()
                self.meanwhile_seconds = time.perf_counter() - t
        if self.jit and self.step is None:
            self.step = compiled.compile_cached(name, self.plant.key(), lambda: parts, tiered=self.tiered,
                                                meanwhile=meanwhile)
            # kept beside the step, in CasADi's VM: it runs once per chunk
            self.par = compiled.cached_function(f"{name}_par", self.plant.key(), par)
            if self.par.size1_out(0) != self.step.size1_in(self.step.n_in() - 1):
                raise InstallationError(f"{name}: the compiled step and its run constants in {compiled.cache_dir()} "
                                        "do not fit together; remove that folder and retry")
        else:
            if self.step is None:
                self.step = step_function(self.plant, self.scheme, self.flapping, self.design, self.outputs)
            meanwhile()
        self.meanwhile = None
        # the time the step cost beyond the meanwhile work: about 0 but for a cache miss
        self.compile_seconds = time.perf_counter() - t0 - self.meanwhile_seconds
        K = self.chunk
        ins = {"s": ca.MX.sym("s0", NS), "cmd": ca.MX.sym("cmds", NCMD, K),
               "air": ca.MX.sym("airs", signals.AIR.size, K)}
        const = {n: ca.MX.sym(n, self.step.size1_in(STEP_INPUTS.index(n))) for n in STEP_INPUTS
                 if n not in ins}
        acc = self.step.mapaccum("steps", K, [0], [0])
        args = [ins["s"], ins["cmd"], ins["air"]] + [ca.repmat(const[n], 1, K) for n in RUN_CONSTANTS]
        if self.par is not None:
            args.append(ca.repmat(self.par(*[const[n] for n in RUN_CONSTANTS]), 1, K))
        S, OUT = acc(*args)
        self.fused = ca.Function(f"fused_{name}_{K}", [ins["s"], ins["cmd"], ins["air"]] + [const[n] for n in STEP_INPUTS[3:]],
                                 [S, OUT], ["s0", "cmds", "airs", *STEP_INPUTS[3:]], ["s", "out"])

    def run_steps(self, s0, cmds, airs, *const):
        """Step-by-step path: (states after each step (NS x K), outputs (NOUT x K)).
        const: p, pc, a, ac, rho, c, dt."""
        K = cmds.shape[1]
        S = np.empty((NS, K))
        OUT = np.empty((NOUT, K))
        s = np.asarray(s0, float)
        h = () if self.par is None else (self.par(*const),)
        for j in range(K):
            s_next, out = self.step(s, cmds[:, j], airs[:, j], *const, *h)
            s = np.array(s_next).ravel()
            S[:, j] = s
            OUT[:, j] = np.array(out).ravel()
        return S, OUT

    def run_fused(self, s0, cmds, airs, *const):
        """Fused path: whole chunks in one compiled call (the last chunk padded).

        The fused function is called through CasADi's Function.buffer() on preallocated
        arrays: no conversion of arguments and results, no allocation per call."""
        if not hasattr(self, "_buffer"):
            self._buffer = _Buffered(self.fused)
        b = self._buffer
        K = cmds.shape[1]
        S = np.empty((NS, K))
        OUT = np.empty((NOUT, K))
        s_in, cmd_in, air_in, *const_in = b.ins
        s_out, o_out = b.outs
        s_in[:, 0] = s0
        for buf, val in zip(const_in, const):
            buf[:, 0] = np.asarray(val, float).ravel()
        for j0 in range(0, K, self.chunk):
            n = min(self.chunk, K - j0)
            cmd_in[:, :n] = cmds[:, j0:j0 + n]
            air_in[:, :n] = airs[:, j0:j0 + n]
            if n < self.chunk:
                cmd_in[:, n:] = cmds[:, j0 + n - 1:j0 + n]
                air_in[:, n:] = airs[:, j0 + n - 1:j0 + n]
            b.evaluate()
            S[:, j0:j0 + n] = s_out[:, :n]
            OUT[:, j0:j0 + n] = o_out[:, :n]
            s_in[:, 0] = s_out[:, n - 1]
        return S, OUT


class _Buffered:
    """A CasADi Function bound to preallocated (column-major) numpy inputs and outputs."""

    def __init__(self, f: ca.Function):
        self.f = f
        self.buffer, self._eval = f.buffer()
        self.ins = [np.zeros(f.size_in(i), order="F") for i in range(f.n_in())]
        self.outs = [np.zeros(f.size_out(i), order="F") for i in range(f.n_out())]
        for i, a in enumerate(self.ins):
            self.buffer.set_arg(i, memoryview(a.reshape(-1, order="F")))
        for i, a in enumerate(self.outs):
            self.buffer.set_res(i, memoryview(a.reshape(-1, order="F")))

    def evaluate(self) -> None:
        self._eval()
        if self.buffer.ret() != 0:
            raise RuntimeError(f"{self.f.name()} failed (status {self.buffer.ret()})")
