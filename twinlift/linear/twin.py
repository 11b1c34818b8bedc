"""Linearization of the twin-lift system about a trim: minimal coordinates, three loops.

    import twinlift as tl
    from twinlift import linear
    m = tl.Mission.from_yaml("examples/paper_mission.yaml")
    lin = linear.linearize(m, loop="outer")      # or "bare", "sas"
    sys = lin.ss()                               # control.StateSpace, named signals
    lin.A, lin.B, lin.C, lin.D                   # numpy arrays
    lin.save_mat("twinlift_outer.mat")           # scipy.io.savemat, for MATLAB

**Model.** The continuous-time plant is the project's physical model (twinlift.model.system
``xdot``: Eqs. 37-38 with the quasi-steady rotor state of Eq. 39 following the controls,
the cables inelastic or elastic, the mean air the trim was computed in). Its Jacobians are
CasADi's (exact), taken at the trim ``(x0, u0)`` of :meth:`twinlift.Mission.trim`. With
``system.rotor_model: dynamic`` the plant has each main rotor's Pitt-Peters inflow and
tip-path plane as states too (twinlift.model.system ``rotor_dynamics`` and ``accel_h``;
``signals.ROTOR_STATES``, after the basis' states), at rest at the trim (``rotor_rest``); the
controller keeps its quasi-steady design model (that plant's quasi-steady limit,
simulate.control_law), so its gains do not see them.

**Minimal coordinates (inelastic cables).** The four cable constraints ``g(x1) = 0``
(|r_i| = l_i) and their derivative ``J(x1) x2 = 0`` (J = dg/dx1 E) leave 48 - 8 = 40
independent states. The linear model lives on the tangent space of that constraint
manifold, ``{dx : G dx1 = 0, J dx2 + d(J x2)/dx1 dx1 = 0}`` (G = dg/dx1; the last term
vanishes at rest). The acceleration-level constraints of Eq. 38 keep the manifold
invariant, so the 48-state Jacobian maps the tangent space into itself, ``A T = T A_r``,
and ``A_r = L A T`` for any basis ``T`` (48 x 40) with a left inverse ``L`` (L T = I).
The 8 other eigenvalues of the 48-state Jacobian are the spurious double zeros of
``g'' = 0`` (plus the rounding of the Jacobian); they are not modes of the system. Two bases:

* ``"coordinates"`` (default): the reduced states are 40 of the 48 states, so they keep
  their names. Four position coordinates are taken as dependent (:data:`DEPENDENT_X1`, in
  order of preference, each accepted when it is independent enough of those already taken:
  at the paper's hover z3, phi3, x3 and z4, i.e. the bar's height, roll and along-bar
  position and the load's height follow from the others) and four velocities
  (:data:`DEPENDENT_X2`: zd3, p3, xd3, zd4). ``T`` has the identity on the kept states and
  ``dx_dep = -G_dep^-1 G_kept dx_kept`` (velocities: ``-J_dep^-1 (J_kept dx2_kept +
  d(J x2)/dx1 dx1)``); ``L`` picks the kept states.
* ``"orthonormal"``: ``T`` an orthonormal basis of the null space of the 8 x 48 constraint
  Jacobian (SVD), ``L = T^T``; the states are named ``q1 ... q40``.

Eigenvalues do not depend on the basis (tests/test_linear.py). Elastic cables: no
constraint, all 48 states (``T = I``).

**Inputs and outputs.** Inputs: the 8 blade angles (``inputs="blade"``, rad, twinlift.signals
.CONTROLS) added to what the loop commands, or the cockpit sticks (``"stick"``, in,
``u = blkdiag(L, L) delta``, paper Eq. 45). Outputs: the 14 of Eq. 50 then the 4 cable
tensions (lb). All as perturbations from the trim.

**Loops.** ``u = u0 + K_x dx + K_xi dxi + K_d d`` with ``d`` the input:

* ``"bare"``: ``K_x = 0``, ``K_d = I``.
* ``"sas"``: the SAS of Eq. 44 (twinlift.control.sas.u_in, the mission's gains; its authority clip
  is inactive for small perturbations).
* ``"outer"``: the paper's controller (twinlift.flight.simulate.control_law, the mission's design,
  gains and options) with the SAS, linearized as a **continuous closed loop**. The law
  takes the lagged control ``u(t - dt)`` (Eq. 41); in the continuous limit dt -> 0 that is
  ``u`` itself, so the law is an implicit function ``u = g(x, u, xi)`` and ``du = (I -
  dg/du_prev)^-1 (dg/dx dx + dg/dxi dxi + d)``. At a trim ``dg/du_prev`` vanishes to
  rounding (the quasi-steady design linearizes about u_prev and is exact there, and u_out
  = 0), which :attr:`TwinLinearization.lag_gain` reports. The integral states ``xi`` of the
  outputs with ``K_I != 0`` are states of the closed loop (named ``xi_<output>``, derivative
  ``yc - y``); the others have zero gain, feed nothing and are left out. The discrete step's
  other differences (the plant's rotor state one step late, the integration scheme) are
  not in the continuous model: tests/test_linear.py compares it with the compiled step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.linalg import block_diag

from ..control import commands, sas
from ..model import equations, params as mb_params, system
from ..model.structure import Plant, Structure
from .. import signals
from ..flight import simulate
from ..aero import uh60
from ..errors import ConfigError

LOOPS = ("bare", "sas", "outer")
BASES = ("coordinates", "orthonormal")
INPUTS = ("blade", "stick")
TENSION_NAMES = ("T1", "T2", "T3", "T4")
#: outputs of the linear model: Eq. 50 then the cable tensions
OUTPUT_NAMES = tuple(signals.OUTPUTS) + TENSION_NAMES
OUTPUT_UNITS = ("ft",) * 8 + ("rad",) * 6 + ("lb",) * 4
STICK_INPUTS = tuple(f"{s}_{i}" for i in (1, 2) for s in signals.STICK_NAMES)

#: position coordinates offered as dependent ones (minimal coordinates), in order of preference
DEPENDENT_X1 = ("z3", "phi3", "x3", "y3", "z4", "psi3", "theta3", "x4", "y4", "phi4", "theta4", "psi4",
                "z1", "z2", "x1", "y1", "x2", "y2")
#: velocities offered as dependent ones, in order of preference
DEPENDENT_X2 = ("zd3", "p3", "xd3", "yd3", "zd4", "r3", "q3", "xd4", "yd4", "p4", "q4", "r4",
                "zd1", "zd2", "xd1", "yd1", "xd2", "yd2")
#: smallest singular value of the column-normalized dependent block for a coordinate to be taken
PICK_TOLERANCE = 0.05


# ------------------------------------------------------------------------------ the basis

@dataclass
class Basis:
    """A basis of the tangent space of the cable constraints at a state.

    T (48 x n): dx = T q; L (n x 48): q = L dx (L T = I); names: the n reduced states;
    kind: "coordinates", "orthonormal" or "full" (elastic cables); dependent: the eliminated
    states ("coordinates")."""

    T: np.ndarray
    L: np.ndarray
    names: tuple
    kind: str
    dependent: tuple = ()

    @property
    def n(self) -> int:
        return self.T.shape[1]


def _dense(f, *args) -> np.ndarray:
    return np.array(ca.DM(f(*args)))


def constraint_jacobian(x, p) -> np.ndarray:
    """d/dx of (g(x1), J(x1) x2) (8 x 48): the cable-length constraints and their rates."""
    xs = ca.SX.sym("x", signals.NX)
    x1, x2 = xs[:signals.NX1], xs[signals.NX1:]
    c = ca.vertcat(equations.fn("constraint")(x1, p), ca.mtimes(equations.fn("J")(x1, p), x2))
    return _dense(ca.Function("dc", [xs], [ca.jacobian(c, xs)]), np.asarray(x, float))


def _pick(M, names, preference, tol=PICK_TOLERANCE) -> list[int]:
    """Columns of M (one per constraint) taken greedily from `preference`, then any name."""
    order = [names.index(n) for n in preference] + [j for j in range(len(names))
                                                     if names[j] not in preference]
    cols = []
    for j in order:
        trial = M[:, cols + [j]]
        norms = np.linalg.norm(trial, axis=0)
        if norms[-1] < 1e-12:
            continue
        if np.linalg.svd(trial / norms, compute_uv=False).min() > tol:
            cols.append(j)
        if len(cols) == M.shape[0]:
            return cols
    raise ConfigError(f"the cable constraints have rank {len(cols)} < {M.shape[0]} at this state: "
                      "no minimal coordinates (a cable is slack or the configuration is singular)")


def tangent_basis(x, p, cables: str = "inelastic", kind: str = "coordinates") -> Basis:
    """The basis of the constraint tangent space at state x (module docstring)."""
    if kind not in BASES:
        raise ConfigError(f"basis: expected one of {', '.join(BASES)}, got {kind!r}")
    if cables == "elastic":
        I = np.eye(signals.NX)
        return Basis(I, I, tuple(signals.STATE), "full")
    Cx = constraint_jacobian(x, p)           # 8 x 48
    nc = Cx.shape[0] // 2
    if kind == "orthonormal":
        _, s, Vt = np.linalg.svd(Cx)
        rank = int(np.sum(s > s[0] * 1e-10))
        N = Vt[rank:].T
        return Basis(N, N.T, tuple(f"q{k + 1}" for k in range(N.shape[1])), kind)
    G = Cx[:nc, :signals.NX1]                # position constraints
    Jv = Cx[nc:, signals.NX1:]               # velocity constraints, x2 part
    Jx = Cx[nc:, :signals.NX1]               # d(J x2)/dx1 (0 at rest)
    X1, X2 = list(signals.X1), list(signals.X2)
    d1 = _pick(G, X1, DEPENDENT_X1)
    d2 = _pick(Jv, X2, DEPENDENT_X2)
    k1 = [j for j in range(signals.NX1) if j not in d1]
    k2 = [j for j in range(signals.NX1) if j not in d2]
    n1, n2 = len(k1), len(k2)
    T1 = np.zeros((signals.NX1, n1))
    T1[k1, :] = np.eye(n1)
    T1[d1, :] = -np.linalg.solve(G[:, d1], G[:, k1])
    T2x = np.zeros((signals.NX1, n1))
    T2v = np.zeros((signals.NX1, n2))
    T2v[k2, :] = np.eye(n2)
    T2v[d2, :] = -np.linalg.solve(Jv[:, d2], Jv[:, k2])
    T2x[d2, :] = -np.linalg.solve(Jv[:, d2], Jx @ T1)
    T = np.block([[T1, np.zeros((signals.NX1, n2))], [T2x, T2v]])
    keep = k1 + [signals.NX1 + j for j in k2]
    L = np.zeros((n1 + n2, signals.NX))
    L[np.arange(n1 + n2), keep] = 1.0
    dep = tuple(X1[j] for j in d1) + tuple(X2[j] for j in d2)
    return Basis(T, L, tuple(signals.STATE[j] for j in keep), kind, dep)


# ------------------------------------------------------------------------------ operating point

@dataclass
class OperatingPoint:
    """What the linearization needs of a mission: trim, numbers, control-law vector."""

    cables: str
    x0: np.ndarray
    u0: np.ndarray
    T0: np.ndarray
    p: np.ndarray
    pc: np.ndarray
    a: np.ndarray
    rho: float
    air_plant: np.ndarray
    air_controller: np.ndarray
    ctrl: np.ndarray
    cmd: np.ndarray
    controller_rotor: str   # the control law's design model (mission.controller_rotor)
    P: dict
    trim: object = None
    source: str = ""
    cache: dict = field(default_factory=dict, repr=False)
    #: the mission's system.rotor_model; "dynamic": r0, the rotor states at rest at the trim
    rotor_model: str = "quasi_steady"
    r0: np.ndarray | None = None

    @property
    def dynamic(self) -> bool:
        return self.rotor_model == "dynamic"

    @property
    def plant(self) -> Plant:
        """The physical plant (its model options as run-time inputs, from ``a``)."""
        return Plant(cables=self.cables, rotor_model=self.rotor_model)


def operating_point(mission) -> OperatingPoint:
    """The trim of a twinlift.Mission (or the trim and numbers of a prepared Setup)."""
    setup = mission if hasattr(mission, "stepper") else None
    m = setup.mission if setup is not None else mission
    tr = m.trim()
    c = m.config
    ctrl = setup.control_vector if setup is not None else m.control_vector(tr)
    air_p = np.asarray(tr.air, float)
    air_c = air_p.copy() if c.atmosphere.controller_knows == "mean" else np.zeros_like(air_p)
    y0 = np.array(equations.fn("outputs")(tr.x[:signals.NX1])).ravel()
    gen = commands.Commands([], y0, tr.velocity, c.mission.heading, c.mission.time_step_s)
    yc, ycd, ycdd = (np.asarray(v, float)[:, 0] for v in gen(np.array([0.0])))
    P, Pc = m.parameters, m.controller_parameters
    op = OperatingPoint(cables=c.system.cables, x0=np.asarray(tr.x, float), u0=np.asarray(tr.u, float),
                        T0=np.asarray(tr.T, float), p=mb_params.vector(P, c.system.cables),
                        pc=mb_params.vector(Pc, c.system.cables), a=m.aero, rho=m.rho,
                        air_plant=air_p, air_controller=air_c, ctrl=ctrl,
                        cmd=signals.COMMAND.pack(yc=yc, ycd=ycd, ycdd=ycdd),
                        controller_rotor=c.mission.controller_rotor, P=P, trim=tr, source=m.source,
                        rotor_model=c.system.rotor_model)
    if op.dynamic:
        rest = system.functions(op.plant)["rotor_rest"]
        op.r0 = np.array(rest(op.x0, op.u0, op.a, op.rho, op.air_plant)).ravel()
    return op


def mixing_matrix(op: OperatingPoint) -> np.ndarray:
    """blkdiag(L, L) (8 x 8, rad/in): sticks to blade angles of both helicopters (Eq. 45)."""
    L, _ = uh60.mixing(system.aero_tables(op.a)[0])
    Z = np.zeros((4, 4))
    return np.block([[L, Z], [Z, L]])


def integral_outputs(op: OperatingPoint) -> list[int]:
    """Outputs whose integral state the outer loop feeds back (K_I != 0)."""
    KI = np.asarray(signals.CTRL.unpack(op.ctrl)["K_I"], float)
    return [k for k in range(signals.NY) if KI[k] != 0.0]


# ------------------------------------------------------------------------------ symbolic loops

def plant_function(op: OperatingPoint) -> ca.Function:
    """(x, u) -> (xdot, y (Eq. 50 and tensions)) of the physical plant (MX, numbers fixed).
    The dynamic rotor: x is the 48 states then the rotor states (signals.ROTOR_STATES), and
    xdot their derivatives: the velocities' from the wrench with the rotor states' flapping,
    inflow and harmonics (system accel_h), the rotor states' from system rotor_dynamics."""
    f = system.functions(op.plant)
    nr = signals.NR if op.dynamic else 0
    x, u = ca.MX.sym("x", signals.NX + nr), ca.MX.sym("u", signals.NU)
    if op.dynamic:
        xs, r = x[:signals.NX], x[signals.NX:]
        r_dot, z, hm = f["rotor_dynamics"](xs, u, r, op.a, op.rho, op.air_plant)
        x2dot, T, _, _ = f["accel_h"](xs, u, z, hm, op.p, op.a, op.rho, op.air_plant)
        x1dot = ca.mtimes(equations.fn("E")(xs[:signals.NX1]), xs[signals.NX1:])
        xd = ca.vertcat(x1dot, x2dot, r_dot)
    else:
        xd, T, _ = f["xdot"](x, u, op.p, op.a, op.rho, op.air_plant)
    y = ca.vertcat(equations.fn("outputs")(x[:signals.NX1]), T)
    return ca.Function("plant", [x, u], [xd, y], ["x", "u"], ["xdot", "y"])


def _state0(op: OperatingPoint) -> np.ndarray:
    """The plant's state at the trim: x0, and the rotor states at rest for the dynamic rotor."""
    return np.r_[op.x0, op.r0] if op.dynamic else op.x0


def sas_function(op: OperatingPoint) -> ca.Function:
    """x -> u_in (8, rad): the SAS of Eq. 44 about the trim (twinlift.control.sas)."""
    x = ca.MX.sym("x", signals.NX)
    k = signals.CTRL.unpack(op.ctrl)
    R = system.body_rotations(x[:signals.NX1])
    L, _ = uh60.mixing(system.aero_tables(op.a)[0])
    u_in, _ = sas.u_in(x, R[0], R[1], ca.DM(k["sas_trim"]), ca.DM(k["u_trim"]), ca.DM(L),
                       ca.DM(k["sas_gains"]), ca.DM(k["sas_authority"]))
    return ca.Function("sas_law", [x], [u_in], ["x"], ["u"])


def law_function(op: OperatingPoint) -> ca.Function:
    """(x, u_prev, xi (14)) -> u (8, rad): the paper's controller with the SAS
    (twinlift.flight.simulate.control_law) at the trim's command, air and parameters."""
    law = simulate.control_law(Structure(plant=op.plant, controller_rotor=op.controller_rotor))
    x, up, xi = ca.MX.sym("x", signals.NX), ca.MX.sym("u_prev", signals.NU), ca.MX.sym("xi", signals.NY)
    u = law(x, up, xi, op.cmd, op.air_controller, op.pc, op.a, op.rho, op.ctrl)[0]
    return ca.Function("outer_law", [x, up, xi], [u], ["x", "u_prev", "xi"], ["u"])


def _jacobians(f: ca.Function, args) -> list[list[np.ndarray]]:
    """[[d out_i / d in_j]] of f at args, from one CasADi Jacobian of all outputs."""
    syms = [ca.MX.sym(f"a{i}", f.size_in(i)) for i in range(f.n_in())]
    outs = f(*syms)
    outs = list(outs) if isinstance(outs, (list, tuple)) else [outs]
    J = np.array(ca.Function("J", syms, [ca.jacobian(ca.vertcat(*outs), ca.vertcat(*syms))])(*args))
    ro = np.cumsum([0] + [f.size1_out(i) for i in range(f.n_out())])
    ci = np.cumsum([0] + [f.size1_in(i) for i in range(f.n_in())])
    return [[J[ro[i]:ro[i + 1], ci[j]:ci[j + 1]] for j in range(f.n_in())] for i in range(f.n_out())]


def plant_jacobians(op: OperatingPoint):
    """(A, B, C, D, y0) of the plant at the trim: d(xdot, y)/d(x, u) (cached on op)."""
    if "plant" not in op.cache:
        plant = plant_function(op)
        (A, B), (C, D) = _jacobians(plant, [_state0(op), op.u0])
        op.cache["plant"] = (A, B, C, D, np.array(plant(_state0(op), op.u0)[1]).ravel())
    return op.cache["plant"]


# ------------------------------------------------------------------------------ the result

@dataclass
class TwinLinearization:
    """``dq/dt = A q + B d``, ``dy = C q + D d`` about a trim, for one loop.

    q: the reduced states (state_names: the basis' names, the rotor states of the dynamic
    rotor, then the integral states of the outer loop); d: the inputs (input_names, rad or
    in); y: OUTPUT_NAMES (ft, rad, lb).
    basis: the tangent-space Basis (dx = basis.T q[:n]); x0, u0, y0: the trim; loop, inputs,
    cables. A_full... the same model on all 48 states (plus rotor and integral states), before the
    reduction (inelastic cables: 8 spurious zero eigenvalues). lag_gain: max |dg/du_prev|
    of the outer law (0 to rounding at a trim). K_x, K_xi, K_d: the loop's linear control
    law (u - u0 = K_x dx + K_xi xi + K_d d, dx on the 48 states)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple
    input_names: tuple
    output_names: tuple
    basis: Basis
    loop: str
    inputs: str
    cables: str
    x0: np.ndarray
    u0: np.ndarray
    y0: np.ndarray
    A_full: np.ndarray
    B_full: np.ndarray
    C_full: np.ndarray
    D_full: np.ndarray
    K_x: np.ndarray
    K_xi: np.ndarray
    K_d: np.ndarray
    integral_outputs: tuple = ()
    lag_gain: float = 0.0
    invariance_error: float = 0.0
    op: OperatingPoint | None = field(default=None, repr=False)

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def state_units(self) -> tuple:
        units = []
        for n in self.state_names:
            if n.startswith("xi_"):
                out = n[3:]
                units.append("ft s" if signals.OUTPUTS.index(out) < 8 else "rad s")
            elif n in signals.ROTOR_STATES:
                units.append("rad" if n.startswith(("a1", "b1")) else "-")
            elif n in signals.STATE:
                k = signals.STATE.index(n)
                units.append(("ft", "ft", "ft", "rad", "rad", "rad", "ft/s", "ft/s", "ft/s", "rad/s", "rad/s",
                              "rad/s")[6 * (k // signals.NX1) + k % 6])
            else:
                units.append("-")
        return tuple(units)

    def full_state(self, q) -> np.ndarray:
        """dx (48) of reduced states q (n or n + integrals; columns: a trajectory)."""
        q = np.asarray(q, float)
        return self.basis.T @ q[:self.basis.n]

    def reduced_state(self, dx) -> np.ndarray:
        """q of a 48-state perturbation dx (integral states zero)."""
        q = self.basis.L @ np.asarray(dx, float)
        extra = self.n_states - self.basis.n
        return np.r_[q, np.zeros(extra)] if q.ndim == 1 else np.vstack([q, np.zeros((extra, q.shape[1]))])

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    def arrays(self) -> dict:
        """Plain numpy arrays and name lists (what save_mat writes)."""
        return {"A": self.A, "B": self.B, "C": self.C, "D": self.D, "T": self.basis.T, "L": self.basis.L,
                "x0": self.x0, "u0": self.u0, "y0": self.y0,
                "state_names": list(self.state_names), "input_names": list(self.input_names),
                "output_names": list(self.output_names), "full_state_names": list(signals.STATE),
                "loop": self.loop, "inputs": self.inputs, "cables": self.cables, "basis": self.basis.kind}

    def ss(self, name: str | None = None):
        """A control.StateSpace (python-control) with named states, inputs and outputs."""
        import control
        return control.ss(self.A, self.B, self.C, self.D, states=list(self.state_names),
                          inputs=list(self.input_names), outputs=list(self.output_names),
                          name=name or f"twinlift_{self.loop}")

    def save_mat(self, path) -> None:
        """Write arrays() to a MATLAB .mat file (scipy.io.savemat; names as cell arrays)."""
        from scipy.io import savemat
        d = self.arrays()
        for k in ("state_names", "input_names", "output_names", "full_state_names"):
            d[k] = np.array(d[k], dtype=object)
        savemat(str(path), d, do_compression=True)


def _loop_gains(op: OperatingPoint, loop: str):
    """(K_x (8 x 48), K_xi (8 x ni), K_d (8 x 8), integral outputs, lag gain) of a loop."""
    nu, nx = signals.NU, signals.NX
    if loop == "bare":
        return np.zeros((nu, nx)), np.zeros((nu, 0)), np.eye(nu), [], 0.0
    if loop == "sas":
        if "sas" not in op.cache:
            op.cache["sas"] = _jacobians(sas_function(op), [op.x0])[0][0]
        return op.cache["sas"], np.zeros((nu, 0)), np.eye(nu), [], 0.0
    law = law_function(op)
    args = [op.x0, op.u0, np.zeros(signals.NY)]
    if "outer" not in op.cache:
        op.cache["outer"] = _jacobians(law, args)[0]
    Gx, Gu, Gxi = op.cache["outer"]
    u_law = np.array(law(*args)).ravel()
    if np.max(np.abs(u_law - op.u0)) > 1e-6:
        raise ConfigError(f"the outer loop does not hold the trim: its control differs from the trim's "
                          f"by {np.max(np.abs(u_law - op.u0)):.3g} rad")
    Minv = np.linalg.inv(np.eye(nu) - Gu)
    ii = integral_outputs(op)
    return Minv @ Gx, Minv @ Gxi[:, ii], Minv, ii, float(np.max(np.abs(Gu)))


def linearize(mission, loop: str = "bare", inputs: str = "blade", basis: str = "coordinates",
              op: OperatingPoint | None = None) -> TwinLinearization:
    """Linearize the twin-lift system of a mission about its trim (module docstring).

    mission: a twinlift.Mission (or a prepared Setup); loop: "bare", "sas" or "outer";
    inputs: "blade" (rad) or "stick" (in); basis: "coordinates" or "orthonormal" (inelastic
    cables; elastic cables keep all 48 states); op: a precomputed operating_point()."""
    if loop not in LOOPS:
        raise ConfigError(f"loop: expected one of {', '.join(LOOPS)}, got {loop!r}")
    if inputs not in INPUTS:
        raise ConfigError(f"inputs: expected one of {', '.join(INPUTS)}, got {inputs!r}")
    op = operating_point(mission) if op is None else op
    Ap, Bp, Cp, Dp, y0 = plant_jacobians(op)
    Kx, Kxi, Kd, ii, lag = _loop_gains(op, loop)
    if inputs == "stick":
        Kd = Kd @ mixing_matrix(op)
    ni = len(ii)
    nr = signals.NR if op.dynamic else 0
    Kx = np.hstack([Kx, np.zeros((signals.NU, nr))])  # the laws do not see the rotor states
    nxp = signals.NX + nr
    # the loop on all 48 states (+ rotor states, + integral states)
    A_f = np.block([[Ap + Bp @ Kx, Bp @ Kxi],
                    [-_output_rows(ii) @ Cp[:signals.NY] if ni else np.zeros((0, nxp)),
                     np.zeros((ni, ni))]])
    B_f = np.vstack([Bp @ Kd, np.zeros((ni, signals.NU))])
    C_f = np.hstack([Cp + Dp @ Kx, Dp @ Kxi])
    D_f = Dp @ Kd
    bs = tangent_basis(op.x0, op.p, op.cables, basis)
    T = block_diag(bs.T, np.eye(nr), np.eye(ni))
    L = block_diag(bs.L, np.eye(nr), np.eye(ni))
    A = L @ A_f @ T
    inv_err = float(np.max(np.abs(A_f @ T - T @ A))) / max(1.0, float(np.max(np.abs(A_f))))
    names = bs.names + (signals.ROTOR_STATES if nr else ()) + tuple(f"xi_{signals.OUTPUTS[k]}" for k in ii)
    in_names = tuple(signals.CONTROLS) if inputs == "blade" else STICK_INPUTS
    return TwinLinearization(A=A, B=L @ B_f, C=C_f @ T, D=D_f, state_names=names, input_names=in_names,
                             output_names=OUTPUT_NAMES, basis=bs, loop=loop, inputs=inputs, cables=op.cables,
                             x0=op.x0, u0=op.u0, y0=y0, A_full=A_f, B_full=B_f, C_full=C_f, D_full=D_f,
                             K_x=Kx, K_xi=Kxi, K_d=Kd, integral_outputs=tuple(ii), lag_gain=lag,
                             invariance_error=inv_err, op=op)


def _output_rows(ii) -> np.ndarray:
    S = np.zeros((len(ii), signals.NY))
    S[np.arange(len(ii)), ii] = 1.0
    return S


def linearize_all(mission, inputs: str = "blade", basis: str = "coordinates") -> dict:
    """{loop: TwinLinearization} for the three loops (one trim)."""
    op = operating_point(mission)
    return {loop: linearize(mission, loop, inputs, basis, op=op) for loop in LOOPS}


# ------------------------------------------------------------------------------ nonlinear check

class NonlinearLoop:
    """The same loops, nonlinear: RK4 steps of the continuous closed loop (fixed dt), with the
    projection onto the cable constraints after each step (inelastic), as CasADi functions.

    run(dx0, d(t) (8 x K), K) -> (x (48 x K+1), y (18 x K+1)); the outer loop's lagged
    control is the control itself (two passes of the law: u = g(x, g(x, u0, xi), xi))."""

    def __init__(self, op: OperatingPoint, loop: str, dt: float = 0.0125):
        if op.dynamic:
            raise ConfigError("system.rotor_model: the nonlinear check of the continuous loops has the "
                              "quasi-steady rotor only; fly the mission (its step has the rotor states)")
        self.op, self.loop, self.dt = op, loop, dt
        plant = plant_function(op)
        ii = integral_outputs(op) if loop == "outer" else []
        self.ii = ii
        ni = len(ii)
        x, xi, d = ca.MX.sym("x", signals.NX), ca.MX.sym("xi", max(ni, 1)), ca.MX.sym("d", signals.NU)
        if loop == "bare":
            u = op.u0 + d
        elif loop == "sas":
            u = sas_function(op)(x) + d
        else:
            law = law_function(op)
            xi14 = ca.MX.zeros(signals.NY)
            for j, k in enumerate(ii):
                xi14[k] = xi[j]
            u = law(x, law(x, op.u0, xi14) + d, xi14) + d
        xd, y = plant(x, u)
        yc = signals.COMMAND.unpack(op.cmd)["yc"]
        xid = ca.vertcat(*[yc[k] - y[k] for k in ii]) if ni else ca.MX.zeros(1)
        f = ca.Function("cl", [x, xi, d], [xd, xid, y])
        h = dt
        k1 = f(x, xi, d)
        k2 = f(x + h / 2 * k1[0], xi + h / 2 * k1[1], d)
        k3 = f(x + h / 2 * k2[0], xi + h / 2 * k2[1], d)
        k4 = f(x + h * k3[0], xi + h * k3[1], d)
        xn = x + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        xin = xi + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        if op.cables == "inelastic":
            xn = equations.projection_function()(xn, op.p)
        s = ca.vertcat(x, xi)
        step = ca.Function("rk4", [s, d], [ca.vertcat(xn, xin), k1[2]])
        self._step = step
        self._n_xi = max(ni, 1)
        self._f = f
        self._maps = {}

    def run(self, dx0, d, xi0=None):
        """States (48 x K+1) and outputs (18 x K+1) from x0 + dx0 under the inputs d (8 x K)."""
        d = np.asarray(d, float)
        K = d.shape[1]
        if K not in self._maps:
            self._maps[K] = self._step.mapaccum("steps", K)
        x0 = self.op.x0 + np.asarray(dx0, float)
        if self.op.cables == "inelastic":
            x0 = np.array(equations.projection_function()(x0, self.op.p)).ravel()
        xi0 = np.zeros(self._n_xi) if xi0 is None else np.asarray(xi0, float)
        S, Y = self._maps[K](np.r_[x0, xi0], d)
        S = np.hstack([np.r_[x0, xi0][:, None], np.array(S)])
        X = S[:signals.NX]
        y_last = np.array(self._f(X[:, -1], S[signals.NX:, -1], d[:, -1])[2])
        return X, np.hstack([np.array(Y), y_last])


def linear_response(lin: TwinLinearization, q0, d, dt: float) -> np.ndarray:
    """Outputs dy (18 x K+1) of the linear model from q0 under inputs d (8 x K, held over
    each step of dt: the exact zero-order-hold discretization)."""
    from scipy.linalg import expm
    n, m = lin.B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = lin.A * dt, lin.B * dt
    E = expm(M)
    Ad, Bd = E[:n, :n], E[:n, n:]
    d = np.asarray(d, float)
    K = d.shape[1]
    q = np.empty((n, K + 1))
    q[:, 0] = q0
    for k in range(K):
        q[:, k + 1] = Ad @ q[:, k] + Bd @ d[:, k]
    dd = np.hstack([d, d[:, -1:]])
    return lin.C @ q + lin.D @ dd, q


# ------------------------------------------------------------------------------ the discrete step

@dataclass
class StepLinearization:
    """The compiled closed-loop step of a prepared mission, linearized at the trim:
    ``s_{k+1} = Phi s_k + Gamma d_k`` on s = (q (tangent-space states), u_prev (8), xi of
    the outputs with K_I != 0), d the blade-angle input added to the law's control.

    The step (twinlift.flight.simulate.step_function, CasADi's VM: the same expressions as the
    compiled one) is differentiated exactly; its projection onto the cable constraints
    makes the x part of Phi land in the tangent space, so ``Phi_r = L Phi T``.
    Outputs ``dy = C s + D d``: OUTPUT_NAMES (Eq. 50 then the tensions; ft, rad, lb), as the
    continuous model's; inputs the blade angles (twinlift.signals.CONTROLS, rad).
    eigenvalues(): z of Phi_r; continuous(): log(z) / dt, the continuous-time equivalents
    (principal branch) to compare with the continuous model; ss(): a discrete
    python-control StateSpace (sampling time dt)."""

    Phi: np.ndarray
    Gamma: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple
    dt: float
    basis: Basis
    x0: np.ndarray
    input_names: tuple = tuple(signals.CONTROLS)
    output_names: tuple = OUTPUT_NAMES
    #: the nonlinear step that Phi, Gamma linearize: (s, d) -> (s_next, outputs), s the whole
    #: carried state (simulate.carried_layout: then the law's own states), from s0 (the trim)
    step: object = None
    s0: np.ndarray = None

    @property
    def A(self) -> np.ndarray:
        """Phi, under the name of python-control's state matrix."""
        return self.Phi

    @property
    def B(self) -> np.ndarray:
        """Gamma, under the name of python-control's input matrix."""
        return self.Gamma

    @property
    def n_states(self) -> int:
        return self.Phi.shape[0]

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.Phi)

    def ss(self, name: str | None = None):
        """A discrete control.StateSpace (python-control; sampling time dt, s) with named
        states, inputs and outputs: s[k+1] = Phi s[k] + Gamma d[k], dy[k] = C s[k] + D d[k]."""
        import control
        return control.ss(self.Phi, self.Gamma, self.C, self.D, self.dt, states=list(self.state_names),
                          inputs=list(self.input_names), outputs=list(self.output_names),
                          name=name or "twinlift_step")

    def continuous(self) -> np.ndarray:
        z = self.eigenvalues().astype(complex)
        return np.log(z) / self.dt


def linearize_step(setup, basis: str = "coordinates") -> StepLinearization:
    """Linearize the closed-loop step of a prepared twinlift Setup (Mission.prepare) at its
    trim, with the lagged control u_prev as a state (module docstring of StepLinearization).
    Input d: the blade angles added to the law's control (the plant and the next step's
    u_prev see them), as the "outer" loop of linearize does."""
    if getattr(setup, "python_law", None) is not None:
        from ..errors import ConfigError
        raise ConfigError(f"linearize_step: mission.controller.kind python ({setup.python_law.origin}) is a Python "
                          "function, not an expression of the step: it cannot be linearized here")
    op = operating_point(setup)
    st = setup.stepper
    if st.structure.plant.drive:
        from ..errors import ConfigError
        raise ConfigError("linearize_step: the rotor-speed states of system.engines are not linearized here; "
                          "use system.engines.model: none")
    if st.structure.control_line is not None or st.structure.sensor_line:
        from ..errors import ConfigError
        raise ConfigError("linearize_step: the delay lines of mission.controller.rate_hz / delay_s and "
                          "mission.sensors.delay_s are not linearized here; linearize the mission without them")
    parts = simulate.step_parts(st.structure)
    law_f, first_f, rest_f = parts.functions()
    s = ca.MX.sym("s", simulate.NS)
    d = ca.MX.sym("d", signals.NU)
    p, pc, a, ac = setup.plant_parameters, setup.controller_parameters, setup.plant_aero, setup.controller_aero
    rho, c, dt = setup.rho, setup.control_vector, setup.dt
    sv = signals.CARRIED.unpack(s)
    x, u_prev, xi, r = sv["x"], sv["u_prev"], sv["xi"], sv["r"]
    air = np.zeros(signals.AIR.size)
    air[signals.AIR.slice("plant")] = op.air_plant
    air[signals.AIR.slice("controller")] = op.air_controller
    ai = signals.AIR.unpack(air)
    ctl = st.structure.controller
    nc = ctl.n_states if ctl is not None else 0
    cs = ca.MX.sym("cs", nc)
    own = () if ctl is None else (cs,)   # a law of its own: its states (if any) are states of the step
    res = law_f(x, u_prev, xi, op.cmd, ai["controller"], pc, ac, rho, c, *own)
    u = res[0] + d
    y = res[4]
    # the dynamic rotor's states are states of the step too; the quasi-steady plant carries r
    # unchanged (not a coordinate)
    # with mission.events: linearized about the system as built (every engine running, every cable intact)
    ev = (np.ones(len(signals.EVENT_INPUTS)),) if st.structure.events else ()
    xn, rn, _, (_, T, *_) = simulate.plant_step(first_f, rest_f, st.structure.plant.dynamic, x, u, u_prev, ai["plant"],
                                                p, a, rho, dt, r, *ev)
    yc = signals.COMMAND.unpack(op.cmd)["yc"]
    s_next = ca.vertcat(xn, u, xi + dt * (yc - y), rn, sv["drive"], *((res[10],) if nc else ()))  # no drive train: carried
    sa = ca.vertcat(s, cs)
    out = ca.vertcat(y, T)
    F = ca.Function("dstep", [sa, d], [ca.jacobian(s_next, sa), ca.jacobian(s_next, d),
                                       ca.jacobian(out, sa), ca.jacobian(out, d), ca.jacobian(res[0], sa)])
    s0 = simulate.carried_state(st.structure, op.x0, op.u0, a, rho, op.air_plant)
    Phi, Gam, Cs, Ds, Uxi = (np.array(v) for v in F(s0, np.zeros(signals.NU)))
    bs = tangent_basis(op.x0, op.p, op.cables, basis)
    ii = integral_outputs(op)
    if ctl is not None:  # a law of its own may feed back other integrals than mission.gains' K_I says
        ixi = signals.CARRIED.slice("xi").start
        ii = sorted(set(ii) | {k for k in range(signals.NY) if np.abs(Uxi[:, ixi + k]).max() > 0.0})
    n, nu, nx, ns = bs.n, signals.NU, signals.NX, simulate.NS
    nr = signals.NR if st.structure.plant.dynamic else 0
    keep_xi = [nx + nu + k for k in ii]
    m = n + nu + len(ii) + nr + nc
    T = np.zeros((ns + nc, m))
    T[:nx, :n] = bs.T
    T[nx:nx + nu, n:n + nu] = np.eye(nu)
    T[keep_xi, n + nu + np.arange(len(ii))] = 1.0
    L = np.zeros((m, ns + nc))
    L[:n, :nx] = bs.L
    L[n:n + nu, nx:nx + nu] = np.eye(nu)
    L[n + nu + np.arange(len(ii)), keep_xi] = 1.0
    if nr:
        ir = signals.CARRIED.slice("r")
        T[ir, n + nu + len(ii):n + nu + len(ii) + nr] = np.eye(nr)
        L[n + nu + len(ii):n + nu + len(ii) + nr, ir] = np.eye(nr)
    if nc:
        T[ns:, m - nc:] = np.eye(nc)
        L[m - nc:, ns:] = np.eye(nc)
    names = (bs.names + tuple(f"{cn}_prev" for cn in signals.CONTROLS) + tuple(f"xi_{signals.OUTPUTS[k]}" for k in ii)
             + (signals.ROTOR_STATES if nr else ()) + (tuple(ctl.layout()[1].names) if nc else ()))
    return StepLinearization(L @ Phi @ T, L @ Gam, Cs @ T, Ds, names, float(dt), bs, op.x0,
                             step=ca.Function("step", [sa, d], [s_next, out]), s0=np.asarray(s0, float))
