"""Stage 2: the command refined on the flown closed loop (sequential convex programming with
a trust region; docs/optimize.md section 3).

Each iteration flies the current command with twinlift's own compiled step (a mission
whose ``mission.commands`` is the command: the flight twinlift-sim makes of it), reads the
constraints off that flight at the samples (every ``grid.sample_s`` at most, move and
hold), and linearizes the continuous closed loop (twinlift.optimal.closed_loop, exact
CasADi Jacobians) at the flown states of every sample. Between samples the linearization
is held at the mean of its two ends and integrated exactly (matrix exponential), in
normalized time tau = t / T over the move (so the duration T is a parameter like the
jerks: dz/dtau = T f(z, X, X_tau / T, X_tautau / T^2)) and in time over the hold. That
gives the flight's first-order change with the parameters p = (tau-jerks, T), and a convex
subproblem:

    minimize   T + dT (+ weighted effort and swing) + mu * sum(slacks)
    subject to constraint(flight) + G dp within its bounds (+- slack), at every sample
               the command's end conditions (exact, linear in the jerks)
               |dT| <= rho_T, |dw| <= rho_w max|w|          (the trust region)

solved with IPOPT. The step is accepted when the next flight's merit (T + mu x the
largest violation of each constraint group, + the weighted terms) falls by at least a
tenth of what the subproblem predicted; the trust region then grows (prediction good) or
shrinks (poor); a rejected step halves it. The result is the best feasible flight: its
constraints are the flight's own, not a model's.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.linalg import expm

from .. import signals
from ..io import results
from ..aero.frames import DEG
from .closed_loop import ATTITUDES, LOAD_POSITION, LOAD_VELOCITY, ClosedLoop
from .profile import Profile, end_map

#: the constraint groups, their units in the merit, and what the violation is measured in
GROUPS = ("blade angles", "attitudes", "tensions", "hold position", "hold speed")
GROUP_UNITS = {"blade angles": "deg", "attitudes": "deg", "tensions": "klb", "hold position": "ft",
               "hold speed": "ft/s"}
#: merit weight of a violation: seconds of move time per unit (deg, klb, ft, ft/s);
#: engineering choice: large against the ~0.1-1 s steps in T, so feasibility comes first
MU = 100.0
#: a violation below this (in the group's unit) counts as none
FEASIBLE = 1e-6
#: trust-region start and bounds: dT as a fraction of T, dw relative to max |w|
RHO_T0, RHO_W0 = 0.05, 0.05
RHO_MAX_T, RHO_MAX_W = 0.3, 0.5
RHO_MIN = 1e-4
#: the subproblem aims this far inside each bound (deg, deg, klb, and a share of the hold's
#: tolerances): its step then lands inside when the flight differs a little from the
#: prediction; engineering choice (fewer rejected steps at the feasible set's edge)
BACKOFF_DEG, BACKOFF_KLB, BACKOFF_SHARE = 0.1, 0.01, 0.05


@dataclass
class Reference:
    """A flight read at the samples: times ts (s), states X (K, 48), integral states XI,
    controls U (K, 8, rad) and the lagged controls UP (u at t - tau, closed_loop.LAG_STEPS),
    tensions TT (K, 4, lb), commands C (K, nc, physical), the number of move samples k_end
    (ts[k_end] = T), and the run."""

    ts: np.ndarray
    X: np.ndarray
    XI: np.ndarray
    U: np.ndarray
    UP: np.ndarray
    TT: np.ndarray
    C: np.ndarray
    k_end: int
    run: object = field(repr=False)


@dataclass
class Limits:
    """The constraints in internal units."""

    u_lo: np.ndarray
    u_hi: np.ndarray
    att: np.ndarray          # (4,) rad: roll, pitch, roll, pitch
    tension: float           # lb
    target: np.ndarray       # (3,) load position at rest (ft)
    pos_tol: float
    vel_tol: float


@dataclass
class Iteration:
    k: int
    T: float
    merit: float
    violations: dict
    accepted: bool
    ratio: float
    qp_status: str = ""
    qp_iterations: int = 0
    rho_T: float = 0.0
    rho_w: float = 0.0
    wall_s: float = 0.0


@dataclass
class Outcome:
    profile: Profile
    reference: Reference
    violations: dict
    merit: float
    history: list
    converged: bool
    reason: str
    ipopt_iterations: int
    wall_s: float
    last_qp: dict = field(default_factory=dict)

    @property
    def feasible(self) -> bool:
        return all(v <= FEASIBLE for v, _ in self.violations.values())


def _internal(name: str, values: np.ndarray) -> np.ndarray:
    unit = results.column_units()[name]
    return values * DEG if unit.startswith("deg") else values


class Refinement:
    """Stage 2 for a ClosedLoop `cl`, a spec (twinlift.optimal.spec.Spec's config) and a
    flight function fly(profile) -> twinlift.Run of the command with the hold."""

    def __init__(self, cl: ClosedLoop, cfg, limits: Limits, fly, log=None):
        self.cl, self.cfg, self.lim, self.fly, self.log = cl, cfg, limits, fly, log or (lambda s: None)
        ix = cl.index
        self.i_att = [ix[n] for n in ATTITUDES]
        self.i_p4 = [ix[n] for n in LOAD_POSITION]
        self.i_v4 = [ix[n] for n in LOAD_VELOCITY]
        self.i_x1, self.i_x2, self.i_y1, self.i_y2 = ix["x1"], ix["x2"], ix["y1"], ix["y2"]
        self.offset0 = None  # the load's trim offset from the helicopters' mid-point (x, y)

    # ------------------------------------------------------------ samples and reference
    def sub_samples(self, profile: Profile) -> int:
        return max(1, math.ceil(profile.T / profile.N / self.cfg.grid.sample_s - 1e-9))

    def sample_times(self, profile: Profile):
        ms = self.sub_samples(profile)
        K = profile.N * ms
        hold = self.cfg.end.hold_s
        nh = max(1, math.ceil(hold / self.cfg.grid.sample_s - 1e-9))
        ts = np.r_[np.arange(K + 1) / K * profile.T, profile.T + np.arange(1, nh + 1) * hold / nh]
        return ts, K, ms

    def reference(self, run, profile: Profile) -> Reference:
        s = run.series
        t = s["t"].to_numpy()
        ts, K, _ = self.sample_times(profile)

        def sample(names):
            return np.column_stack([np.interp(ts, t, _internal(n, s[n].to_numpy())) for n in names])
        X = sample(signals.STATE)
        U = sample(signals.CONTROLS)
        UP = np.column_stack([np.interp(ts - self.cl.tau, t, _internal(n, s[n].to_numpy())) for n in signals.CONTROLS])
        TT = sample(("T1", "T2", "T3", "T4"))
        # the step's integral states: xi_{k+1} = xi_k + dt (yc_k - y_k)
        dt = float(t[1] - t[0])
        err = np.column_stack([s[f"yc_{signals.OUTPUTS[k]}"].to_numpy() - s[f"y_{signals.OUTPUTS[k]}"].to_numpy()
                               for k in self.cl.integral])
        xi = np.vstack([np.zeros((1, err.shape[1])), np.cumsum(err, axis=0)[:-1] * dt])
        XI = np.column_stack([np.interp(ts, t, xi[:, j]) for j in range(xi.shape[1])])
        C = np.column_stack([v for ch in self.cl.channels for v in profile.at(ts, ch)[:3]])
        if self.offset0 is None:
            self.offset0 = np.array([X[0, self.i_p4[0]] - (X[0, self.i_x1] + X[0, self.i_x2]) / 2,
                                     X[0, self.i_p4[1]] - (X[0, self.i_y1] + X[0, self.i_y2]) / 2])
        return Reference(ts, X, XI, U, UP, TT, C, K, run)

    # ------------------------------------------------------------ constraints of a flight
    def violations(self, ref: Reference) -> dict:
        """{group: (largest violation (unit of GROUP_UNITS), time of it (s))} of a flight."""
        lim = self.lim
        out = {}
        v = np.maximum(lim.u_lo - ref.U, ref.U - lim.u_hi).max(axis=1) / DEG
        out["blade angles"] = v
        out["attitudes"] = (np.abs(ref.X[:, self.i_att]) - lim.att).max(axis=1) / DEG
        out["tensions"] = (lim.tension - ref.TT).max(axis=1) / 1000.0
        hold = np.arange(ref.ts.size) >= ref.k_end
        pos = np.full(ref.ts.size, -np.inf)
        vel = np.full(ref.ts.size, -np.inf)
        pos[hold] = np.linalg.norm(ref.X[hold][:, self.i_p4] - lim.target, axis=1) - lim.pos_tol
        vel[hold] = np.linalg.norm(ref.X[hold][:, self.i_v4], axis=1) - lim.vel_tol
        out["hold position"], out["hold speed"] = pos, vel
        return {g: (max(float(a.max()), 0.0), float(ref.ts[int(np.argmax(a))])) for g, a in out.items()}

    def extras(self, ref: Reference, profile: Profile) -> float:
        """The weighted effort and swing terms of the objective (s)."""
        o = self.cfg.objective
        if o.minimize == "time":
            return 0.0
        w = self._quadrature(ref)
        e = ((ref.U - self.cl.op.u0) / DEG) ** 2
        sw = self._swing(ref.X) ** 2
        return float(o.effort_weight_s_per_deg2s * w @ e.sum(axis=1) + o.swing_weight_s_per_ft2s * w @ sw.sum(axis=1))

    def _quadrature(self, ref):
        ts = ref.ts
        w = np.zeros(ts.size)
        d = np.diff(ts)
        w[:-1] += d / 2
        w[1:] += d / 2
        return w

    def _swing(self, X):
        xbar = (X[:, self.i_x1] + X[:, self.i_x2]) / 2
        ybar = (X[:, self.i_y1] + X[:, self.i_y2]) / 2
        return np.column_stack([X[:, self.i_p4[0]] - xbar - self.offset0[0], X[:, self.i_p4[1]] - ybar - self.offset0[1]])

    def merit(self, ref, profile, viol) -> float:
        return profile.T + self.extras(ref, profile) + MU * sum(v for v, _ in viol.values())

    # ------------------------------------------------------------ sensitivities
    def sensitivities(self, ref: Reference, profile: Profile):
        """(S (K, nz, np): d z / d p at the samples, Cphys (K, nc, np): d c / d p (physical
        commands), the point Jacobians)."""
        cl = self.cl
        pj = cl.jacobians(ref.X, ref.XI, ref.UP, ref.C)
        nz, nch, N = cl.nz, len(cl.channels), profile.N
        T = profile.T
        n_p = nch * N + 1
        ms = self.sub_samples(profile)
        K = ref.k_end
        dtau = 1.0 / K
        # augmented state: dz (nz), per channel (dX, dX_tau, dX_tautau); inputs: jerks (nch), dT
        na = nz + 3 * nch
        nb = na + nch + 1
        Xt = ref.C[:, 1::3] * T           # X_tau = V T at each sample
        Xtt = ref.C[:, 2::3] * T ** 2     # X_tautau = A T^2

        # the augmented linear system at every move sample, in tau: M (K + 1, nb, nb)
        Mm = np.zeros((K + 1, nb, nb))
        Mm[:, :nz, :nz] = T * pj.A[:K + 1]
        P = pj.F[:K + 1].copy()
        for c in range(nch):
            bX, bV, bA = (pj.Bc[:K + 1, :, 3 * c + i] for i in range(3))
            o = nz + 3 * c
            Mm[:, :nz, o], Mm[:, :nz, o + 1], Mm[:, :nz, o + 2] = T * bX, bV, bA / T
            Mm[:, o, o + 1] = Mm[:, o + 1, o + 2] = Mm[:, o + 2, na + c] = 1.0
            P -= bV * Xt[:K + 1, c:c + 1] / T + 2.0 * bA * Xtt[:K + 1, c:c + 1] / T ** 2
        Mm[:, :nz, nb - 1] = P
        S = np.zeros((ref.ts.size, na, n_p))
        Sk = np.zeros((na, n_p))
        for i in range(K):
            E = _magnus_step(Mm, i, dtau)
            k = i // ms
            Sk = E[:na, :na] @ Sk
            for c in range(nch):
                Sk[:, c * N + k] += E[:na, na + c]
            Sk[:, -1] += E[:na, nb - 1]
            S[i + 1] = Sk
        # the hold, in time: the command at its target, its rates zero
        nh = ref.ts.size - K
        Mh = np.zeros((nh, na, na))
        Mh[:, :nz, :nz] = pj.A[K:]
        for c in range(nch):
            Mh[:, :nz, nz + 3 * c] = pj.Bc[K:, :, 3 * c]
        for i in range(nh - 1):
            ds = ref.ts[K + i + 1] - ref.ts[K + i]
            Sk = _magnus_step(Mh, i, ds) @ Sk
            for c in range(nch):
                Sk[nz + 3 * c + 1:nz + 3 * c + 3] = 0.0
            S[K + i + 1] = Sk
        # physical command deviations: (dX, dX_tau / T - X_tau dT / T^2, dX_tautau / T^2 - 2 X_tautau dT / T^3)
        Cp = np.zeros((ref.ts.size, 3 * nch, n_p))
        for c in range(nch):
            o = nz + 3 * c
            Cp[:, 3 * c] = S[:, o]
            Cp[:K + 1, 3 * c + 1] = S[:K + 1, o + 1] / T
            Cp[:K + 1, 3 * c + 1, -1] -= Xt[:K + 1, c] / T ** 2
            Cp[:K + 1, 3 * c + 2] = S[:K + 1, o + 2] / T ** 2
            Cp[:K + 1, 3 * c + 2, -1] -= 2.0 * Xtt[:K + 1, c] / T ** 3
        return S[:, :nz], Cp, pj

    # ------------------------------------------------------------ the convex subproblem
    def subproblem(self, ref, profile, rho_T, rho_w, freeze_T: bool = False):
        """(dp, predicted merit, IPOPT status, iterations, slacks) of the convex subproblem.

        Rows of the linear path constraints that cannot reach their bound within the trust
        region (|row| . max |dp| short of the gap) are left out: they cannot bind."""
        cfg, lim, cl = self.cfg, self.lim, self.cl
        Sz, Cp, pj = self.sensitivities(ref, profile)
        n_p = Sz.shape[2]
        N = profile.N
        K = ref.ts.size
        wmax = max(float(np.abs(profile.vector()[:-1]).max()), 1e-9)
        scale = np.r_[np.full(n_p - 1, wmax), 1.0]
        step = np.r_[np.full(n_p - 1, rho_w), 0.0 if freeze_T else rho_T * profile.T]  # max |dq| (scaled)
        Gu = ((pj.Uz @ Sz + pj.Uc @ Cp) * scale).reshape(-1, n_p)         # (K 8, n_p), per dq
        Gt = ((pj.Tz @ Sz + pj.Tc @ Cp) * scale).reshape(-1, n_p)
        Ga = (Sz[:, self.i_att] * scale).reshape(-1, n_p)
        # rows: G dq - unit * slack <= b
        rows, rhs, grp = [], [], []
        bd, bt = BACKOFF_DEG * DEG, BACKOFF_KLB * 1000.0
        for G, g0, lo, hi, unit, gi in ((Gu, ref.U.ravel(), np.tile(lim.u_lo, K) + bd, np.tile(lim.u_hi, K) - bd, DEG, 0),
                                         (Ga, ref.X[:, self.i_att].ravel(), -np.tile(lim.att, K) + bd,
                                          np.tile(lim.att, K) - bd, DEG, 1),
                                         (Gt, ref.TT.ravel(), np.full(K * 4, lim.tension + bt), None, 1000.0, 2)):
            reach = np.abs(G) @ step
            up = (hi - g0) if hi is not None else None
            dn = g0 - lo
            for side, gap, sign in ((0, up, 1.0), (1, dn, -1.0)):
                if gap is None:
                    continue
                keep = gap <= reach + 1e-12
                if keep.any():
                    rows.append(sign * G[keep])
                    rhs.append(gap[keep])
                    grp.append(np.full(int(keep.sum()), gi))
                    unit_col = unit
                    rows[-1] = np.column_stack([rows[-1], -np.full(int(keep.sum()), unit_col)])
        ng = len(GROUPS)
        x = ca.MX.sym("x", n_p + ng)
        dq, sl = x[:n_p], x[n_p:]
        cons, lbg, ubg = [], [], []
        if rows:
            R = np.vstack(rows)
            gidx = np.concatenate(grp)
            # the slack column goes to each row's group
            A = np.zeros((R.shape[0], n_p + ng))
            A[:, :n_p] = R[:, :n_p]
            A[np.arange(R.shape[0]), n_p + gidx] = R[:, n_p]
            cons.append(ca.mtimes(ca.DM(A), x))
            lbg.append(np.full(R.shape[0], -np.inf))
            ubg.append(np.concatenate(rhs))
        hold = np.flatnonzero(np.arange(K) >= ref.k_end)
        if hold.size:
            nh = hold.size
            for idx, tol, k in ((self.i_p4, lim.pos_tol * (1 - BACKOFF_SHARE), 3),
                                (self.i_v4, lim.vel_tol * (1 - BACKOFF_SHARE), 4)):
                base = ref.X[hold][:, idx] - (lim.target if k == 3 else 0.0)
                G = (Sz[hold][:, idx] * scale).reshape(-1, n_p)
                e = base.ravel() + ca.mtimes(ca.DM(G), dq)
                sq = ca.sum1(ca.reshape(e ** 2, 3, nh))
                cons.append(sq.T - (tol + sl[k]) ** 2)
                lbg.append(np.full(nh, -np.inf))
                ubg.append(np.zeros(nh))
        Mend = end_map(N)
        for c, ch in enumerate(cl.channels):
            wc = profile.w[ch] + wmax * dq[c * N:(c + 1) * N]
            cons.append(ca.mtimes(ca.DM(Mend), wc) - np.array([profile.targets[ch], 0.0, 0.0]))
            lbg.append(np.zeros(3))
            ubg.append(np.zeros(3))
        T = profile.T
        dT = dq[n_p - 1]
        obj = T + dT + MU * ca.sum1(sl)
        o = cfg.objective
        if o.minimize != "time":
            wq = self._quadrature(ref)
            e = (ref.U - cl.op.u0).ravel() / DEG + ca.mtimes(ca.DM(Gu / DEG), dq)
            obj += o.effort_weight_s_per_deg2s * ca.dot(np.repeat(wq, signals.NU), e ** 2)
            sw0 = self._swing(ref.X)
            srow = np.zeros((2, Sz.shape[1]))
            srow[0, self.i_p4[0]], srow[0, self.i_x1], srow[0, self.i_x2] = 1.0, -0.5, -0.5
            srow[1, self.i_p4[1]], srow[1, self.i_y1], srow[1, self.i_y2] = 1.0, -0.5, -0.5
            sw = sw0.ravel() + ca.mtimes(ca.DM(((srow @ Sz) * scale).reshape(-1, n_p)), dq)
            obj += o.swing_weight_s_per_ft2s * ca.dot(np.repeat(wq, 2), sw ** 2)
        reg = 1e-8 * ca.sumsqr(dq)
        lbx = np.r_[-step, np.zeros(ng)]
        ubx = np.r_[step, np.full(ng, np.inf)]
        lbx[n_p - 1] = max(lbx[n_p - 1], 1.0 - T)
        solver = ca.nlpsol("refine_step", "ipopt", {"x": x, "f": obj + reg, "g": ca.vertcat(*cons)},
                           {"print_time": False, "ipopt.sb": "yes", "ipopt.print_level": 0,
                            "ipopt.max_iter": cfg.solver.max_iterations, "ipopt.tol": cfg.solver.tolerance})
        sol = solver(x0=np.zeros(n_p + ng), lbx=lbx, ubx=ubx, lbg=np.concatenate(lbg), ubg=np.concatenate(ubg))
        st = solver.stats()
        xv = np.asarray(sol["x"], float).ravel()
        pred = float(ca.Function("f", [x], [obj])(xv))
        return xv[:n_p] * scale, pred, st["return_status"], int(st["iter_count"]), xv[n_p:]

    # ------------------------------------------------------------ the iteration
    def run(self, profile: Profile, first_run=None) -> Outcome:
        t0 = time.perf_counter()
        cfg = self.cfg
        run = first_run if first_run is not None else self.fly(profile)
        ref = self.reference(run, profile)
        viol = self.violations(ref)
        merit = self.merit(ref, profile, viol)
        best = (profile, ref, viol, merit) if self._feasible(viol) else None
        history = [Iteration(0, profile.T, merit, viol, True, float("nan"))]
        self.log(_line(0, profile.T, merit, viol, "start"))
        rho_T, rho_w = RHO_T0, RHO_W0
        ipopt_its = 0
        # an infeasible start is first repaired at its duration (freeze); only if the
        # subproblem cannot repair it so may the duration change
        freeze = not self._feasible(viol)
        converged, reason = False, "closed_loop_iterations reached"
        last_qp = {}
        for k in range(1, cfg.solver.closed_loop_iterations + 1):
            tk = time.perf_counter()
            dp, pred, status, its, slack = self.subproblem(ref, profile, rho_T, rho_w, freeze)
            ipopt_its += its
            if freeze and slack.sum() > 0.8 * sum(v for v, _ in viol.values()):
                freeze = False  # at this duration the violation hardly falls: the duration must change
                dp, pred, status, its2, slack = self.subproblem(ref, profile, rho_T, rho_w, False)
                ipopt_its += its2
            last_qp = {"status": status, "iterations": its,
                       "slack": {g: float(s) for g, s in zip(GROUPS, slack)}}
            trial = profile.with_vector(profile.vector() + dp)
            if trial.T <= 0:
                rho_T, rho_w = rho_T / 2, rho_w / 2
                continue
            trun = self.fly(trial)
            tref = self.reference(trun, trial)
            tviol = self.violations(tref)
            tmerit = self.merit(tref, trial, tviol)
            predicted = merit - pred
            actual = merit - tmerit
            ratio = actual / predicted if predicted > 1e-12 else (1.0 if actual >= -1e-12 else -1.0)
            accepted = ratio >= 0.1 and actual > -1e-9
            history.append(Iteration(k, trial.T, tmerit, tviol, accepted, ratio, status, its, rho_T, rho_w,
                                     time.perf_counter() - tk))
            self.log(_line(k, trial.T, tmerit, tviol, f"ratio {ratio:.2f} {'accepted' if accepted else 'rejected'}"))
            step_T = abs(trial.T - profile.T)
            if accepted:
                profile, ref, viol, merit = trial, tref, tviol, tmerit
                if self._feasible(viol):
                    freeze = False
                if self._feasible(viol) and (best is None or merit < best[3]):
                    best = (profile, ref, viol, merit)
                if ratio > 0.75:
                    rho_T, rho_w = min(2 * rho_T, RHO_MAX_T), min(2 * rho_w, RHO_MAX_W)
                elif ratio < 0.25:
                    rho_T, rho_w = rho_T / 2, rho_w / 2
                if self._feasible(viol) and step_T < cfg.solver.time_tolerance_s and predicted < cfg.solver.time_tolerance_s:
                    converged, reason = True, f"converged: the duration changed by {step_T:.3g} s"
                    break
            else:
                rho_T, rho_w = rho_T / 2, rho_w / 2
            if self._feasible(viol) and rho_T * profile.T < cfg.solver.time_tolerance_s:
                converged, reason = True, (f"converged: the trust region allows less than "
                                           f"solver.time_tolerance_s = {cfg.solver.time_tolerance_s:g} s of change")
                break
            if rho_T < RHO_MIN and rho_w < RHO_MIN:
                converged = self._feasible(viol)
                reason = "trust region below 1e-4: no better flight nearby"
                break
        if best is None:
            best = (profile, ref, viol, merit)
        p, r, v, mt = best
        return Outcome(p, r, v, mt, history, converged, reason, ipopt_its, time.perf_counter() - t0, last_qp)

    @staticmethod
    def _feasible(viol) -> bool:
        return all(v <= FEASIBLE for v, _ in viol.values())


_G = np.sqrt(3.0) / 6.0


def _magnus_step(M, i: int, h: float) -> np.ndarray:
    """exp of the fourth-order Magnus expansion over [t_i, t_i+1] of x' = M(t) x, M sampled
    at equal spacing h (M: (n, m, m)): M at the two Gauss points from the cubic through the
    four nearest samples (fewer at the ends), Omega = h (M1 + M2) / 2 + sqrt(3) h^2 [M2, M1] / 12."""
    n = M.shape[0]
    if n < 2:
        return expm(M[0] * h)
    lo = min(max(i - 1, 0), max(n - 4, 0))
    nodes = np.arange(lo, min(lo + 4, n))
    x = nodes - i                       # sample positions in units of h, relative to t_i
    pts = []
    for th in (0.5 - _G, 0.5 + _G):
        wts = np.array([np.prod([(th - x[m]) / (x[j] - x[m]) for m in range(len(x)) if m != j])
                        for j in range(len(x))])
        pts.append(np.tensordot(wts, M[nodes], axes=1))
    M1, M2 = pts
    om = (h / 2.0) * (M1 + M2) + (np.sqrt(3.0) / 12.0) * h ** 2 * (M2 @ M1 - M1 @ M2)
    return expm(om)


def _line(k, T, merit, viol, note) -> str:
    worst = max(viol.items(), key=lambda kv: kv[1][0])
    w = f"worst {worst[0]} {worst[1][0]:.3g} {GROUP_UNITS[worst[0]]} at t = {worst[1][1]:.1f} s" \
        if worst[1][0] > FEASIBLE else "feasible"
    return f"closed loop {k:3d}: T = {T:8.3f} s, merit {merit:9.3f}, {w} ({note})"
