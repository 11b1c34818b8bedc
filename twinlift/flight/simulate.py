"""Closed-loop simulation: one control step as a compiled CasADi function, and two ways to run it.

A step (fixed dt, control held over it):
  1. the controller's rotor state z_c from the lagged control u(t - dt) (Eq. 41), with the
     controller's model (its controller_parameters, controller_aero and the air it knows of);
  2. SAS, u_in = u_trim + L d_delta (Eqs. 43-45);
  3. M, r, S of Eq. 38 linearized about the lagged control (controller_rotor "quasi_steady";
     or at fixed z_c, controller_rotor "frozen"); r~ = r + S u_in; D, f* (Eq. 56); v (Eq. 58);
     u_out by least squares (Eq. 57); u = clip(u_in + u_out, limits);
  4. the plant integrated over dt with u held: the integrator "paper" or "rk4"
     (twinlift.flight.integrators), with the plant's own parameters and aerodynamic data and
     the air at its points; inside the step the rotor state follows the state with the lagged control,
     and with u at the step's end (Eq. 41 with controls held over each step), or, for the
     "physical" plant, with u throughout (Eq. 39);
  5. inelastic cables: projection onto the cable constraints (twinlift.model);
  6. the integral states advance by dt (yc - y).

The step is three compiled parts joined by a small function: the control law (1-3), the
plant's first stage and the rest of its step (4-5), which a cold start compiles in
parallel (twinlift.compiled.Parts).

What the step is built from is a twinlift.model.structure.Structure (cables, rotor model, model
options, integrator, plant flapping, the controller's design model, outputs), passed whole to
every function here; its name() and key() name the compiled step in the compile cache.

Inputs of the step (STEP_INPUTS; twinlift.signals): s (CARRIED), cmd (COMMAND), air (AIR: the
plant's air velocity at its points, then the air the controller's model assumes), and the run
constants (RUN_CONSTANTS, by name): plant_parameters and controller_parameters (the multibody
parameters of the plant and of the controller's model, signals.PARAMS order), plant_aero and
controller_aero (aerodynamic data, AERO), rho (slug/ft^3), control_vector (CTRL), dt (s).
Outputs: s_next and out (STEP_OUT). Every number is an input: a new mass, coefficient, wind or
seed never recompiles.

Paths: ``Stepper.run_steps`` calls the compiled step from Python once per step;
``Stepper.run_fused`` runs chunks of many steps inside one compiled call (CasADi mapaccum).
Both evaluate the same step function, so their results agree to rounding. Both take the run
constants as one vector packed by name (``RUN_CONSTANTS.pack(plant_parameters=..., ...)``,
or a mapping of the same names; a prepared mission's: ``Setup.constants()``).
"""

from __future__ import annotations

import dataclasses
import functools
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .. import compiled, signals
from ..control import feedback, sas
from . import events as event_inputs
from . import integrators
from ..model import drivetrain, equations, system
from ..model.structure import Structure
from ..aero import uh60
from ..errors import InstallationError

NS = signals.CARRIED.size
NCMD = signals.COMMAND.size
NCTRL = signals.CTRL.size
NOUT = signals.STEP_OUT.size
NP, NA, NAIR = system.NP, system.NA, signals.NAIR

#: the step's inputs that are constant over a run, by name: a run's are packed from the
#: fields of the same names of twinlift.flight.mission.Setup (Setup.constants()); what
#: depends on them alone is computed once per run (:func:`hoist`)
RUN_CONSTANTS = signals.Layout([("plant_parameters", NP), ("controller_parameters", NP), ("plant_aero", NA),
                                ("controller_aero", NA), ("rho", 1), ("control_vector", NCTRL), ("dt", 1)])
#: inputs that change every step
PER_STEP = ("cmd", "air")
#: the step's inputs, in order: the carried state, the per-step inputs, the run constants
STEP_INPUTS = ("s", *PER_STEP, *RUN_CONSTANTS.block_names)
#: the length of each step input
STEP_SIZES = {"s": NS, "cmd": NCMD, "air": signals.AIR.size, "sensor": signals.NX,
              **{n: RUN_CONSTANTS.block_size(n) for n in RUN_CONSTANTS.block_names}}


def carried_layout(structure: Structure) -> signals.Layout:
    """The carried state s of a structure's step: signals.CARRIED, then the states of its
    controller's law, if it has any (twinlift.control.interface), then the delay lines of
    the control and of the measurement, if any (twinlift.control.timing: newest first)."""
    from ..control import timing
    ctl = structure.controller
    extra = []
    if ctl is not None and ctl.n_states:
        extra.append(("controller_states", tuple(ctl.layout()[1].names)))
    if structure.control_line is not None:
        extra.append(("control_line", signals.NU * timing.slots(structure.control_line)))
    if structure.sensor_line:
        extra.append(("sensor_line", signals.NX * timing.slots(structure.sensor_line)))
    if not extra:
        return signals.CARRIED
    return signals.Layout([*((n, signals.CARRIED.block_size(n)) for n in signals.CARRIED.block_names), *extra])


def run_constants(structure: Structure) -> signals.Layout:
    """The run constants of a structure's step: RUN_CONSTANTS, whose control_vector is, for a
    law other than the paper's, the paper's (signals.CTRL) then the law's
    (interface.EXTRA_BLOCKS and its parameters)."""
    ctl = structure.controller
    if ctl is None:
        return RUN_CONSTANTS
    from ..control import interface
    n = NCTRL + interface.NEXTRA + ctl.n_parameters
    return signals.Layout([(b, n if b == "control_vector" else RUN_CONSTANTS.block_size(b))
                           for b in RUN_CONSTANTS.block_names])


def extra_inputs(structure: Structure | None) -> tuple:
    """The per-step inputs of a structure's components after the air: "sensor" (the
    measurement error, signals.STATE, internal units: twinlift.control.sensors) when it has
    sensors, "hold" (the control line's flag and delay, twinlift.control.timing) and
    "sensor_hold" (the measurement line's delay) when it has those lines, "events" (the
    engine and cable factors, signals.EVENT_INPUTS: twinlift.flight.events) when it has
    events."""
    if structure is None:
        return ()
    return tuple(n for n, on in (("sensor", structure.sensors), ("hold", structure.control_line is not None),
                                 ("sensor_hold", bool(structure.sensor_line)), ("events", structure.events)) if on)


def step_inputs(structure: Structure | None = None) -> tuple:
    """The step's inputs of a structure: STEP_INPUTS, with the :func:`extra_inputs` after
    the air."""
    extra = extra_inputs(structure)
    if not extra:
        return STEP_INPUTS
    return ("s", *PER_STEP, *extra, *RUN_CONSTANTS.block_names)


def extra_sizes(structure: Structure) -> dict:
    """{name: rows} of the structure's :func:`extra_inputs`."""
    sizes = {"sensor": signals.NX}
    if structure.control_line is not None:
        sizes["hold"] = structure.control_line + 2
    if structure.sensor_line:
        sizes["sensor_hold"] = structure.sensor_line + 1
    sizes["events"] = event_inputs.N_INPUTS
    return {n: sizes[n] for n in extra_inputs(structure)}


def _step_sizes(structure: Structure | None) -> dict:
    if structure is None:
        return STEP_SIZES
    rc = run_constants(structure)
    return {**STEP_SIZES, **extra_sizes(structure), "s": carried_layout(structure).size,
            "control_vector": rc.block_size("control_vector")}


def _step_symbols(kind, structure: Structure | None = None) -> dict:
    """{name: symbol} of the step's inputs (kind ca.SX or ca.MX)."""
    sizes = _step_sizes(structure)
    return {n: kind.sym(n, sizes[n]) for n in step_inputs(structure)}


def carried_state(structure: Structure, x, u, a, rho, air_plant=None) -> np.ndarray:
    """The carried state s (signals.CARRIED) of a run that starts at rest in (x, u): the
    trim's control as the lagged one, zero integral states and, for the dynamic plant, its
    rotor states at rest (system's rotor_rest; zeros for the quasi-steady plant, which
    carries them unchanged); with engines, the drive train in balance at the nominal rotor
    speed (drivetrain.initial_state; zeros without, carried unchanged). a: the plant's aerodynamic data; air_plant: the plant's air
    input at the start (still air if None)."""
    r = np.zeros(signals.NR)
    air = system.still_air() if air_plant is None else np.asarray(air_plant, float)
    if structure.plant.dynamic:
        r = np.array(system.functions(structure.plant)["rotor_rest"](x, u, a, rho, air)).ravel()
    d = np.zeros(signals.ND)
    if structure.plant.drive:  # at the nominal speed, in balance (drivetrain.initial_state)
        f = system.functions(dataclasses.replace(structure.plant, engines="none"))
        z = f["rotor_state"](x, u, a, rho, air)
        power = np.array(f["wrench"](x, u, z, a, rho, air)[1]).ravel()
        d = drivetrain.initial_state(power, system.aero_tables(np.asarray(a, float))[0], rho)
    s = np.r_[np.asarray(x, float), np.asarray(u, float), np.zeros(signals.NY), r, d]
    if structure.controller is not None and structure.controller.n_states:  # the law's own, at their initial values
        s = np.r_[s, structure.controller.initial_states()]
    from ..control import timing
    if structure.control_line is not None:  # the lines hold the trim: the run starts at rest
        s = np.r_[s, np.tile(np.asarray(u, float), timing.slots(structure.control_line))]
    if structure.sensor_line:
        s = np.r_[s, np.tile(np.asarray(x, float), timing.slots(structure.sensor_line))]
    return s


def split_outputs(out: np.ndarray) -> dict:
    """Per-step output rows (NOUT x K) -> {name: array (size x K)}."""
    return signals.STEP_OUT.split(out)


@functools.lru_cache(maxsize=8)
def control_law(structure: Structure = Structure(), name: str = "control_law") -> ca.Function:
    """SX function of steps 1-3: (x, u_prev, xi, cmd, air_c, controller_parameters,
    controller_aero, rho, control_vector) -> (u, u_in, u_out, d_delta, y, y', v, f*, D,
    saturated), for the structure's controller_rotor (the design model), outputs and the
    plant's rotor model and model options.

    The controller's model has inelastic cables even when the plant's are elastic: with
    elastic cables the load's accelerations do not depend on the controls at once (its rows
    of D vanish: relative degree 4), so the paper's inversion needs the rigid-cable model.

    controller_rotor "frozen" is the paper's Eq. 41 read literally: S = dr/du with the rotor state
    held at its lagged value. With TM-84281's rotor this loop is unstable at the first
    steps (docs/controller.md): with the flapping frozen, cyclic pitch acts only through
    the aerodynamic shear at the hinges, a quarter turn out of phase with its real effect
    through the flapping, and the step-to-step iteration of the inversion has spectral
    radius 1.49 at the trim. controller_rotor "quasi_steady" (default) keeps the paper's structure but
    builds r and S from Eq. 38 with Eq. 39 substituted, linearized about the lagged
    control: r + S u = r(u_prev) + dr/du(u_prev) (u - u_prev), flapping response included.

    outputs "paper" are Eq. 50 (y = C1 x1, with the generated grad_x1(E x2)); "attachment"
    replaces the helicopter c.g.s by their attachment points (feedback.hold_outputs),
    for the trim's hold loop. The controller's model has the plant's model options (its
    Plant.options; None: run-time inputs) and rotor model; against the dynamic rotor the
    design model is that plant's quasi-steady limit (uh60.DYNAMIC_STEADY_OPTIONS: the steady inflow gradient with the
    moment forcing, as its trim),
    not the uniform inflow a mission's data may say: otherwise the controller would not hold
    the plant's own trim in forward flight.
    """
    if structure.controller is not None:
        from ..control import interface
        return interface.law_function(structure, design_terms(structure), name)
    terms = design_terms(structure)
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
    t = terms(x, u_prev, air_c, pc, ac, rho, k)
    u_in, dd, y, ydot, D, fstar = (t[n] for n in ("u_in", "d_delta", "y", "ydot", "D", "fstar"))
    cm = signals.COMMAND.unpack(cmd)
    v = feedback.outer_loop(y, ydot, xi, cm["yc"], cm["ycd"], cm["ycdd"], k["K_P"], k["K_D"], k["K_I"],
                              k["swing"], x[signals.X1.index("psi3")])
    u_out = feedback.least_squares(D, v - fstar, k["weights"])
    u_raw = u_in + u_out
    u = ca.fmin(ca.fmax(u_raw, k["u_min"]), k["u_max"])
    sat = ca.if_else(u_raw < k["u_min"], -1, 0) + ca.if_else(u_raw > k["u_max"], 1, 0)
    return ca.Function(name, [x, u_prev, xi, cmd, air_c, pc, ac, rho, c],
                       [u, u_in, u_out, dd, y, ydot, v, fstar, D, sat],
                       ["x", "u_prev", "xi", "cmd", "air_c", "controller_parameters", "controller_aero", "rho",
                        "control_vector"],
                       ["u", "u_in", "u_out", "d_delta", "y", "ydot", "v", "fstar", "D", "sat"])


def design_terms(structure: Structure):
    """The design model's terms at a state, shared by every law: a function (x, u_prev, air_c,
    controller_parameters, controller_aero, rho, k = signals.CTRL unpacked) -> {u_in,
    d_delta (the SAS, Eqs. 43-45), y, ydot (Eqs. 50-51), D, fstar (Eq. 56)} (SX), for the
    structure's controller_rotor, outputs, and the plant's rotor model and options
    (:func:`control_law`), and carried: the fraction sigma of the load's weight the bridle
    carries (control.ground_phases.supported_fraction; 1 without a ground), the ground
    phases' signal for a law built through control.interface (kind robust)."""
    # the design model flies at the nominal rotor speed (engines "none") whatever the plant's
    # and without the ground: on the ground the paper's law has its phases (control.ground_phases)
    law_plant = dataclasses.replace(structure.plant, cables="inelastic", engines="none", ground=False)
    f = system.functions(law_plant)
    ground = structure.plant.ground

    def terms(x, u_prev, air_c, pc, ac, rho, k):
        carried = 1.0      # the bridle's carried fraction sigma: 1 without a ground (the load hangs)
        if ground:
            from ..control import ground_phases
            carried = ground_phases.supported_fraction(x[:signals.NX1], pc)
            p_out, pc = pc, ground_phases.design_parameters(x[:signals.NX1], pc)
        if structure.controller_rotor == "frozen":
            z = f["rotor_state"](x, u_prev, ac, rho, air_c)
            M, r0, S = f["affine"](x, z, pc, ac, rho, air_c)
        else:
            M, r0, S = f["affine_qs"](x, u_prev, pc, ac, rho, air_c)
        L, _ = uh60.mixing(system.aero_tables(system.fold_options(law_plant, ac))[0])
        R = system.body_rotations(x[:signals.NX1])
        u_in, dd = sas.u_in(x, R[0], R[1], k["sas_trim"], k["u_trim"], L, k["sas_gains"], k["sas_authority"])
        r_tilde = r0 + ca.mtimes(S, u_in)
        y_out = None if structure.outputs == "paper" else feedback.hold_outputs(x[:signals.NX1], pc)
        if ground:
            y_out = ground_phases.outputs(x[:signals.NX1], p_out)
        y, ydot, D, fstar = feedback.feedback_terms(x, M, r_tilde, S, y_out)
        return {"u_in": u_in, "d_delta": dd, "y": y, "ydot": ydot, "D": D, "fstar": fstar, "carried": carried}
    return terms


def _plant_symbols():
    return (ca.SX.sym("x", signals.NX), ca.SX.sym("u", signals.NU), ca.SX.sym("u_prev", signals.NU),
            ca.SX.sym("air", NAIR), ca.SX.sym("p", NP), ca.SX.sym("a", NA), ca.SX.sym("rho"))


#: the names of the plant parts' inputs (plant_first_stage, plant_rest: then dt and more)
_PLANT_INPUTS = ["x", "u", "u_prev", "air", "plant_parameters", "plant_aero", "rho"]


def _events(structure: Structure, p):
    """([ev], ["events"], p with the cable factors, the engine shares) of a plant part of a
    structure with events (twinlift.flight.events: ev its last input); ([], [], p, None)
    without."""
    if not structure.events:
        return [], [], p, None
    ev = ca.SX.sym("events", event_inputs.N_INPUTS)
    return [ev], ["events"], event_inputs.cable_parameters(p, ev), event_inputs.engine_shares(ev)


def _rotor(f, flapping, u, u_prev, a, rho, air):
    """The plant's rotor state at a stage (Eq. 41): at time t + tau dt it follows
    u(t + tau dt - dt), the previous step's control until the end of the step and this
    step's at its end (controls held over each step); Eq. 39 ("physical"): it follows u."""
    def rotor(xs, tau):
        if flapping == "lagged" and tau < 1.0:
            return f["rotor_state"](xs, u_prev, a, rho, air)
        return f["rotor_state"](xs, u, a, rho, air)
    return rotor


def plant_first_stage(structure: Structure, name: str = "plant_first") -> ca.Function:
    """SX function of the plant at the step's start: (x, u, u_prev, air, plant_parameters,
    plant_aero, rho) -> (x2', T, flapping, load aerodynamic force, cable-length error, rotor
    powers): the integrator's first stage and the outputs recorded for the step, with the
    structure's plant and plant_flapping. The dynamic plant (plant.rotor_model) takes the
    rotor states r as one more input and gives r' too."""
    plant = structure.plant
    if plant.dynamic:
        return _dynamic_first_stage(structure, name)
    if plant.drive:
        return _drive_first_stage(structure, name)
    f = system.functions(plant)
    x, u, u_prev, air, p0, a, rho = _plant_symbols()
    ev, ev_name, p, _ = _events(structure, p0)
    z0 = _rotor(f, structure.plant_flapping, u, u_prev, a, rho, air)(x, 0.0)
    x2dot0, T = f["accel"](x, u, z0, p, a, rho, air)
    w, power = f["wrench"](x, u, z0, a, rho, air)
    len_err = equations.fn("length_error")(x[:signals.NX1], p)
    nz = system.NZ
    flap = ca.vertcat(uh60.flapping(z0[:nz]), uh60.flapping(z0[nz:]))
    return ca.Function(name, [x, u, u_prev, air, p0, a, rho, *ev], [x2dot0, T, flap, w[18:21], len_err, power],
                       _PLANT_INPUTS + ev_name, ["x2dot", "T", "flapping", "load_aero_force", "length_error", "power"])


def _dynamic_first_stage(structure, name):
    """plant_first_stage of the dynamic plant: (x, u, u_prev, air, plant_parameters, plant_aero,
    rho, r) -> (x2', T,
    flapping, load aerodynamic force, cable-length error, rotor powers, r'). The rotor follows
    the control held over the step (u); u_prev is not used. With events, their input last."""
    f = system.functions(structure.plant)
    x, u, u_prev, air, p0, a, rho = _plant_symbols()
    ev, ev_name, p, _ = _events(structure, p0)
    r = ca.SX.sym("r", signals.NR)
    r_dot, z0, hm = f["rotor_dynamics"](x, u, r, a, rho, air)
    x2dot0, T, w, power = f["accel_h"](x, u, z0, hm, p, a, rho, air)
    len_err = equations.fn("length_error")(x[:signals.NX1], p)
    nz = system.NZ
    flap = ca.vertcat(uh60.flapping(z0[:nz]), uh60.flapping(z0[nz:]))
    return ca.Function(name, [x, u, u_prev, air, p0, a, rho, r, *ev],
                       [x2dot0, T, flap, w[18:21], len_err, power, r_dot], [*_PLANT_INPUTS, "r", *ev_name],
                       ["x2dot", "T", "flapping", "load_aero_force", "length_error", "power", "r_dot"])


def _dynamic_rest(structure, name):
    """plant_rest of the dynamic plant: (x, u, u_prev, air, plant_parameters, plant_aero, rho,
    dt, x2' and r' of the first stage, r) -> (x_next, drift, r_next): the rotor states are
    integrated with the velocities (the integrator's second-order part), by the same stages.
    With events, their input last."""
    plant, integrator = structure.plant, structure.integrator
    f = system.functions(plant)
    x, u, u_prev, air, p0, a, rho = _plant_symbols()
    ev, ev_name, p, _ = _events(structure, p0)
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

    x1n, x2en = integrators.step(kin, acc, x1, x2e, dt, integrator)
    xn = ca.vertcat(x1n, x2en[:n2])
    drift = equations.fn("length_error")(x1n, p)
    if plant.cables == "inelastic":
        xn = equations.projection_function()(xn, p)
    return ca.Function(name, [x, u, u_prev, air, p0, a, rho, dt, x2dot0, r_dot0, r, *ev], [xn, drift, x2en[n2:]],
                       [*_PLANT_INPUTS, "dt", "x2dot0", "r_dot0", "r", *ev_name], ["x_next", "drift", "r_next"])


def _drive_rotor(f, flapping, u, u_prev, a, rho, air):
    """_rotor at the main-rotor speeds omega (2) of the drive train's states."""
    def rotor(xs, tau, om):
        uk = u_prev if flapping == "lagged" and tau < 1.0 else u
        return f["rotor_state_om"](xs, uk, om, a, rho, air)
    return rotor


def _drive_first_stage(structure, name):
    """plant_first_stage of the plant with the rotor speed as a state (plant.engines,
    twinlift.model.drivetrain): (x, u, u_prev, air, plant_parameters, plant_aero, rho, d) ->
    (x2', T, flapping, load aerodynamic force, cable-length error, rotor powers, d', drive):
    d the drive states (signals.DRIVE_STATES), drive its outputs (signals.DRIVE_OUT)."""
    f = system.functions(structure.plant)
    x, u, u_prev, air, p0, a, rho = _plant_symbols()
    ev, ev_name, p, shares = _events(structure, p0)
    d = ca.SX.sym("d", signals.ND)
    om = ca.vertcat(*drivetrain.omega_of(d))
    z0 = _drive_rotor(f, structure.plant_flapping, u, u_prev, a, rho, air)(x, 0.0, om)
    x2dot0, T, w, power = f["accel_om"](x, u, z0, om, p, a, rho, air)
    d_dot, drive = drivetrain.system_derivatives(d, power, system.aero_tables(a)[0], rho, shares)
    len_err = equations.fn("length_error")(x[:signals.NX1], p)
    nz = system.NZ
    flap = ca.vertcat(uh60.flapping(z0[:nz]), uh60.flapping(z0[nz:]))
    return ca.Function(name, [x, u, u_prev, air, p0, a, rho, d, *ev],
                       [x2dot0, T, flap, w[18:21], len_err, power, d_dot, drive], [*_PLANT_INPUTS, "d", *ev_name],
                       ["x2dot", "T", "flapping", "load_aero_force", "length_error", "power", "d_dot", "drive"])


def _drive_rest(structure, name):
    """plant_rest of the plant with the rotor speed as a state: (x, u, u_prev, air,
    plant_parameters, plant_aero, rho, dt, x2' and d' of the first stage, d) -> (x_next,
    drift, d_next): the drive states integrated with the velocities (the integrator's
    second-order part), by the same stages, as the dynamic rotor's states are."""
    plant = structure.plant
    f = system.functions(plant)
    x, u, u_prev, air, p0, a, rho = _plant_symbols()
    ev, ev_name, p, shares = _events(structure, p0)
    dt = ca.SX.sym("dt")
    n2 = signals.NX - signals.NX1
    x2dot0 = ca.SX.sym("x2dot0", n2)
    d = ca.SX.sym("d", signals.ND)
    d_dot0 = ca.SX.sym("d_dot0", signals.ND)
    rotor = _drive_rotor(f, structure.plant_flapping, u, u_prev, a, rho, air)
    P = system.aero_tables(a)[0]
    x1, x2e = x[:signals.NX1], ca.vertcat(x[signals.NX1:], d)

    def kin(x1_, x2e_):
        return ca.mtimes(equations.fn("E")(x1_), x2e_[:n2])

    def acc(x1_, x2e_, tau):
        if x1_ is x1 and x2e_ is x2e:
            return ca.vertcat(x2dot0, d_dot0)
        xs, ds = ca.vertcat(x1_, x2e_[:n2]), x2e_[n2:]
        om = ca.vertcat(*drivetrain.omega_of(ds))
        x2dot, _, _, power = f["accel_om"](xs, u, rotor(xs, tau, om), om, p, a, rho, air)
        return ca.vertcat(x2dot, drivetrain.system_derivatives(ds, power, P, rho, shares)[0])

    x1n, x2en = integrators.step(kin, acc, x1, x2e, dt, structure.integrator)
    xn = ca.vertcat(x1n, x2en[:n2])
    drift = equations.fn("length_error")(x1n, p)
    if plant.cables == "inelastic":
        xn = equations.projection_function()(xn, p)
    return ca.Function(name, [x, u, u_prev, air, p0, a, rho, dt, x2dot0, d_dot0, d, *ev], [xn, drift, x2en[n2:]],
                       [*_PLANT_INPUTS, "dt", "x2dot0", "d_dot0", "d", *ev_name], ["x_next", "drift", "d_next"])


def drive_plant_step(first_f, rest_f, x, u, u_prev, air, p, a, rho, dt, d, *ev):
    """plant_step of the plant with the rotor speed as a state: ``(x_next, d_next, drift,
    first, drive)``, first as plant_step's, drive the drive train's outputs (DRIVE_OUT);
    ev: the events' input of a structure with events."""
    *first, d_dot0, drive = first_f(x, u, u_prev, air, p, a, rho, d, *ev)
    xn, drift, dn = rest_f(x, u, u_prev, air, p, a, rho, dt, first[0], d_dot0, d, *ev)
    return xn, dn, drift, tuple(first), drive


def plant_rest(structure: Structure, name: str = "plant_rest") -> ca.Function:
    """SX function of the rest of the plant's step: (x, u, u_prev, air, plant_parameters,
    plant_aero, rho, dt, x2' of the first stage) -> (x_next, drift): the other stages of the
    structure's integrator (twinlift.flight.integrators), with its plant_flapping, and, for
    inelastic cables, the projection onto the constraints (twinlift.model); drift is each
    cable's length error before the projection. The dynamic plant: :func:`_dynamic_rest`."""
    plant = structure.plant
    if plant.dynamic:
        return _dynamic_rest(structure, name)
    if plant.drive:
        return _drive_rest(structure, name)
    f = system.functions(plant)
    x, u, u_prev, air, p0, a, rho = _plant_symbols()
    ev, ev_name, p, _ = _events(structure, p0)
    dt = ca.SX.sym("dt")
    x2dot0 = ca.SX.sym("x2dot0", signals.NX - signals.NX1)
    rotor = _rotor(f, structure.plant_flapping, u, u_prev, a, rho, air)
    x1, x2 = x[:signals.NX1], x[signals.NX1:]

    def kin(x1_, x2_):
        return ca.mtimes(equations.fn("E")(x1_), x2_)

    def acc(x1_, x2_, tau):
        if x1_ is x1 and x2_ is x2:
            return x2dot0
        xs = ca.vertcat(x1_, x2_)
        return f["accel"](xs, u, rotor(xs, tau), p, a, rho, air)[0]

    x1n, x2n = integrators.step(kin, acc, x1, x2, dt, structure.integrator)
    xn = ca.vertcat(x1n, x2n)
    drift = equations.fn("length_error")(x1n, p)  # what the projection removes (Eqs. 12, 19)
    if plant.cables == "inelastic":
        xn = equations.projection_function()(xn, p)
    return ca.Function(name, [x, u, u_prev, air, p0, a, rho, dt, x2dot0, *ev], [xn, drift],
                       [*_PLANT_INPUTS, "dt", "x2dot0", *ev_name], ["x_next", "drift"])


def plant_step(first_f, rest_f, dynamic: bool, x, u, u_prev, air, p, a, rho, dt, r, *ev):
    """The plant's step from its two parts (plant_first_stage, plant_rest): ``(x_next, r_next,
    drift, (x2', T, flapping, load aerodynamic force, cable-length error, rotor powers))`` of the
    first stage; the quasi-steady plant carries the rotor states r as they are. ev: the
    events' input of a structure with events (twinlift.flight.events)."""
    if dynamic:
        *first, r_dot0 = first_f(x, u, u_prev, air, p, a, rho, r, *ev)
        xn, drift, rn = rest_f(x, u, u_prev, air, p, a, rho, dt, first[0], r_dot0, r, *ev)
        return xn, rn, drift, tuple(first)
    first = first_f(x, u, u_prev, air, p, a, rho, *ev)
    xn, drift = rest_f(x, u, u_prev, air, p, a, rho, dt, first[0], *ev)
    return xn, r, drift, tuple(first)


def _join(law_f, first_f, rest_f, name: str, h_sizes=None, dynamic: bool = False,
          structure: Structure | None = None, drive: bool = False) -> ca.Function:
    """The MX step over its three parts (callables): (STEP_INPUTS) -> (s_next, out); with
    h_sizes (the hoisted parts of step_parts_hoisted), one more input h, the three parts'
    run-constant values one after the other. A structure with a law of its own
    (structure.controller): its states follow the paper's blocks in s. drive: the plant has
    the rotor speed as a state (its parts take the drive states, drive_plant_step); else they
    are carried."""
    own = structure is not None and structure.controller is not None
    sensed = structure is not None and structure.sensors
    extra = extra_inputs(structure)
    sym = _step_symbols(ca.MX, structure if own or extra else None)
    s, cmd, air, rho, dt = sym["s"], sym["cmd"], sym["air"], sym["rho"], sym["dt"]
    p, a = sym["plant_parameters"], sym["plant_aero"]
    pc, ac, c = sym["controller_parameters"], sym["controller_aero"], sym["control_vector"]
    inputs = step_inputs(structure if extra else None)
    ins, names = [sym[n] for n in inputs], list(inputs)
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
    carried = carried_layout(structure) if structure is not None else signals.CARRIED
    cv = carried.unpack(s) if carried is not signals.CARRIED else {}
    from ..control import timing
    x_seen, lines_next = x, []
    if "sensor_hold" in extra:  # the measurement's delay line: x_{j-k}
        x_seen, nxt = timing.line(x, cv["sensor_line"], 1.0, sym["sensor_hold"], structure.sensor_line, signals.NX)
        lines_next.append(("sensor_line", nxt))
    x_law = x_seen + sym["sensor"] if sensed else x_seen   # what the law sees: the measured state
    if own:
        cs = cv.get("controller_states", ca.MX(0, 1))
        u, u_in, u_out, dd, y, ydot, v, fstar, D, sat, cs_next = law_f(x_law, u_prev, xi, cmd, ai["controller"], pc,
                                                                       ac, rho, c, cs)
    else:
        u, u_in, u_out, dd, y, ydot, v, fstar, D, sat = law_f(x_law, u_prev, xi, cmd, ai["controller"], pc, ac, rho,
                                                              c)
    if "hold" in extra:  # the control's sample and hold and its delay line: what the plant gets
        hold = sym["hold"]
        u, nxt = timing.line(u, cv["control_line"], hold[0], hold[1:], structure.control_line, signals.NU)
        lines_next.insert(0, ("control_line", nxt))
    d, drive_out = sv["drive"], ca.MX.zeros(len(signals.DRIVE_OUT))
    ev = (sym["events"],) if "events" in extra else ()   # the events' input (twinlift.flight.events)
    if drive:
        xn, d, drift, (_, T, flap, f_load, len_err, power), drive_out = drive_plant_step(
            first_f, rest_f, x, u, u_prev, ai["plant"], p, a, rho, dt, d, *ev)
    else:
        xn, r, drift, (_, T, flap, f_load, len_err, power) = plant_step(first_f, rest_f, dynamic, x, u, u_prev,
                                                                      ai["plant"], p, a, rho, dt, r, *ev)
    yc = signals.COMMAND.unpack(cmd)["yc"]
    s_next = ca.vertcat(xn, u, xi + dt * (yc - y), r, d, *([cs_next] if own else []), *(v_ for _, v_ in lines_next))
    out = ca.vertcat(u, u_in, u_out, dd, T, flap, y, ydot, v, fstar, f_load, len_err, sat,
                     ca.reshape(D, -1, 1), power, drift, drive_out)
    return ca.Function(name, ins, [s_next, out], names, ["s_next", "out"])


def step_parts(structure: Structure) -> compiled.Parts:
    """The step of a structure as compiled.Parts: the control law, the plant's first stage
    and the rest of its step, joined by glue. Three parts of about 35k, 14k and 17k
    operations: on two cores the largest compiles while the other two follow each other."""
    name = structure.name()
    # the largest part first: its compiler starts while the others are built
    return compiled.Parts([lambda: control_law(structure, name=f"{name}_law"),
                           lambda: plant_first_stage(structure, name=f"{name}_first"),
                           lambda: plant_rest(structure, name=f"{name}_rest")],
                          lambda parts: _join(*parts, name, dynamic=structure.plant.dynamic, structure=structure,
                                              drive=structure.plant.drive))


def hoist(f: ca.Function) -> tuple[ca.Function, ca.Function]:
    """(core, par) of an SX part f of the step: ``par`` maps f's run constants (the inputs
    named in RUN_CONSTANTS) to h, every subexpression of f that depends on them alone
    (CasADi's extract_parametric, after common-subexpression elimination); ``core`` is f
    with h as one more input: core(inputs, par(constants)) = f(inputs). Such are the
    coefficients of the closed-form flapping (rotor.flapping_system) and anything else
    computed from the data alone, e.g. the Lock number from rho."""
    ins, names = f.sx_in(), f.name_in()
    par_in = [(n, x) for n, x in zip(names, ins) if n in RUN_CONSTANTS.block_names]
    ret, syms, vals = ca.extract_parametric(ca.cse(f.call(ins)), [x for _, x in par_in])
    h = ca.vertcat(*syms) if syms else ca.SX(0, 1)
    core = ca.Function(f.name(), [*ins, h], ret, [*names, "h"], f.name_out())
    par = ca.Function(f"{f.name()}_par", [x for _, x in par_in], [ca.vertcat(*vals) if vals else ca.SX(0, 1)],
                      [n for n, _ in par_in], ["h"])
    return core, par


def step_parts_hoisted(structure: Structure):
    """(parts, par): the step with what depends on the run's constants alone taken out of
    it (:func:`hoist`), computed once per run instead of once per step.

    parts: compiled.Parts of the three hoisted parts, whose glue is the step with one more
    input: (STEP_INPUTS, h) -> (s_next, out). par: a zero-argument callable that builds the
    function (RUN_CONSTANTS, one input each) -> h (from the parts built in this process if
    any, else it builds them)."""
    base = step_parts(structure)
    name = structure.name()
    made = {}

    def split(k, make):
        def build():
            if k not in made:
                made[k] = hoist(make())
            return made[k][0]
        return build
    builders = [split(k, make) for k, make in enumerate(base.parts)]

    def glue(cores):
        return _join(*cores, name, [int(f.size1_in(f.n_in() - 1)) for f in cores], dynamic=structure.plant.dynamic,
                     structure=structure, drive=structure.plant.drive)

    def par() -> ca.Function:
        for b in builders:
            b()
        pars = [made[k][1] for k in range(len(builders))]
        syms = _step_symbols(ca.SX, structure)
        h = ca.vertcat(*[f(*[syms[n] for n in f.name_in()]) for f in pars])
        names = RUN_CONSTANTS.block_names
        return ca.Function(f"{name}_par", [syms[n] for n in names], [h], list(names), ["h"])
    return compiled.Parts(builders, glue), par


def step_function(structure: Structure) -> ca.Function:
    """The control step of a structure as one CasADi function (CasADi's VM): (STEP_INPUTS)
    -> (s_next, out)."""
    parts = step_parts(structure)
    return parts.glue(parts.functions())


def pack_constants(constants, layout: signals.Layout = RUN_CONSTANTS) -> np.ndarray:
    """The run constants as one vector (RUN_CONSTANTS, or a structure's :func:`run_constants`):
    a packed vector as it is, or a mapping {name: value} of every block by its name."""
    if isinstance(constants, Mapping):
        return layout.pack(**constants)
    k = np.asarray(constants, float).ravel()
    if k.size != layout.size:
        raise ValueError(f"the run constants: expected {layout.size} numbers (RUN_CONSTANTS.pack(...)) "
                         f"or a mapping of {', '.join(layout.block_names)}, got {k.size} numbers")
    return k


#: the Stepper's argument of a per-step input of a component (extra_inputs)
_ARG = {"sensor": "sensors"}


@dataclass
class Stepper:
    """The compiled control step of a structure (twinlift.model.structure.Structure) and
    its fused multi-step form."""

    structure: Structure = field(default_factory=Structure)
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
        if not isinstance(self.structure, Structure):
            raise TypeError(f"Stepper: expected a twinlift.model.structure.Structure, got "
                            f"{type(self.structure).__name__}")
        t0 = time.perf_counter()
        name, key = self.structure.name(), self.structure.key()

        # Only the step is compiled; the fused form maps the compiled step over a chunk in
        # CasADi's own loop (mapaccum), so a chunk is one call from Python. A cache hit
        # loads the compiled step without building its graph. What depends on the run's
        # constants alone (par) is computed once per chunk, not once per step.
        parts, par = step_parts_hoisted(self.structure)
        self.meanwhile_seconds = 0.0

        def meanwhile():
            if self.meanwhile is not None:
                t = time.perf_counter()
                self.meanwhile()
                self.meanwhile_seconds = time.perf_counter() - t
        if self.jit and self.step is None:
            self.step = compiled.compile_cached(name, key, lambda: parts, tiered=self.tiered, meanwhile=meanwhile)
            # kept beside the step, in CasADi's VM: it runs once per chunk
            self.par = compiled.cached_function(f"{name}_par", key, par)
            if self.par.size1_out(0) != self.step.size1_in(self.step.n_in() - 1):
                raise InstallationError(f"{name}: the compiled step and its run constants in {compiled.cache_dir()} "
                                        "do not fit together; remove that folder and retry")
        else:
            if self.step is None:
                self.step = step_function(self.structure)
            meanwhile()
        self.meanwhile = None
        # the time the step cost beyond the meanwhile work: about 0 but for a cache miss
        self.compile_seconds = time.perf_counter() - t0 - self.meanwhile_seconds
        K = self.chunk
        self.carried = carried_layout(self.structure)
        self.run_constants = rc = run_constants(self.structure)
        ns = self.carried.size
        s0, cmds, airs = ca.MX.sym("s0", ns), ca.MX.sym("cmds", NCMD, K), ca.MX.sym("airs", signals.AIR.size, K)
        k = ca.MX.sym("constants", rc.size)
        const = rc.unpack(k)
        names = rc.block_names
        acc = self.step.mapaccum("steps", K, [0], [0])
        self.extra = extra_sizes(self.structure)
        ex = [ca.MX.sym(_ARG.get(n, n), m, K) for n, m in self.extra.items()]
        args = [s0, cmds, airs, *ex] + [ca.repmat(const[n], 1, K) for n in names]
        if self.par is not None:
            args.append(ca.repmat(self.par.call({n: const[n] for n in names})["h"], 1, K))
        S, OUT = acc(*args)
        self.fused = ca.Function(f"fused_{name}_{K}", [s0, cmds, airs, *ex, k], [S, OUT],
                                 ["s0", "cmds", "airs", *(_ARG.get(n, n) for n in self.extra), "constants"],
                                 ["s", "out"])

    def run_steps(self, s0, cmds, airs, constants, sensors=None, hold=None, sensor_hold=None, events=None):
        """Step-by-step path: (states after each step (NS x K), outputs (NOUT x K)).
        constants: the run constants (:func:`pack_constants`: RUN_CONSTANTS packed, or by name);
        sensors: the measurement errors (48 x K) of a structure with sensors; hold,
        sensor_hold: the delay lines' per-step inputs (twinlift.control.timing.Timing.inputs;
        default: a sample every step, no delay); events: the events' input (N x K,
        twinlift.flight.events.Schedule.inputs; default: all engines running, all cables
        intact)."""
        ex = self._extras(cmds.shape[1], sensors=sensors, hold=hold, sensor_hold=sensor_hold, events=events)
        const = self.run_constants.unpack(pack_constants(constants, self.run_constants))
        args = [const[n] for n in self.run_constants.block_names]
        K = cmds.shape[1]
        S = np.empty((self.carried.size, K))
        OUT = np.empty((NOUT, K))
        s = np.asarray(s0, float)
        h = () if self.par is None else (self.par.call(const)["h"],)
        for j in range(K):
            s_next, out = self.step(s, cmds[:, j], airs[:, j], *(e[:, j] for e in ex), *args, *h)
            s = np.array(s_next).ravel()
            S[:, j] = s
            OUT[:, j] = np.array(out).ravel()
        return S, OUT

    def _extras(self, K, **given):
        """The per-step inputs of the structure's components (extra_inputs), in order."""
        out = []
        for n, m in self.extra.items():
            v = given.pop(_ARG.get(n, n))
            if v is None:
                v = np.zeros((m, K))
                if n == "events":  # as built: every engine running, every cable intact
                    v[:] = 1.0
                elif n != "sensor":  # a sample every step, no delay
                    v[0] = 1.0
                    if n == "hold":
                        v[1] = 1.0
            out.append(np.asarray(v, float))
        for n, v in given.items():
            if v is not None:
                raise ValueError(f"{n} given to a step without it ({self.structure.name()})")
        return out

    def run_fused(self, s0, cmds, airs, constants, sensors=None, hold=None, sensor_hold=None, events=None):
        """Fused path: whole chunks in one compiled call (the last chunk padded). constants:
        as for :meth:`run_steps`.

        The fused function is called through CasADi's Function.buffer() on preallocated
        arrays: no conversion of arguments and results, no allocation per call."""
        if not hasattr(self, "_buffer"):
            self._buffer = _Buffered(self.fused)
        b = self._buffer
        K = cmds.shape[1]
        S = np.empty((self.carried.size, K))
        OUT = np.empty((NOUT, K))
        ex = self._extras(K, sensors=sensors, hold=hold, sensor_hold=sensor_hold, events=events)
        s_in, cmd_in, air_in, *ex_in, const_in = b.ins
        s_out, o_out = b.outs
        s_in[:, 0] = s0
        const_in[:, 0] = pack_constants(constants, self.run_constants)
        for j0 in range(0, K, self.chunk):
            n = min(self.chunk, K - j0)
            cmd_in[:, :n] = cmds[:, j0:j0 + n]
            air_in[:, :n] = airs[:, j0:j0 + n]
            for e, e_in in zip(ex, ex_in):
                e_in[:, :n] = e[:, j0:j0 + n]
                e_in[:, n:] = 0.0 if e is ex[0] and "sensor" in self.extra else e[:, j0 + n - 1:j0 + n]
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
