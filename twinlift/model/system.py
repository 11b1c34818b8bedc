"""The full twin-lift system (paper Eqs. 33-41): the multibody model with each body's
aerodynamic wrench, as CasADi functions.

    x1' = E(x1) x2                                   (Eq. 37)
    M(x1) x2' = r(x1, x2, a) + S(x1, x2, a) u        (Eq. 38)
    a = rotor state from the lagged control u(t - dt) (Eqs. 39-41)

u = (theta0, A1s, B1s, theta0TR) of helicopter 1 then helicopter 2 (Eq. 36), rad. The
rotor state z of each helicopter (twinlift.aero.uh60.Z_NAMES: flapping a of Eq. 40 plus
the inflow ratios, profile-drag coefficients and stabilator incidence, everything that is
not affine in u) is computed from the lagged control; for fixed z the wrenches, and so r
and S, are exactly affine in u. The aerodynamic wrenches:
  helicopters: twinlift.aero.uh60 (TM-84281 with TM-85890 data), body-axis loads rotated
               into inertial axes for the force, kept in body axes for the moment;
  bar:         Eq. 32 drag at its c.g., no moment (twinlift.aero.bar);
  load:        the container's quasi-steady loads (twinlift.aero.load).

Air: each body meets the air at its own points (twinlift.signals.AIR_POINTS: per helicopter
the main- and tail-rotor hubs, the fuselage, stabilator and fin; the bar and the load
c.g.s); `air` (36) holds the inertial air velocity at each (ft/s, z down), and each
component's aerodynamics see its velocity relative to that air.

Symbolic inputs: x (48), u (8), z (2 x NZ), p (the multibody parameters), a (the aerodynamic
data, AERO below), rho (air density, slug/ft^3), air (36). Every number is an input: a
change of data never rebuilds or recompiles a function; only the structure does (a
twinlift.model.structure.Plant: cables, rotor model, model options; ``functions(plant)``).
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from . import contact, drivetrain, equations, params as mb_params
from .. import signals
from ..aero import bar, load, uh60

NZ = len(uh60.Z_NAMES)
NU = signals.NU
NP = len(signals.PARAMS)

#: the aerodynamic data vector: UH-60 (twinlift/aero/data/uh60.yaml), load (load.yaml) and
#: bar (bar.yaml) entries in their files' order, then the load's ground contact (ground.yaml,
#: read only by a plant with the ground: structure.Plant.ground)
AERO = signals.Layout([("uh60", tuple(uh60.describe_params())), ("load", tuple(load.load_params())),
                       ("bar", tuple(bar.bar_params())), ("ground", tuple(contact.ground_params()))])
NA = AERO.size
_OPTION_INDEX = {n: AERO.names.index(n) for n in uh60.MODEL_OPTIONS}


def aero_vector(uh60_data: dict | None = None, load_data: dict | None = None,
                bar_data: dict | None = None, ground_data: dict | None = None) -> np.ndarray:
    """The aerodynamic data vector (AERO) from full tables (defaults where None)."""
    parts = {"uh60": uh60_data or uh60.load_params(), "load": load_data or load.load_params(),
             "bar": bar_data or bar.bar_params(), "ground": ground_data or contact.ground_params()}
    return AERO.pack(**{k: [float(parts[k][n]) for n in AERO.names[AERO.slice(k)]] for k in parts})


def aero_tables(a) -> tuple[dict, dict, dict, dict]:
    """(uh60, load, bar, ground) dicts of the entries of an aerodynamic data vector (numbers or symbols)."""
    out = []
    for block, _ in AERO.blocks:
        sl = AERO.slice(block)
        out.append({n: a[sl.start + k] for k, n in enumerate(AERO.names[sl])})
    return tuple(out)


def body_rotations(x1):
    """[R1, R2, R3, R4], each body -> inertial (3x3), from the generated function."""
    R = equations.fn("rotations")(x1)
    return [R[3 * n:3 * n + 3, :] for n in range(4)]


def options_of(a) -> tuple:
    """((name, value), ...) of the UH-60 model options (uh60.MODEL_OPTIONS) in the aerodynamic
    data vector `a` (AERO): what structure.Plant.of folds into a plant."""
    a = np.asarray(a, float).ravel()
    return tuple((n, float(a[_OPTION_INDEX[n]])) for n in uh60.MODEL_OPTIONS)


def fold_options(plant, a):
    """The aerodynamic data vector `a` (symbolic) as the functions of `plant` (a
    structure.Plant) see it: its model options' entries replaced by the plant's values, and
    for the dynamic rotor the entries of its quasi-steady limit (uh60.DYNAMIC_STEADY_OPTIONS: its
    quasi-steady functions are its steady state's); `a` itself when there is nothing to fold."""
    if plant.options is None and not plant.dynamic:
        return a
    b = (ca.MX if isinstance(a, ca.MX) else ca.SX)(a)  # a copy: the caller's symbol stays as it is
    for n, v in plant.options or ():
        b[_OPTION_INDEX[n]] = v
    if plant.dynamic:
        for n, v in uh60.DYNAMIC_STEADY_OPTIONS.items():
            b[_OPTION_INDEX[n]] = v
    return b


def check_options(plant, a, what: str = "the aerodynamic data") -> None:
    """Raise ValueError if the numeric vector `a` has other model options than `plant` (a
    structure.Plant; its functions would silently ignore them)."""
    if plant.options is None:
        return
    a = np.asarray(a, float).ravel()
    wrong = [f"{n} = {a[_OPTION_INDEX[n]]:g} (the plant's: {v:g})" for n, v in plant.options
             if a[_OPTION_INDEX[n]] != v]
    if wrong:
        raise ValueError(f"{what} has other model options than the plant built for them: "
                         f"{'; '.join(wrong)}; build the plant with structure.Plant.of(cables, a)")


def _symbols():
    return (ca.SX.sym("x", signals.NX), ca.SX.sym("u", NU), ca.SX.sym("z", 2 * NZ), ca.SX.sym("p", NP),
            ca.SX.sym("a", NA), ca.SX.sym("rho"), ca.SX.sym("air", signals.NAIR))


def _helicopter_air(n: int, air, R):
    """Body-axis air velocities at helicopter n's five points (uh60.AIR_POINTS)."""
    return [ca.mtimes(R.T, air[signals.air_point(f"{p}_{n + 1}")]) for p in signals.HELI_AIR_POINTS]


def _body_motion(x, n: int):
    """(R_n, body-axis c.g. velocity, body rates) of body n = 0..3."""
    x1, x2 = x[:signals.NX1], x[signals.NX1:]
    R = body_rotations(x1)[n]
    return R, ca.mtimes(R.T, x2[6 * n:6 * n + 3]), x2[6 * n + 3:6 * n + 6]


def _at_speed(P_heli, omega, n: int):
    """Helicopter n's UH-60 data: P_heli, or with its main rotor at omega[n] (the drive
    train's state, twinlift.model.drivetrain) when omega is given."""
    return P_heli if omega is None else drivetrain.at_speed(P_heli, omega[n])


def wrench_expr(x, u, z, a, rho, air, harmonics=None, omega=None):
    """(w (24), power (4)): the aerodynamic force (inertial axes) and moment (body axes) at
    each c.g. for the rotor states z, and the main- and tail-rotor shaft powers of both
    helicopters (ft lb/s). harmonics: (lambda_1s, lambda_1c) of each main rotor (4) when
    its inflow is dynamic (rotor_dynamics_expr); omega: each helicopter's main-rotor speed
    (2, rad/s) when it is a state (else the data's mr_omega)."""
    P_heli, P_load, P_bar, _ = aero_tables(a)
    parts, power = [], []
    for n in range(4):
        R, vb, om = _body_motion(x, n)
        if n < 2:
            wind = _helicopter_air(n, air, R)
            zn, un = z[NZ * n:NZ * (n + 1)], u[4 * n:4 * n + 4]
            hm = None if harmonics is None else (harmonics[2 * n], harmonics[2 * n + 1])
            F, M, p_mr, p_tr = uh60.wrench_and_power(vb, om, un, zn, _at_speed(P_heli, omega, n), rho, wind, hm)
            power += [p_mr, p_tr]
        elif n == 2:
            F, M = bar.force(vb - ca.mtimes(R.T, air[signals.air_point("bar")]), P_bar, rho), ca.SX.zeros(3)
        else:
            F, M = load.wrench(vb - ca.mtimes(R.T, air[signals.air_point("load")]), om, P_load, rho)
        parts += [ca.mtimes(R, F), M]
    return ca.vertcat(*parts), ca.vertcat(*power)


def _helicopters(x, u, a, air, omega=None):
    """For each helicopter n = 0, 1: (its body-axis c.g. velocity, body rates, controls, the
    UH-60 data of `a` (at its rotor speed omega[n] when given), the body-axis air velocities
    at its five points)."""
    P_heli = aero_tables(a)[0]
    for n in range(2):
        R, vb, om = _body_motion(x, n)
        yield vb, om, u[4 * n:4 * n + 4], _at_speed(P_heli, omega, n), _helicopter_air(n, air, R)


def rotor_state_expr(x, u, a, rho, air, omega=None):
    """z (2 NZ): rotor state of both helicopters for the controls u (Eq. 39/41); omega: the
    main-rotor speeds (2, rad/s) when they are states."""
    return ca.vertcat(*[uh60.rotor_state(vb, om, un, P, rho, w)
                        for vb, om, un, P, w in _helicopters(x, u, a, air, omega)])


def rotor_dynamics_expr(x, u, r, a, rho, air):
    """(r' (NR), z (2 NZ), harmonics (4)) of the dynamic main rotors (uh60.main_rotor_dynamics)
    for the rotor states r (signals.ROTOR_STATES): their derivatives, the rotor state for
    wrench_expr and the inflow harmonics (lambda_1s, lambda_1c) of each helicopter."""
    k = len(uh60.ROTOR_DYNAMIC_STATES)
    rd, zs, hm = [], [], []
    for n, (vb, om, un, P, w) in enumerate(_helicopters(x, u, a, air)):
        rn = r[k * n:k * (n + 1)]
        d, zn = uh60.main_rotor_dynamics(vb, om, un, rn, P, rho, w)
        rd.append(d)
        zs.append(zn)
        hm += [rn[1], rn[2]]
    return ca.vertcat(*rd), ca.vertcat(*zs), ca.vertcat(*hm)


def rotor_rest_expr(x, u, a, rho, air):
    """r (NR): the dynamic rotors' states at rest in the flight state (x, u) (the inflow and
    flapping of their steady state, uh60.rotor_dynamic_state): the initial r of a run."""
    return ca.vertcat(*[uh60.rotor_dynamic_state(vb, om, un, P, rho, w)
                        for vb, om, un, P, w in _helicopters(x, u, a, air)])


class _Functions:
    """The system's functions for one plant, each built on first use (a compiled closed
    loop found in the cache needs none of them; the trim needs two)."""

    def __init__(self, plant):
        self.plant = plant
        self._made = {}

    def __getitem__(self, name: str) -> ca.Function:
        if name not in self._made:
            build = getattr(self, f"_{name}", None)
            if build is None:
                raise KeyError(name)
            from .. import compiled  # the serialized function is kept in the compile cache
            self._made[name] = compiled.cached_function(f"system_{name}_{self.plant.cables}", self.plant.key(), build)
        return self._made[name]

    def _ground(self, w, x, a):
        """w plus the load's ground contact (twinlift.model.contact) for a plant with the
        ground (Plant.ground); w itself otherwise. The functions' w outputs stay aerodynamic."""
        if not getattr(self.plant, "ground", False):
            return w
        return w + contact.wrench_vector(x, aero_tables(a)[3])

    def _rotor_state(self):
        x, u, _, _, a, rho, air = _symbols()
        ae = fold_options(self.plant, a)
        return ca.Function("rotor_state", [x, u, a, rho, air], [rotor_state_expr(x, u, ae, rho, air)],
                           ["x", "u", "a", "rho", "air"], ["z"])

    def _wrench(self):
        x, u, z, _, a, rho, air = _symbols()
        w, power = wrench_expr(x, u, z, fold_options(self.plant, a), rho, air)
        return ca.Function("wrench", [x, u, z, a, rho, air], [w, power],
                           ["x", "u", "z", "a", "rho", "air"], ["w", "power"])

    def _rotor_dynamics(self):
        x, u, _, p, a, rho, air = _symbols()
        r = ca.SX.sym("r", signals.NR)
        rd, z, hm = rotor_dynamics_expr(x, u, r, fold_options(self.plant, a), rho, air)
        return ca.Function("rotor_dynamics", [x, u, r, a, rho, air], [rd, z, hm],
                           ["x", "u", "r", "a", "rho", "air"], ["r_dot", "z", "harmonics"])

    def _rotor_rest(self):
        x, u, _, _, a, rho, air = _symbols()
        return ca.Function("rotor_rest", [x, u, a, rho, air], [rotor_rest_expr(x, u, fold_options(self.plant, a), rho, air)],
                           ["x", "u", "a", "rho", "air"], ["r"])

    def _accel_h(self):
        x, u, z, p, a, rho, air = _symbols()
        hm = ca.SX.sym("harmonics", 4)
        w, power = wrench_expr(x, u, z, fold_options(self.plant, a), rho, air, hm)
        x2dot, T = equations.accelerations(x, self._ground(w, x, a), p, self.plant.cables)
        return ca.Function("accel_h", [x, u, z, hm, p, a, rho, air], [x2dot, T, w, power],
                           ["x", "u", "z", "harmonics", "p", "a", "rho", "air"], ["x2dot", "T", "w", "power"])

    def _affine(self):
        x, u, z, p, a, rho, air = _symbols()
        w, _ = wrench_expr(x, u, z, fold_options(self.plant, a), rho, air)
        r_u = equations.fn("r", self.plant.cables)(x[:signals.NX1], x[signals.NX1:], self._ground(w, x, a), p)
        M = equations.fn("M", self.plant.cables)(x[:signals.NX1], p)
        S = ca.jacobian(r_u, u)
        r0 = ca.substitute(r_u, u, ca.DM.zeros(NU))
        return ca.Function("affine", [x, z, p, a, rho, air], [M, r0, S],
                           ["x", "z", "p", "a", "rho", "air"], ["M", "r", "S"])

    def _affine_qs(self):
        # Eq. 38 with the quasi-steady rotor state of Eq. 39 substituted, linearized about u
        x, u, _, p, a, rho, air = _symbols()
        ae = fold_options(self.plant, a)
        zs = rotor_state_expr(x, u, ae, rho, air)
        w, _ = wrench_expr(x, u, zs, ae, rho, air)
        r_qs = equations.fn("r", self.plant.cables)(x[:signals.NX1], x[signals.NX1:], self._ground(w, x, a), p)
        M = equations.fn("M", self.plant.cables)(x[:signals.NX1], p)
        S_qs = ca.jacobian(r_qs, u)
        r_qs0 = r_qs - ca.mtimes(S_qs, u)
        return ca.Function("affine_qs", [x, u, p, a, rho, air], [M, r_qs0, S_qs],
                           ["x", "u0", "p", "a", "rho", "air"], ["M", "r", "S"])

    def _rotor_state_om(self):
        x, u, _, _, a, rho, air = _symbols()
        om = ca.SX.sym("omega", 2)
        z = rotor_state_expr(x, u, fold_options(self.plant, a), rho, air, om)
        return ca.Function("rotor_state_om", [x, u, om, a, rho, air], [z],
                           ["x", "u", "omega", "a", "rho", "air"], ["z"])

    def _accel_om(self):
        x, u, z, p, a, rho, air = _symbols()
        om = ca.SX.sym("omega", 2)
        w, power = wrench_expr(x, u, z, fold_options(self.plant, a), rho, air, omega=om)
        x2dot, T = equations.accelerations(x, self._ground(w, x, a), p, self.plant.cables)
        return ca.Function("accel_om", [x, u, z, om, p, a, rho, air], [x2dot, T, w, power],
                           ["x", "u", "z", "omega", "p", "a", "rho", "air"], ["x2dot", "T", "w", "power"])

    def _accel(self):
        x, u, z, p, a, rho, air = _symbols()
        w, _ = wrench_expr(x, u, z, fold_options(self.plant, a), rho, air)
        x2dot, T = equations.accelerations(x, self._ground(w, x, a), p, self.plant.cables)
        return ca.Function("accel", [x, u, z, p, a, rho, air], [x2dot, T],
                           ["x", "u", "z", "p", "a", "rho", "air"], ["x2dot", "T"])

    def _xdot(self):
        x, u, _, p, a, rho, air = _symbols()
        ae = fold_options(self.plant, a)
        zs = rotor_state_expr(x, u, ae, rho, air)
        w, _ = wrench_expr(x, u, zs, ae, rho, air)
        xd, T = equations.xdot_expr(x, self._ground(w, x, a), p, self.plant.cables)
        return ca.Function("xdot", [x, u, p, a, rho, air], [xd, T, zs],
                           ["x", "u", "p", "a", "rho", "air"], ["xdot", "T", "z"])


def functions(structure) -> _Functions:
    """The system's CasADi functions for a twinlift.model.structure.Structure or its plant
    part (``structure.plant``, by which alone they are cached: another integrator or design
    model builds none of them again; SX, CasADi VM; compile as needed), each built on first use:

    rotor_state (x, u, a, rho, air) -> z
    wrench      (x, u, z, a, rho, air) -> (w, power)
    affine      (x, z, p, a, rho, air) -> (M, r, S): M x2' = r + S u, Eq. 38 (r at u = 0), z fixed
    affine_qs   (x, u0, p, a, rho, air) -> (M, r, S): Eq. 38 with Eq. 39 substituted (the
                rotor state follows u) and linearized about u0: r + S u = r(u0) + dr/du(u0) (u - u0)
    accel       (x, u, z, p, a, rho, air) -> (x2dot, T)
    xdot        (x, u, p, a, rho, air) -> (xdot, T, z)   the physical (un-lagged) model
    rotor_dynamics (x, u, r, a, rho, air) -> (r_dot, z, harmonics)   the dynamic rotors
    rotor_rest  (x, u, a, rho, air) -> r                 their states at rest
    accel_h     (x, u, z, harmonics, p, a, rho, air) -> (x2dot, T, w, power)   with inflow harmonics
    rotor_state_om (x, u, omega, a, rho, air) -> z       at the main-rotor speeds omega (2, rad/s)
    accel_om    (x, u, z, omega, p, a, rho, air) -> (x2dot, T, w, power)   at those speeds
    """
    return _plant_functions(getattr(structure, "plant", structure))


@functools.lru_cache(maxsize=8)
def _plant_functions(plant) -> _Functions:
    return _Functions(plant)


def still_air() -> np.ndarray:
    """The air input of still air (zeros)."""
    return np.zeros(signals.NAIR)


def evaluate(plant, x, u, mb: dict, aero=None, rho: float = 0.0023769, z=None, air=None):
    """Numeric (xdot, T, z) of the physical model of a plant (structure.Plant; z from u unless given).

    mb: multibody parameters (names of twinlift.model.params); aero: the aerodynamic data vector
    (default: the tables' values); air: the air velocity input (default: still air). plant: a
    Structure's plant part (or the Structure)."""
    plant = getattr(plant, "plant", plant)
    f = functions(plant)
    p = mb_params.vector(mb, plant.cables)
    a = aero_vector() if aero is None else np.asarray(aero, float)
    check_options(plant, a)
    air = still_air() if air is None else np.asarray(air, float)
    if z is None:
        xd, T, zz = f["xdot"](x, u, p, a, rho, air)
        return np.array(xd).ravel(), np.array(T).ravel(), np.array(zz).ravel()
    x2d, T = f["accel"](x, u, z, p, a, rho, air)
    x1d = np.array(equations.fn("E")(np.asarray(x)[:24])) @ np.asarray(x)[24:]
    return np.r_[x1d, np.array(x2d).ravel()], np.array(T).ravel(), np.asarray(z)
