"""What the optimizer writes into its output folder, and the figures of its summary.

    commands.csv        the optimal command (t_s, xbar_ft, xbar_fps, xbar_fps2, ...): mission.commands
    mission.yaml        the base mission flying it (twinlift-sim DIR/mission.yaml)
    optimum.parquet     the flown optimum: states, controls, commands (the columns and units of
                        twinlift-sim's timeseries; units in each field's metadata)
    quintic.parquet     the paper's quintic of initial_guess.duration_s, flown the same way
    optimum_vs_quintic.png   commands, speeds and swing of both, side by side
    constraints.png     attitudes, blade angles and tensions of both against their limits
    summary.json        move_time_s, objective, constraint activity, the closed-loop figures,
                        solver status and iterations, wall times (written last)

The folder is written as a transaction (twinlift.outdir, like twinlift-sim's).
"""

from __future__ import annotations

import numpy as np

from .. import signals
from ..io import results
from ..aero.frames import KT
from .closed_loop import ATTITUDES
from .refine import GROUP_UNITS

FORMAT = "twinlift-optimize/1"
FIGURES = ("optimum_vs_quintic.png", "constraints.png")
#: a constraint "binds" where the flight is this close to its bound (deg, deg, lb, share of
#: the hold's tolerances): the refinement's back-off is 0.1 deg, so twice that
ACTIVE_DEG, ACTIVE_LB, ACTIVE_SHARE = 0.2, 100.0, 0.1


def _series(run) -> dict:
    cols = results.columns()
    return {c: run.flight.data[:, k] for k, c in enumerate(cols)}


def flight_figures(run, T: float, target_offset: dict, limits_deg) -> dict:
    """The closed-loop figures of a flight whose move ends at T (s): the load's distance from
    its target at T, at the end and at most over the hold; peak attitude; the smallest
    margin of a blade angle to its limit (paper Table 2, without the spec's margin);
    saturation; peak speed and power."""
    s = _series(run)
    t = s["t"]
    x0, y0, z0 = s["x4"][0], s["y4"][0], s["z4"][0]
    err = np.sqrt((s["x4"] - x0 - target_offset.get("xbar", 0.0)) ** 2 + (s["y4"] - y0) ** 2
                  + (s["z4"] - z0 + target_offset.get("height", 0.0)) ** 2)
    k_T = min(int(np.searchsorted(t, T - 1e-9)), t.size - 1)
    att = {n: float(np.abs(s[n]).max()) for n in ATTITUDES}
    lo, hi = limits_deg
    margins = {}
    for i in (1, 2):
        for k, n in enumerate(signals.CONTROL_NAMES):
            v = s[f"{n}_{i}"]
            margins[f"{n}_{i}"] = float(min(v.min() - lo[k], hi[k] - v.max()))
    worst = min(margins, key=margins.get)
    sat = int(np.count_nonzero(np.abs(np.vstack([s[f"sat_{c}"] for c in signals.CONTROLS])) > 0))
    power = max(float(np.max(s[f"P_mr_{i}"] + s[f"P_tr_{i}"])) for i in (1, 2))
    return {"complete": bool(run.complete), "failure": None if run.failure is None else str(run.failure),
            "end_time_s": float(t[-1]),
            "load_error_at_move_end_ft": float(err[k_T]), "load_error_at_end_ft": float(err[-1]),
            "load_error_max_after_move_ft": float(err[k_T:].max()),
            "load_overshoot_ft": float(np.max(s["x4"] - x0) - target_offset.get("xbar", 0.0))
            if "xbar" in target_offset else None,
            "peak_attitude_deg": max(att.values()), "peak_attitudes_deg": att,
            "smallest_control_margin_deg": margins[worst], "smallest_control_margin_control": worst,
            "control_margins_deg": margins, "saturated_steps": sat,
            "peak_load_speed_kt": float(np.max(np.hypot(s["xd4"], s["yd4"])) / KT),
            "peak_rotor_power_hp": power}


def constraint_activity(sol) -> list:
    """Each constraint of the spec on the final flight: its bound, the flight's extreme, the
    margin, whether it binds (within ACTIVE_* of its bound) and where (time spans, s)."""
    s = _series(sol.run)
    t = s["t"]
    T = sol.profile.T
    lim = sol.limits
    out = []
    deg = 180.0 / np.pi

    def spans(mask):
        res, start = [], None
        for k, m in enumerate(mask):
            if m and start is None:
                start = t[k]
            if not m and start is not None:
                res.append([round(float(start), 3), round(float(t[k - 1]), 3)])
                start = None
        if start is not None:
            res.append([round(float(start), 3), round(float(t[-1]), 3)])
        return res

    for j, c in enumerate(signals.CONTROLS):
        v = s[c]
        for side, bound, gap in (("upper", lim.u_hi[j] * deg, lim.u_hi[j] * deg - v),
                                 ("lower", lim.u_lo[j] * deg, v - lim.u_lo[j] * deg)):
            out.append(_item(f"{c} {side}", "blade angles", "deg", bound, float(gap.min()), spans(gap <= ACTIVE_DEG),
                             "constraints.blade_angle_margin_deg"))
    for j, n in enumerate(ATTITUDES):
        b = lim.att[j] * deg
        gap = b - np.abs(s[n])
        key = "constraints.max_roll_deg" if n.startswith("phi") else "constraints.max_pitch_deg"
        out.append(_item(f"|{n}|", "attitudes", "deg", b, float(gap.min()), spans(gap <= ACTIVE_DEG), key))
    for n in ("T1", "T2", "T3", "T4"):
        gap = s[n] - lim.tension
        out.append(_item(f"{n} lower", "tensions", "lb", lim.tension, float(gap.min()), spans(gap <= ACTIVE_LB),
                         "constraints.min_tension_lb"))
    hold = (t >= T - 1e-9) & (t <= T + sol.spec.config.end.hold_s + 1e-9)
    pos = np.sqrt((s["x4"] - lim.target[0]) ** 2 + (s["y4"] - lim.target[1]) ** 2 + (s["z4"] - lim.target[2]) ** 2)
    vel = np.sqrt(s["xd4"] ** 2 + s["yd4"] ** 2 + s["zd4"] ** 2)
    for name, grp, unit, val, tol, key in (("load distance from target (hold)", "hold position", "ft", pos,
                                            lim.pos_tol, "end.position_tolerance_ft"),
                                           ("load speed (hold)", "hold speed", "ft/s", vel, lim.vel_tol,
                                            "end.speed_tolerance_fps")):
        gap = np.where(hold, tol - val, np.inf)
        out.append(_item(name, grp, unit, tol, float(gap.min()), spans(gap <= ACTIVE_SHARE * tol), key))
    return out


def _item(name, group, unit, bound, margin, where, key) -> dict:
    return {"constraint": name, "group": group, "key": key, "unit": unit, "bound": float(bound),
            "smallest_margin": margin, "binds": bool(where), "where_s": where}


def summary(sol, files) -> dict:
    import casadi
    from ..version import __version__
    cfg = sol.spec.config
    targets = cfg.move.channels()
    base = sol.run.mission
    lim_deg = tuple(np.degrees(v) for v in base.limits)
    opt = flight_figures(sol.run, sol.profile.T, targets, lim_deg)
    q = flight_figures(sol.quintic_run, sol.quintic_T, targets, lim_deg)
    out = sol.outcome
    terms = {"time_s": sol.profile.T}
    stage2 = sol.stages[-1]
    act = constraint_activity(sol)
    from ..aero import ratings
    ratings_note = ratings.check_power(opt["peak_rotor_power_hp"]) or "within the ratings"
    return {
        "format": FORMAT,
        "spec_file": sol.spec.source, "base_mission": sol.base_mission,
        "move": {ch: {"displacement_ft": d} for ch, d in targets.items()},
        "move_time_s": sol.profile.T,
        "quintic_time_s": sol.quintic_T,
        "mission_end_time_s": opt["end_time_s"],
        "objective": {"minimize": cfg.objective.minimize, "value": out.merit, "terms": terms},
        "formulation": ("the command history (jerk constant on each of grid.intervals pieces, free duration) of "
                        "the closed loop (plant and the paper's controller): stage 1 on its linear model at the "
                        "trim (direct multiple shooting, exact interval maps), stage 2 refined on the flown closed "
                        "loop (sequential convex programming on the compiled step's flights, sensitivities from "
                        "the continuous loop's exact Jacobians along them); IPOPT for every NLP"),
        "constraints": act,
        "binding": sorted({a["constraint"] for a in act if a["binds"]}),
        "closed_loop": opt,
        "confirmation": getattr(sol, "confirmation", None),
        "quintic": q,
        "power": {"constrained": False,
                  "why": "twinlift has no engine model yet: rotor power is reported, not constrained",
                  "peak_rotor_power_hp": opt["peak_rotor_power_hp"], "against_ratings": ratings_note},
        "solver": {"status": "converged" if out.converged else out.reason,
                   "stages": [{"name": st.name, "status": st.status, "iterations": st.iterations,
                               "wall_s": st.wall_s, "move_time_s": st.T, **st.detail} for st in sol.stages],
                   "closed_loop_iterations": stage2.iterations,
                   "ipopt_iterations": int(sum(st.iterations for st in sol.stages[:-1]) + out.ipopt_iterations),
                   "history": [{"iteration": h.k, "move_time_s": h.T, "merit": h.merit, "accepted": h.accepted,
                                "ratio": h.ratio, "subproblem_status": h.qp_status,
                                "subproblem_iterations": h.qp_iterations, "wall_s": h.wall_s,
                                "violations": {g: {"value": v, "unit": GROUP_UNITS[g], "at_s": tt}
                                               for g, (v, tt) in h.violations.items()}} for h in out.history]},
        "estimate": sol.estimate,
        "wall_time_s": {"total": sol.wall_s, **{st.name: st.wall_s for st in sol.stages}},
        "spec": sol.spec.to_dict(),
        "versions": {"twinlift": __version__, "casadi": casadi.__version__},
        "files": list(files),
    }


def figures(sol) -> dict:
    """{file name: matplotlib Figure}: the optimum and the quintic side by side."""
    from matplotlib.figure import Figure
    cfg = sol.spec.config
    targets = cfg.move.channels()
    runs = (("quintic", sol.quintic_run, sol.quintic_T), ("optimum", sol.run, sol.profile.T))
    ss = [(name, _series(r), T) for name, r, T in runs]
    fig = Figure(figsize=(11, 8.5), layout="constrained")
    ax = fig.subplots(3, 2, sharex=True, sharey="row")
    ch = "xbar" if "xbar" in targets else "height"
    for j, (name, s, T) in enumerate(ss):
        t = s["t"]
        title = f"{'the paper' + chr(39) + 's quintic' if name == 'quintic' else 'the optimum'}: {T:.1f} s"
        a = ax[0, j]
        if ch == "xbar":
            a.plot(t, s["xbar_c"] - s["xbar_c"][0], label="command xbar_c")
            a.plot(t, s["x4"] - s["x4"][0], label="load x4")
            a.set_ylabel("forward (ft)")
        else:
            a.plot(t, -(s["z4_c"] - s["z4_c"][0]), label="command height")
            a.plot(t, -(s["z4"] - s["z4"][0]), label="load height")
            a.set_ylabel("height (ft)")
        a.axvline(T, color="0.6", lw=0.8, ls="--")
        a.set_title(title)
        a.legend(loc="lower right", fontsize=8)
        a = ax[1, j]
        dt = t[1] - t[0]
        if ch == "xbar":
            a.plot(t, np.gradient(s["xbar_c"], dt) / KT, label="command xbar_c'")
            a.plot(t, s["xd4"] / KT, label="load xd4")
        else:
            a.plot(t, -np.gradient(s["z4_c"], dt) / KT, label="command height'")
            a.plot(t, -s["zd4"] / KT, label="load climb rate")
        a.axvline(T, color="0.6", lw=0.8, ls="--")
        a.set_ylabel("speed (kt)")
        a.legend(loc="upper right", fontsize=8)
        a = ax[2, j]
        xb, yb = (s["x1"] + s["x2"]) / 2, (s["y1"] + s["y2"]) / 2
        a.plot(t, (s["x4"] - xb) - (s["x4"][0] - xb[0]), label="load swing along x")
        a.plot(t, (s["y4"] - yb) - (s["y4"][0] - yb[0]), label="load swing along y")
        err = np.sqrt((s["x4"] - s["x4"][0] - targets.get("xbar", 0.0)) ** 2 + (s["y4"] - s["y4"][0]) ** 2)
        a.plot(t, np.where(t >= T, err, np.nan), color="k", lw=1.0, label="distance from target after T")
        a.axhline(cfg.end.position_tolerance_ft, color="0.4", lw=0.6, ls=":")
        a.axvline(T, color="0.6", lw=0.8, ls="--")
        a.set_ylabel("swing, error (ft)")
        a.set_xlabel("time (s)")
        a.legend(loc="upper right", fontsize=8)
    fig.suptitle(f"{sol.spec.source}: the optimal move against the paper's quintic, flown by the paper's controller")
    fig2 = Figure(figsize=(11, 8.5), layout="constrained")
    bx = fig2.subplots(3, 2, sharex="col")
    lo, hi = (np.degrees(v) for v in sol.run.mission.limits)
    for j, (name, s, T) in enumerate(ss):
        t = s["t"]
        a = bx[0, j]
        for n in ATTITUDES:
            a.plot(t, s[n], label=n)
        for b in (cfg.constraints.max_pitch_deg, -cfg.constraints.max_pitch_deg):
            a.axhline(b, color="r", lw=0.7, ls="--")
        a.set_ylabel("attitude (deg)")
        a.set_title(f"{name}: {T:.1f} s")
        a.legend(loc="lower right", fontsize=7, ncol=2)
        a = bx[1, j]
        for k, n in enumerate(signals.CONTROL_NAMES):
            for i in (1, 2):
                v = s[f"{n}_{i}"]
                a.plot(t, np.minimum(v - lo[k], hi[k] - v), label=f"{n}_{i}" if i == 1 else None)
        a.axhline(cfg.constraints.blade_angle_margin_deg, color="r", lw=0.7, ls="--")
        a.set_ylabel("blade-angle margin (deg)")
        a.set_ylim(bottom=0.0)
        a.legend(loc="upper right", fontsize=7, ncol=2)
        a = bx[2, j]
        for n in ("T1", "T2", "T3", "T4"):
            a.plot(t, s[n] / 1000.0, label=n)
        a.axhline(cfg.constraints.min_tension_lb / 1000.0, color="r", lw=0.7, ls="--")
        a.set_ylabel("tension (klb)")
        a.set_xlabel("time (s)")
        a.legend(loc="lower right", fontsize=7, ncol=2)
    fig2.suptitle("constraints (dashed: the spec's bounds; blade-angle margins to paper Table 2's limits)")
    return {FIGURES[0]: fig, FIGURES[1]: fig2}


def write(sol, out, fly) -> list:
    """Write the files into the staging folder of `out` (twinlift.outdir.OutputFolder);
    fly: the solve's Flyer (writes commands.csv and mission.yaml). Returns the names."""
    from ..errors import OutputError
    names = []
    header = (f"the optimal command of {sol.spec.source}: move time {sol.profile.T:.3f} s "
              f"(twinlift-optimize); t_s in s, _ft in ft, _fps in ft/s, _fps2 in ft/s^2")
    fly.write(sol.profile, out.stage, header=header)
    names += ["commands.csv", "mission.yaml"]
    # the proof: the written mission, flown as twinlift-sim flies it, is the optimum's flight
    from ..flight.mission import Mission
    again = Mission.from_yaml(out.path("mission.yaml")).run()
    diff = float(np.max(np.abs(again.flight.data - sol.run.flight.data))) \
        if again.flight.data.shape == sol.run.flight.data.shape else float("inf")
    sol.confirmation = {"flown_from": "mission.yaml", "complete": bool(again.complete),
                        "max_difference_from_the_refined_flight": diff}
    sol.run = again
    meta = {"twinlift": {"what": "the flown optimum", "move_time_s": sol.profile.T}}
    results.write_parquet(out.path("optimum.parquet"), sol.run.flight.data, metadata=meta)
    results.write_parquet(out.path("quintic.parquet"), sol.quintic_run.flight.data,
                          metadata={"twinlift": {"what": "the paper's quintic", "move_time_s": sol.quintic_T}})
    names += ["optimum.parquet", "quintic.parquet"]
    try:
        for name, f in figures(sol).items():
            f.savefig(out.path(name), dpi=110)
            names.append(name)
    except OSError as exc:
        raise OutputError(f"{out.given}: a figure could not be written ({exc})") from None
    names.append("summary.json")
    results.write_json(out.path("summary.json"), summary(sol, names))
    return names
