"""The optimizer's sequence: check the spec against the machine, build the closed loop,
make the initial guess (the quintic, or stage 1 on the trim's linear model), refine it on
the flown closed loop (stage 2), fly the paper's quintic beside it for comparison.
docs/optimize.md describes the formulation; twinlift.optimize (twinlift.optimal.optimize) is the entry point.
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.linalg import expm

from .. import signals
from ..aero.frames import DEG
from ..errors import ConfigError, InfeasibleError
from . import shooting
from .closed_loop import ATTITUDES, LOAD_POSITION, ClosedLoop
from .profile import Profile
from .refine import GROUP_UNITS, Limits, Refinement

#: the commands file and the mission the optimizer writes (their names in DIR)
COMMANDS_FILE = "commands.csv"
MISSION_FILE = "mission.yaml"
#: rows of the commands file per command interval (besides the breaks): a readable table;
#: the interpolant reproduces the command exactly with any number (its breaks are rows)
ROWS_PER_INTERVAL = 10
#: the share of the machine's available memory a spec may take
MEMORY_SHARE = 0.5
#: stage 1 checks the path constraints at this many points per interval
STAGE1_SUBSAMPLES = 4


@dataclass
class Stage:
    name: str
    status: str
    iterations: int
    wall_s: float
    T: float
    detail: dict = field(default_factory=dict)


@dataclass
class Solution:
    """What the optimizer found: the profile, the final flight (Run) and its reference,
    the quintic's flight, the stages' records, the estimate made before solving."""

    spec: object
    profile: Profile
    run: object
    outcome: object
    quintic_run: object
    quintic_T: float
    stages: list
    estimate: dict
    limits: Limits
    wall_s: float
    mission_doc: dict
    base_mission: str
    flyer: object = field(default=None, repr=False)


def _channel_keys():
    return {"xbar": "xbar_ft", "height": "height_ft"}


class Flyer:
    """Flies a profile as a mission with mission.commands (the file in `folder`), the
    base mission's everything else: the flight twinlift-sim makes of mission.yaml."""

    def __init__(self, base, spec, folder: Path):
        self.base, self.spec, self.folder = base, spec, Path(folder)
        self.dt = base.config.mission.time_step_s
        self.flights = 0
        self.wall_s = 0.0

    def end_time(self, T: float) -> float:
        n = math.ceil((T + self.spec.config.end.hold_s) / self.dt - 1e-9)
        return n * self.dt

    def document(self, profile: Profile) -> dict:
        doc = copy.deepcopy(self.base._document)
        m = doc.setdefault("mission", {})
        m.pop("segments", None)
        m.pop("route", None)
        m["end_time_s"] = float(self.end_time(profile.T))
        keys = _channel_keys()
        cols = {}
        from ..control.command_table import RATE_KEYS
        for ch in profile.channels:
            cols[keys[ch]] = None
            for r in RATE_KEYS[keys[ch]]:
                cols[r] = None
        m["commands"] = {"file": COMMANDS_FILE, "time_column": "t_s", "columns": cols}
        return doc

    def write(self, profile: Profile, folder: Path | None = None, header: str | None = None) -> dict:
        """Write commands.csv and mission.yaml of a profile into folder; the document."""
        from ..control.command_table import write_csv
        import yaml
        folder = Path(folder or self.folder)
        end = self.end_time(profile.T)
        t = profile.rows(ROWS_PER_INTERVAL, self.spec.config.end.hold_s, end)
        write_csv(folder / COMMANDS_FILE, t, profile.table_columns(t), header=header)
        doc = self.document(profile)
        text = yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)
        lead = "# written by twinlift-optimize: the optimal command (commands.csv) flown by the paper's controller\n"
        (folder / MISSION_FILE).write_text(lead + (f"# {header.splitlines()[0]}\n" if header else "") + text)
        return doc

    def __call__(self, profile: Profile):
        from ..flight.mission import Mission
        t0 = time.perf_counter()
        self.write(profile)
        run = Mission.from_yaml(self.folder / MISSION_FILE).run()
        self.flights += 1
        self.wall_s += time.perf_counter() - t0
        return run


def check_base(base, spec) -> None:
    """What the optimizer needs of the base mission, or ConfigError naming the spec's key."""
    c = base.config
    where = f"{spec.source}: mission"
    if c.trim.airspeed_kt != 0.0:
        raise ConfigError(f"{where}: expected a base mission that starts at rest (trim.airspeed_kt = 0), "
                          f"got trim.airspeed_kt = {c.trim.airspeed_kt:g} in {spec.config.mission}")
    if c.atmosphere.gusts or c.atmosphere.turbulence is not None:
        raise ConfigError(f"{where}: expected calm air or a steady wind in {spec.config.mission} (the optimizer "
                          "refines on repeatable flights), got gusts or turbulence")
    if c.system.rotor_model != "quasi_steady":
        raise ConfigError(f"{where}: expected system.rotor_model quasi_steady in {spec.config.mission} (the "
                          f"optimizer's linearization has the quasi-steady rotor), got {c.system.rotor_model}")
    if c.mission.controller.kind != "paper":
        raise ConfigError(f"{where}: expected mission.controller.kind paper in {spec.config.mission} (the optimizer's "
                          f"closed loop is the paper's law), got {c.mission.controller.kind}")
    if c.mission.sensors is not None:
        raise ConfigError(f"{where}: expected no mission.sensors in {spec.config.mission} (the optimizer's closed "
                          "loop measures the state exactly), got a sensors section")
    if c.system.cables != "inelastic":
        raise ConfigError(f"{where}: expected system.cables inelastic in {spec.config.mission}, got "
                          f"{c.system.cables}")


def limits(base, spec, cl: ClosedLoop, targets: dict) -> Limits:
    k = spec.config.constraints
    lo, hi = base.limits
    margin = k.blade_angle_margin_deg * DEG
    u_lo, u_hi = np.r_[lo, lo] + margin, np.r_[hi, hi] - margin
    if np.any(u_lo >= u_hi):
        raise ConfigError(f"{spec.source}: constraints.blade_angle_margin_deg: expected a margin that leaves room "
                          f"inside the limits, got {k.blade_angle_margin_deg:g} deg")
    bad = (cl.op.u0 < u_lo) | (cl.op.u0 > u_hi)
    if bad.any():
        j = int(np.flatnonzero(bad)[0])
        raise InfeasibleError(f"{spec.source}: infeasible before solving: the trim's {signals.CONTROLS[j]} = "
                              f"{cl.op.u0[j] / DEG:.2f} deg is outside its limits with the margin "
                              f"(constraints.blade_angle_margin_deg = {k.blade_angle_margin_deg:g} deg)")
    att = np.array([k.max_roll_deg, k.max_pitch_deg, k.max_roll_deg, k.max_pitch_deg]) * DEG
    x0 = cl.op.x0
    a0 = np.abs(x0[[cl.index[n] for n in ATTITUDES]])
    if np.any(a0 > att):
        j = int(np.argmax(a0 - att))
        key = "max_roll_deg" if j % 2 == 0 else "max_pitch_deg"
        raise InfeasibleError(f"{spec.source}: infeasible before solving: the trim's {ATTITUDES[j]} = "
                              f"{a0[j] / DEG:.2f} deg is beyond constraints.{key}")
    target = x0[[cl.index[n] for n in LOAD_POSITION]].copy()
    target[0] += targets.get("xbar", 0.0)
    target[2] -= targets.get("height", 0.0)
    return Limits(u_lo, u_hi, att, k.min_tension_lb, target, spec.config.end.position_tolerance_ft,
                  spec.config.end.speed_tolerance_fps)


def estimate(spec, cl: ClosedLoop, targets: dict) -> dict:
    """The solve's size, memory and wall time before it starts, from the grid and a timed
    evaluation of the closed loop's Jacobians at the trim (this machine, now)."""
    cfg = spec.config
    N = cfg.grid.intervals
    nch = len(targets)
    T = 1.5 * cfg.initial_guess.duration_s  # the refinement may lengthen the guess
    ms = max(1, math.ceil(T / N / cfg.grid.sample_s - 1e-9))
    K = N * ms + max(1, math.ceil(cfg.end.hold_s / cfg.grid.sample_s - 1e-9)) + 1
    n_p = nch * N + 1
    na = cl.nz + 3 * nch
    nin = cl.nz + cl.nc + signals.NU
    per_point = 8 * (2 * na * n_p + 3 * 16 * n_p + (cl.nz + 12) * nin + 3 * cl.nz ** 2 + 4 * (na + nch + 1) ** 2)
    memory = K * per_point + 16 * K * 16 * n_p * 3  # arrays, and the subproblem's dense rows
    z0 = cl.trim_state()
    reps = 16
    t0 = time.perf_counter()
    cl.jacobians(np.repeat(z0[None, :signals.NX], reps, 0), np.zeros((reps, cl.ni)), np.repeat(cl.op.u0[None], reps, 0),
                 np.zeros((reps, cl.nc)))
    t_point = (time.perf_counter() - t0) / reps
    t_flight = (T + cfg.end.hold_s) / cl.mission.config.mission.time_step_s * 2e-4 + 1.0
    iters = max(1, cfg.solver.closed_loop_iterations)
    wall = iters * (K * (t_point + 5e-4) + t_flight + K * n_p * 2e-6 * 16)
    try:
        avail = _available_memory()
    except OSError:
        avail = None
    return {"samples": int(K), "parameters": int(n_p), "memory_bytes": float(memory),
            "available_bytes": None if avail is None else float(avail), "seconds_per_point": t_point,
            "wall_s": float(wall), "closed_loop_iterations": iters}


def _available_memory() -> int:
    with open("/proc/meminfo") as fh:
        for line in fh:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    raise OSError("no MemAvailable in /proc/meminfo")


def check_size(spec, est: dict) -> None:
    cfg = spec.config
    if est["available_bytes"] is not None and est["memory_bytes"] > MEMORY_SHARE * est["available_bytes"]:
        raise ConfigError(f"{spec.source}: grid: too large for this machine: about {est['memory_bytes'] / 2**30:.1f} GiB "
                          f"for {est['samples']:,} samples x {est['parameters']} parameters, more than half of the "
                          f"{est['available_bytes'] / 2**30:.1f} GiB available; use fewer grid.intervals or a larger "
                          f"grid.sample_s")
    if est["wall_s"] > cfg.solver.max_wall_s:
        raise ConfigError(f"{spec.source}: grid: too large for this machine: about {est['wall_s']:,.0f} s "
                          f"({est['closed_loop_iterations']} flights of {est['samples']:,} samples at "
                          f"{1e3 * est['seconds_per_point']:.1f} ms each), more than solver.max_wall_s = "
                          f"{cfg.solver.max_wall_s:g} s; use a larger grid.sample_s, fewer "
                          f"solver.closed_loop_iterations or raise solver.max_wall_s")


def stage1(spec, cl: ClosedLoop, lim: Limits, targets: dict, guess: Profile, log) -> tuple[Profile, Stage]:
    """The minimum-time move of the closed loop linearized at the trim
    (twinlift.optimal.shooting): the initial guess of stage 2 when initial_guess.kind is linear_model."""
    cfg = spec.config
    A, Bc, Tb, pj = cl.trim_model()
    chans = list(targets)
    nq, nch = A.shape[0], len(chans)
    nz = nq + 3 * nch
    Aa = np.zeros((nz, nz))
    Aa[:nq, :nq] = A
    Ba = np.zeros((nz, nch))
    for c in range(nch):
        o = nq + 3 * c
        Aa[:nq, o:o + 3] = Bc[:, 3 * c:3 * c + 3]
        Aa[o, o + 1] = Aa[o + 1, o + 2] = 1.0
        Ba[o + 2, c] = 1.0
    full = np.zeros((cl.nz, nz))
    full[:, :nq] = Tb  # z - z_trim (full coordinates) = full @ zeta
    cmd = np.zeros((cl.nc, nz))
    for c in range(nch):
        cmd[3 * c:3 * c + 3, nq + 3 * c:nq + 3 * c + 3] = np.eye(3)
    Cu = pj.Uz[0] @ full + pj.Uc[0] @ cmd
    Ct = pj.Tz[0] @ full + pj.Tc[0] @ cmd
    Catt = full[[cl.index[n] for n in ATTITUDES]]
    u0, T0 = cl.op.u0, cl.op.T0
    att0 = cl.op.x0[[cl.index[n] for n in ATTITUDES]]
    att = np.maximum(lim.att - cfg.initial_guess.attitude_margin_deg * DEG, np.abs(att0) + 0.5 * DEG)
    big = 1e9
    path = [shooting.PathBound(Cu, np.zeros((8, nch)), lim.u_lo - u0, lim.u_hi - u0, tuple(signals.CONTROLS)),
            shooting.PathBound(Catt, np.zeros((4, nch)), -att - att0, att - att0, ATTITUDES),
            shooting.PathBound(Ct, np.zeros((4, nch)), np.full(4, lim.tension) - T0, np.full(4, big), ("T1", "T2", "T3", "T4"))]
    # the end: each command at its target and at rest; the load within its tolerances over the hold
    E = np.zeros((3 * nch, nz))
    e = np.zeros(3 * nch)
    for c, ch in enumerate(chans):
        E[3 * c:3 * c + 3, nq + 3 * c:nq + 3 * c + 3] = np.eye(3)
        e[3 * c] = targets[ch]
    z_target = np.zeros(nz)
    shift = cl.shifted_trim(targets) - cl.trim_state()
    z_target[:nq] = np.linalg.lstsq(Tb, shift, rcond=None)[0]
    z_target[[nq + 3 * c for c in range(nch)]] = [targets[ch] for ch in chans]
    A_hold = Aa.copy()
    for c in range(nch):
        o = nq + 3 * c
        A_hold[o:o + 3, :] = 0.0
    Cp = full[[cl.index[n] for n in LOAD_POSITION]]
    Cv = full[[cl.index[n] for n in ("xd4", "yd4", "zd4")]]
    balls = []
    ns = max(1, math.ceil(cfg.end.hold_s / cfg.grid.sample_s))
    for s in np.linspace(0.0, cfg.end.hold_s, ns + 1):
        Es = expm(A_hold * s)
        balls.append(shooting.Ball(Cp @ Es, Cp @ z_target, lim.pos_tol, "hold position"))
        balls.append(shooting.Ball(Cv @ Es, np.zeros(3), lim.vel_tol, "hold speed"))
    N = cfg.grid.intervals
    Tg = guess.T
    w_phys = np.vstack([guess.w[ch] / Tg ** 3 for ch in chans])
    log(f"stage 1: the closed loop linearized at the trim ({nq} states + {3 * nch} command states), "
        f"{N} intervals x {STAGE1_SUBSAMPLES} samples, from the quintic of {Tg:g} s")
    res = shooting.min_time(Aa, Ba, np.zeros(nz), N, STAGE1_SUBSAMPLES, path, E, e, balls, T_guess=Tg,
                            w_guess=w_phys, T_bounds=(1.0, 4.0 * Tg), rho=1e-6,
                            max_iter=cfg.solver.max_iterations, tol=cfg.solver.tolerance)
    stage = Stage("linear model (stage 1)", res.status, res.iterations, res.wall_s, res.T,
                  {"states": int(nz), "intervals": N, "samples_per_interval": STAGE1_SUBSAMPLES})
    log(f"stage 1: IPOPT {res.status} after {res.iterations} iterations ({res.wall_s:.1f} s): T = {res.T:.3f} s")
    if not res.success:
        why = binding_of_stage1(res, path, N)
        raise InfeasibleError(f"{spec.source}: infeasible on the trim's linear model: IPOPT {res.status} after "
                              f"{res.iterations} iterations; {why}")
    w = {ch: res.w[c] * res.T ** 3 for c, ch in enumerate(chans)}
    prof = Profile.quintic(targets, res.T, N)
    # the same ends, exactly (the shooting's are to IPOPT's tolerance)
    from .profile import end_map
    M = end_map(N)
    for ch in chans:
        r = M @ w[ch] - np.array([targets[ch], 0.0, 0.0])
        prof.w[ch] = w[ch] - np.linalg.pinv(M) @ r
    return prof, stage


def binding_of_stage1(res, path, N) -> str:
    """Which path constraint is furthest from its bounds at IPOPT's last point."""
    if res.samples is None:
        return "no path constraints"
    names, lo, hi = [], [], []
    for p in path:
        names += list(p.names)
        lo += list(p.lo)
        hi += list(p.hi)
    lo, hi = np.array(lo), np.array(hi)
    v = np.maximum(lo[:, None] - res.samples, res.samples - hi[:, None])
    i, j = np.unravel_index(int(np.argmax(v)), v.shape)
    t = (j + 1) / v.shape[1] * res.T
    return f"binding: {names[i]} beyond its bound by {v[i, j]:.3g} at t = {t:.1f} s"


def solve(spec, folder: Path, log=None) -> Solution:
    """Run the optimizer for a Spec, flying in `folder` (a work folder: the staging folder
    of the output); returns the Solution (InfeasibleError when no feasible flight is found)."""
    from ..flight.mission import Mission
    log = log or (lambda s: None)
    t_start = time.perf_counter()
    cfg = spec.config
    try:
        base = Mission.from_yaml(spec.mission_path())
    except ConfigError as exc:
        raise ConfigError(f"{spec.source}: mission: {exc}") from None
    check_base(base, spec)
    targets = cfg.move.channels()
    cl = ClosedLoop(base, tuple(targets))
    lim = limits(base, spec, cl, targets)
    est = estimate(spec, cl, targets)
    check_size(spec, est)
    log(f"twinlift-optimize: {spec.source}: {', '.join(f'{ch} {d:g} ft' for ch, d in targets.items())}; "
        f"about {est['samples']:,} samples x {est['parameters']} parameters, {est['memory_bytes'] / 2**20:.0f} MiB, "
        f"at most about {est['wall_s']:.0f} s")
    fly = Flyer(base, spec, folder)
    stages = []
    N = cfg.grid.intervals
    quintic = Profile.quintic(targets, cfg.initial_guess.duration_s, N)
    quintic_run = fly(quintic)
    guess, first = quintic, quintic_run
    if cfg.initial_guess.kind == "linear_model":
        guess, st = stage1(spec, cl, lim, targets, quintic, log)
        stages.append(st)
        first = None
    ref = Refinement(cl, cfg, lim, fly, log)
    log(f"stage 2: the command refined on the flown closed loop (at most {cfg.solver.closed_loop_iterations} flights)")
    out = ref.run(guess, first_run=first)
    stages.append(Stage("flown closed loop (stage 2)", "converged" if out.converged else out.reason,
                        len(out.history) - 1, out.wall_s, out.profile.T,
                        {"reason": out.reason, "ipopt_iterations": out.ipopt_iterations, "last_subproblem": out.last_qp,
                         "flights": fly.flights, "flight_wall_s": fly.wall_s}))
    if not out.feasible:
        g, (v, t) = max(out.violations.items(), key=lambda kv: kv[1][0])
        qp = out.last_qp.get("status", "none")
        raise InfeasibleError(f"{spec.source}: infeasible: no flight within the constraints after "
                              f"{len(out.history) - 1} refinements (IPOPT {qp} on the last subproblem); binding: "
                              f"{g} ({_group_key(g)}) exceeded by {v:.3g} {GROUP_UNITS[g]} at t = {t:.1f} s")
    # the solution's own files, written again, and its flight
    run = out.reference.run
    return Solution(spec, out.profile, run, out, quintic_run, quintic.T, stages, est, lim,
                    time.perf_counter() - t_start, fly.document(out.profile), str(spec.mission_path()), fly)


def _group_key(group: str) -> str:
    return {"blade angles": "constraints.blade_angle_margin_deg", "attitudes": "constraints.max_roll_deg, max_pitch_deg",
            "tensions": "constraints.min_tension_lb", "hold position": "end.position_tolerance_ft",
            "hold speed": "end.speed_tolerance_fps"}[group]

