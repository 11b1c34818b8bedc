"""An LQR designed on the linear model (python-control), flown on the nonlinear plant through
the controller interface and compared with the paper's controller on the paper's mission.

    python examples/lqr_outer_loop.py [--out FOLDER] [--quick]

The LQR is twinlift's kind lqr (twinlift.control.lqr, docs/controllers.md):
1. the twin-lift system linearized with the SAS closed (twinlift.linear, 40 minimal
   states, the 8 blade angles as inputs added to the SAS's) about the mission's trim;
2. the two motions no control reaches at hover left out (the bar's spin theta3/q3, the
   load's yaw psi4/r4), the integrals of the xbar, ybar and z4 errors added;
3. control.lqr with Bryson's weights (twinlift.control.lqr.WEIGHTS);
4. flown by Mission.run(controller="lqr"): the law u = u_SAS(x) - K_x (x - x_ref(t)) + K_xi xi
   compiled into the fused step with the plant (lagged rotor state, the paper's integrator,
   the projection onto the cables), the controls clipped to the limits.
The same mission flown by the paper's controller; prints the comparison table and writes
FOLDER/lqr_vs_paper.png and FOLDER/lqr_vs_paper.json. From the command line the same LQR is
`twinlift-sim MISSION --set mission.controller.kind=lqr`.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import twinlift as tl
import twinlift.examples
from twinlift import signals
from twinlift.aero.frames import DEG
from twinlift.control import lqr


def arrays(run):
    """(t, X (48 x N, internal units), U (8 x N, rad), T (4 x N, lb), commands) of a run's series."""
    s = run.series
    X = np.vstack([s[n].to_numpy() * (DEG if n[:-1] in ("phi", "theta", "psi", "p", "q", "r") else 1.0)
                   for n in signals.STATE])
    U = np.vstack([s[c].to_numpy() * DEG for c in signals.CONTROLS])
    T = np.vstack([s[f"T{i}"].to_numpy() for i in (1, 2, 3, 4)])
    return s["t"].to_numpy(), X, U, T, {k: s[f"yc_{k}"].to_numpy() for k in ("xbar", "ybar", "z4")}


def metrics(t, X, U, T, yc_xbar, yc_ybar, yc_z4, u0, T0) -> dict:
    """The comparison figures (internal units in, ft, deg, lb out)."""
    ix = {n: i for i, n in enumerate(signals.STATE)}
    xbar = (X[ix["x1"]] + X[ix["x2"]]) / 2
    ybar = (X[ix["y1"]] + X[ix["y2"]]) / 2
    sw = np.hypot(X[ix["x4"]] - xbar, X[ix["y4"]] - ybar)
    att = np.abs(X[[ix[n] for n in ("phi1", "theta1", "phi2", "theta2")]]) / DEG
    sep = np.hypot(X[ix["x1"]] - X[ix["x2"]], X[ix["y1"]] - X[ix["y2"]])
    n = min(U.shape[1], X.shape[1])
    return {"peak xbar error (ft)": float(np.abs(xbar - yc_xbar).max()),
            "peak ybar error (ft)": float(np.abs(ybar - yc_ybar).max()),
            "peak load height error (ft)": float(np.abs(X[ix["z4"]] - yc_z4).max()),
            "final xbar error (ft)": float(abs(xbar[-1] - yc_xbar[-1])),
            "peak load swing |x4,y4 - mid-point| change (ft)": float(np.abs(sw - sw[0]).max()),
            "peak helicopter separation change (ft)": float(np.abs(sep - sep[0]).max()),
            "peak helicopter roll/pitch (deg)": float(att.max()),
            "peak blade-angle change (deg)": float(np.abs(U[:, :n] - u0[:, None]).max() / DEG),
            "peak tension change (lb)": float(np.abs(T - T0[:, None]).max())}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/lqr_outer_loop", help="folder for the figure and the JSON")
    ap.add_argument("--quick", action="store_true", help="a 30-s mission (lift 25 ft, move 100 ft) instead of 112 s")
    args = ap.parse_args()
    over = ["output.figures=false"]
    if args.quick:
        over += ["mission.end_time_s=30", "mission.segments=[{channel: height, start_s: 0, duration_s: 6, "
                 "target_ft: 25}, {channel: xbar, start_s: 6, duration_s: 20, target_ft: 100}]"]
    mission = tl.Mission.from_yaml(twinlift.examples.path("paper_mission"), over)
    K_x, K_xi, E, (A, B, Q, R), _ = lqr.design(mission)
    print(f"LQR on {A.shape[0]} states; slowest closed-loop root {E.real.max():.4f} 1/s, "
          f"least damping ratio {np.min(-E.real / np.abs(E)):.3f}")
    runs = {"paper": mission.run(), "lqr": mission.run(controller="lqr")}
    for name, run in runs.items():
        print(f"{name}: {run.series['t'].iloc[-1]:.0f} s flown in {run.flight.wall_seconds:.1f} s, complete {run.complete}")
    tr = runs["paper"].setup.trim
    figures = {}
    for name, run in runs.items():
        t, X, U, T, yc = arrays(run)
        figures[name] = metrics(t, X, U, T, yc["xbar"], yc["ybar"], yc["z4"], tr.u, tr.T)
    paper, lqr_f = figures["paper"], figures["lqr"]
    print("\n| figure | paper's controller | LQR |\n|---|---|---|")
    for k in paper:
        print(f"| {k} | {paper[k]:.3g} | {lqr_f[k]:.3g} |")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "lqr_vs_paper.json").write_text(json.dumps({"paper": paper, "lqr": lqr_f, "quick": args.quick,
                                                       "closed_loop_eigenvalues": [[float(e.real), float(e.imag)] for e in E]},
                                                      indent=2))
    from matplotlib.figure import Figure
    fig = Figure(figsize=(11, 6))
    axs = fig.subplots(2, 2)
    for name, run in runs.items():
        s = run.series
        xb = (s["x1"] + s["x2"]) / 2
        label = "paper's controller" if name == "paper" else "LQR"
        axs[0, 0].plot(s["t"], xb - s["yc_xbar"], label=label)
        axs[0, 1].plot(s["t"], -(s["z4"] - s["yc_z4"]))
        axs[1, 0].plot(s["t"], s["x4"] - xb)
        axs[1, 1].plot(s["t"], s["theta1"])
    for ax, lab in zip(axs.ravel(), ("xbar - command (ft)", "load height error (ft, up)", "x4 - xbar (ft)",
                                     "theta1 (deg)")):
        ax.set_xlabel("t (s)")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axs[0, 0].legend()
    fig.tight_layout()
    fig.savefig(out / "lqr_vs_paper.png", dpi=110)
    print(f"\nwrote {out / 'lqr_vs_paper.png'} and {out / 'lqr_vs_paper.json'}")
    return paper, lqr_f


if __name__ == "__main__":
    main()
