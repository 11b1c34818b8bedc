"""The mission's closed loop as the optimizer sees it: the plant (twinlift.system ``xdot``,
the physical model of Eqs. 37-39) under the paper's controller (twinlift.simulate
``control_law``, Eqs. 42-58), the same CasADi functions the compiled step is built from,
with the commanded channels' (yc, yc', yc'') as inputs.

Continuous closed loop, with the step's one-step lag kept as a first-order lag:

    u     = g(x, u_p, xi, c)              the law (Eqs. 43-58) about the lagged control u_p
    x1'   = E(x1) x2                      Eq. 37
    x2'   = accel(x, u, z(x, u_p))        Eq. 38, the rotor state from the lagged control (Eq. 41)
    xi'   = yc - y(x)                     integral states of the outputs with K_I != 0
    u_p'  = (u - u_p) / tau               the lag, tau = LAG_STEPS x dt

c = (X, V, A) of each moving channel: its change from the trim, rate and acceleration (ft,
ft/s, ft/s^2; height up, so z4_c = z4_trim - X). The compiled step uses the previous step's
control u(t - dt) for the law's linearization point and the plant's rotor state (Eq. 41)
and holds u over the step; twinlift.linear's continuous "outer" loop takes u_p = u, which
leaves the 2.8 rad/s helicopter pitch modes twice as damped as the step's (docs/modes.md
section 3). The lag of LAG_STEPS = 0.75 steps matches the step's pitch roots, which the
refinement's attitude constraints see (measured at the paper's hover: -0.066 +- 2.81i and
-0.050 +- 2.81i against the step's -0.065 +- 2.79i and -0.045 +- 2.79i; without the lag
-0.159 and -0.138). The yaw-roll pairs it overdamps (-0.74 and -0.59 +- 4.1-4.5i against the
step's -0.63 and -0.46; without the lag -0.55 and -0.39): one lag cannot match both.

:meth:`ClosedLoop.jacobians` evaluates the loop and its exact Jacobian at many points at
once (CasADi's map over one SX function); z = (x, xi, u_p).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .. import model, signals
from ..flight import simulate
from ..linear import twin as linear
from ..model import system
from ..model.structure import Structure

#: the output of Eq. 50 each channel commands, and the sign of its change (height is up,
#: z4 down)
CHANNEL_OUTPUT = {"xbar": (signals.CHANNEL_OUTPUT["xbar"], 1.0), "height": (signals.CHANNEL_OUTPUT["height"], -1.0)}
ATTITUDES = ("phi1", "theta1", "phi2", "theta2")
#: the step's lag as a first-order lag of this many steps (module docstring: measured)
LAG_STEPS = 0.75
LOAD_POSITION = ("x4", "y4", "z4")
LOAD_VELOCITY = ("xd4", "yd4", "zd4")


@dataclass
class PointJacobians:
    """The closed loop linearized at K points (arrays with the point first).

    A (K, nz, nz) and Bc (K, nz, nc): dz'/dz, dz'/dc; Uz, Uc: du/dz, du/dc (8 rows);
    Tz, Tc: the tensions'; F (K, nz): z' itself; z = (x, xi, u_p)."""

    A: np.ndarray
    Bc: np.ndarray
    Uz: np.ndarray
    Uc: np.ndarray
    Tz: np.ndarray
    Tc: np.ndarray
    F: np.ndarray


class ClosedLoop:
    """The closed loop of a mission (twinlift.Mission, hover or steady flight trim) with
    commands on `channels` (a tuple of "xbar", "height")."""

    def __init__(self, mission, channels=("xbar",)):
        for ch in channels:
            if ch not in CHANNEL_OUTPUT:
                raise ValueError(f"channels: expected some of {tuple(CHANNEL_OUTPUT)}, got {ch!r}")
        self.mission = mission
        self.channels = tuple(channels)
        self.op = op = linear.operating_point(mission)
        self.integral = linear.integral_outputs(op)
        self.ni = len(self.integral)
        self.nz = signals.NX + self.ni + signals.NU
        self.tau = LAG_STEPS * mission.config.mission.time_step_s
        self.nc = 3 * len(self.channels)
        self.y_trim = np.array(model.fn("outputs")(op.x0[:signals.NX1])).ravel()
        self.index = {n: signals.STATE.index(n) for n in signals.STATE}
        self._point = self._point_function()
        self._maps = {}

    # ------------------------------------------------------------ the point function
    def command_vector(self, c):
        """(yc, yc', yc'') of Eq. 58 (42, signals.COMMAND) from the channels' (X, V, A):
        the trim's outputs with the channels' changes; zero rates elsewhere (headings at the
        trim's: a move along x keeps Eq. 60's heading, and a height change does not turn)."""
        yc = ca.SX(self.y_trim) if isinstance(c, ca.SX) else np.array(self.y_trim)
        if isinstance(c, ca.SX):
            ycd, ycdd = ca.SX.zeros(signals.NY), ca.SX.zeros(signals.NY)
        else:
            ycd, ycdd = np.zeros(signals.NY), np.zeros(signals.NY)
        for j, ch in enumerate(self.channels):
            k, sign = CHANNEL_OUTPUT[ch]
            yc[k] = yc[k] + sign * c[3 * j]
            ycd[k] = sign * c[3 * j + 1]
            ycdd[k] = sign * c[3 * j + 2]
        if isinstance(c, ca.SX):
            return ca.vertcat(yc, ycd, ycdd), yc
        return np.r_[yc, ycd, ycdd], yc

    def _point_function(self) -> ca.Function:
        op = self.op
        f = system.functions(op.plant)
        law = simulate.control_law(Structure(plant=op.plant, controller_rotor=op.controller_rotor))
        x = ca.SX.sym("x", signals.NX)
        xi = ca.SX.sym("xi", self.ni)
        up = ca.SX.sym("u_p", signals.NU)
        c = ca.SX.sym("c", self.nc)
        xi14 = ca.SX.zeros(signals.NY)
        for j, k in enumerate(self.integral):
            xi14[k] = xi[j]
        cmd, yc = self.command_vector(c)
        res = law(x, up, xi14, cmd, op.air_controller, op.pc, op.a, op.rho, op.ctrl)
        u, y = res[0], res[4]
        zr = f["rotor_state"](x, up, op.a, op.rho, op.air_plant)
        x2d, T = f["accel"](x, u, zr, op.p, op.a, op.rho, op.air_plant)
        x1d = ca.mtimes(model.fn("E")(x[:signals.NX1]), x[signals.NX1:])
        xid = ca.vertcat(*[yc[k] - y[k] for k in self.integral]) if self.ni else ca.SX(0, 1)
        out = ca.vertcat(x1d, x2d, xid, (u - up) / self.tau, T, u)
        ins = ca.vertcat(x, xi, up, c)
        return ca.Function("closed_loop_point", [x, xi, up, c], [out, ca.jacobian(out, ins)],
                           ["x", "xi", "u_p", "c"], ["out", "jac"])

    def jacobians(self, X, XI, UP, C) -> PointJacobians:
        """The closed loop linearized at K points: X (K, 48), XI (K, ni), UP (K, 8: the lagged
        control), C (K, nc)."""
        K = X.shape[0]
        if K not in self._maps:
            self._maps[K] = self._point.map(K)
        out, jac = self._maps[K](np.asarray(X, float).T, np.asarray(XI, float).T.reshape(self.ni, K),
                                 np.asarray(UP, float).T, np.asarray(C, float).T)
        out, jac = np.array(out), np.array(jac)
        nz, nc = self.nz, self.nc
        J = jac.reshape(jac.shape[0], K, nz + nc).transpose(1, 0, 2)  # (K, rows, inputs)
        return PointJacobians(A=J[:, :nz, :nz], Bc=J[:, :nz, nz:], Uz=J[:, nz + 4:, :nz], Uc=J[:, nz + 4:, nz:],
                              Tz=J[:, nz:nz + 4, :nz], Tc=J[:, nz:nz + 4, nz:], F=out[:nz].T)

    # ------------------------------------------------------------ the linear model at the trim
    def trim_state(self) -> np.ndarray:
        """z at the trim: the state, zero integral states, the trim's control as the lagged one."""
        return np.r_[self.op.x0, np.zeros(self.ni), self.op.u0]

    def trim_model(self):
        """The closed loop linearized at the trim on the cable constraints' tangent space
        (twinlift.linear.tangent_basis; the integral and lag states kept): (A, Bc, Tb, pj) with
        z - z_trim = Tb q and pj the PointJacobians of the trim (full coordinates)."""
        pj = self.jacobians(self.op.x0[None], np.zeros((1, self.ni)), self.op.u0[None], np.zeros((1, self.nc)))
        bs = linear.tangent_basis(self.op.x0, self.op.p, self.op.cables)
        from scipy.linalg import block_diag
        Tb = block_diag(bs.T, np.eye(self.ni + signals.NU))
        Lb = block_diag(bs.L, np.eye(self.ni + signals.NU))
        return Lb @ pj.A[0] @ Tb, Lb @ pj.Bc[0], Tb, pj

    def shifted_trim(self, move: dict) -> np.ndarray:
        """z of the trim moved by the channels' displacements (ft): every body's x by xbar's,
        every body's z by minus height's (the closed loop's equilibrium at the target)."""
        z = self.trim_state().copy()
        for ch, d in move.items():
            for b in (1, 2, 3, 4):
                if ch == "xbar":
                    z[self.index[f"x{b}"]] += d
                elif ch == "height":
                    z[self.index[f"z{b}"]] -= d
        return z
