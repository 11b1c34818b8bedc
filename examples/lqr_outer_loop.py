"""An LQR outer loop designed on the linear model (python-control), flown on the nonlinear
plant and compared with the paper's controller on the paper's mission.

    python examples/lqr_outer_loop.py [--out FOLDER] [--quick]

1. Linearize the twin-lift system with the SAS closed (twinlift.linear, 40 minimal states,
   the 8 blade angles as inputs added to the SAS's).
2. Leave out the two motions no control reaches at hover (the bar's spin about its own axis,
   theta3/q3, and the load's yaw about its hook, psi4/r4: neutral, and no other state
   depends on them; checked), add the integrals of the xbar, ybar and z4 errors.
3. control.lqr with Bryson weights (largest wanted excursions below): K (8 x 39).
4. Fly it on the nonlinear plant: the project's own plant step (twinlift.flight.simulate
   plant_first_stage and plant_rest: lagged rotor state, the paper's integrator, the
   projection onto the cables) with u = u_SAS(x) - K [L (x - x_ref(t)); xi], x_ref the trim
   carried along the mission's commands (twinlift.control.commands), the SAS nonlinear as in the
   paper's loop, the controls clipped to the limits.
5. Fly the paper's controller (Mission.run) on the same mission and compare.

Why the plant step by hand: Mission.run and simulate.Stepper take no other controller (the
control law is fixed inside the compiled step); docs/modes.md says what the API would need.
Prints the comparison table and writes FOLDER/lqr_vs_paper.png and FOLDER/lqr_vs_paper.json.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import casadi as ca
import numpy as np

import twinlift as tl
import twinlift.examples
from twinlift.control import commands
from twinlift import linear, model, signals
from twinlift.flight import simulate
from twinlift.aero.frames import DEG

#: Bryson's rule: the largest excursion wanted for each weighted quantity
MAX_POSITION_FT = {"xbar": 5.0, "ybar": 5.0, "z4": 0.5, "dx": 2.0, "dy": 2.0, "dz": 2.0,
                   "x4_minus_xbar": 3.0, "y4_minus_ybar": 3.0}
MAX_ATTITUDE_DEG = 5.0       # phi, theta, psi of each helicopter
MAX_SPEED_FPS = 3.0          # every body's velocity
MAX_RATE_DEG_S = 5.0         # every body rate
MAX_INTEGRAL_FT_S = 20.0     # integral of the xbar, ybar, z4 errors
MAX_BLADE_DEG = 1.5          # each blade angle
UNREACHED = ("theta3", "q3", "psi4", "r4")
INTEGRATED = ("xbar", "ybar", "z4")


def design(lin):
    """(K (8 x n), kept state indices, closed-loop eigenvalues) of the LQR on the SAS model."""
    import control
    names = list(lin.state_names)
    drop = [names.index(n) for n in UNREACHED]
    keep = [i for i in range(lin.n_states) if i not in drop]
    # no control reaches them and nothing else depends on them: dropping them is exact
    assert np.abs(lin.B[drop]).max() < 1e-9 and np.abs(lin.A[np.ix_(keep, drop)]).max() < 1e-9
    A, B, C = lin.A[np.ix_(keep, keep)], lin.B[keep], lin.C[:, keep]
    ii = [signals.OUTPUTS.index(n) for n in INTEGRATED]
    n, ni = len(keep), len(ii)
    Aa = np.block([[A, np.zeros((n, ni))], [C[ii], np.zeros((ni, ni))]])
    Ba = np.vstack([B, np.zeros((ni, 8))])
    # weights: outputs of Eq. 50 (positions and attitudes), velocities and rates, integrals
    Cy = C[:signals.NY]
    wy = np.array([1 / MAX_POSITION_FT[o] ** 2 if o in MAX_POSITION_FT else 1 / (MAX_ATTITUDE_DEG * DEG) ** 2
                   for o in signals.OUTPUTS])
    Q = np.zeros((n + ni, n + ni))
    Q[:n, :n] = Cy.T @ np.diag(wy) @ Cy
    kept = [names[i] for i in keep]
    for j, s in enumerate(kept):
        if s.startswith(("xd", "yd", "zd")):
            Q[j, j] += 1 / MAX_SPEED_FPS ** 2
        elif s[0] in "pqr" and s[1:].isdigit():
            Q[j, j] += 1 / (MAX_RATE_DEG_S * DEG) ** 2
    Q[n:, n:] = np.eye(ni) / MAX_INTEGRAL_FT_S ** 2
    R = np.eye(8) / (MAX_BLADE_DEG * DEG) ** 2
    K, _, E = control.lqr(Aa, Ba, Q, R)
    return np.asarray(K), keep, ii, np.asarray(E)


def lqr_step(setup, lin, K, keep, ii):
    """CasADi step (x, u_prev, xi, x_ref, y_ref) -> (x_next, u, xi_next, T) of the plant under
    the LQR (the SAS inside, controls clipped)."""
    op = lin.op
    first = simulate.plant_first_stage(setup.structure)  # the mission's plant, flapping, integrator
    rest = simulate.plant_rest(setup.structure)
    sas_f = linear.sas_function(op)
    n = len(keep)
    Lk = lin.basis.L[[i for i in keep if i < lin.basis.n]]
    Kq, Kxi = K[:, :n], K[:, n:]
    x, up = ca.MX.sym("x", signals.NX), ca.MX.sym("u_prev", signals.NU)
    xi, xr, yr = ca.MX.sym("xi", len(ii)), ca.MX.sym("x_ref", signals.NX), ca.MX.sym("y_ref", len(ii))
    lo, hi = setup.limits
    u = sas_f(x) - ca.mtimes(ca.DM(Kq), ca.mtimes(ca.DM(Lk), x - xr)) - ca.mtimes(ca.DM(Kxi), xi)
    u = ca.fmin(ca.fmax(u, np.r_[lo, lo]), np.r_[hi, hi])
    p, a, rho, dt = setup.plant_parameters, setup.plant_aero, setup.rho, setup.dt
    x2d0, T, *_ = first(x, u, up, op.air_plant, p, a, rho)
    xn, _ = rest(x, u, up, op.air_plant, p, a, rho, dt, x2d0)
    y = model.fn("outputs")(x[:signals.NX1])
    xin = xi + dt * (ca.vertcat(*[y[k] for k in ii]) - yr)
    return ca.Function("lqr_step", [ca.vertcat(x, up, xi), ca.vertcat(xr, yr)],
                       [ca.vertcat(xn, u, xin), ca.vertcat(u, T)])


def references(setup, ii):
    """x_ref (48 x N+1) and y_ref (3 x N+1): the trim carried along the commands."""
    N = setup.n_steps
    t = np.arange(N + 1) * setup.dt
    yc, ycd, _ = commands.Commands(setup.segments, setup.y_trim, setup.trim.velocity, None, setup.dt)(t)
    y0 = setup.y_trim
    k = {n: signals.OUTPUTS.index(n) for n in ("xbar", "ybar", "z4")}
    xr = np.repeat(setup.trim.x[:, None], N + 1, axis=1)
    for body in (1, 2, 3, 4):
        ps, vs = signals.body_position(body), signals.body_velocity(body)
        for j, ch in enumerate(("xbar", "ybar", "z4")):
            xr[ps.start + j] += yc[k[ch]] - y0[k[ch]]
            xr[vs.start + j] = ycd[k[ch]]
    return t, xr, yc[ii]


def fly_lqr(setup, lin, K, keep, ii, chunk=400):
    step = lqr_step(setup, lin, K, keep, ii)
    t, xr, yr = references(setup, ii)
    N = setup.n_steps
    s = np.r_[setup.trim.x, setup.trim.u, np.zeros(len(ii))]
    X = np.empty((signals.NX, N + 1))
    OUT = np.empty((12, N))
    X[:, 0] = setup.trim.x
    maps = {}
    for j0 in range(0, N, chunk):
        n = min(chunk, N - j0)
        if n not in maps:
            maps[n] = step.mapaccum("chunk", n)
        S, O = maps[n](s, np.vstack([xr[:, j0:j0 + n], yr[:, j0:j0 + n]]))
        S, O = np.array(S), np.array(O)
        X[:, j0 + 1:j0 + n + 1] = S[:signals.NX]
        OUT[:, j0:j0 + n] = O
        s = S[:, -1]
        if not np.all(np.isfinite(s)):
            raise RuntimeError(f"the LQR flight diverged at t = {(j0 + n) * setup.dt:.1f} s")
    return t, X, OUT[:8], OUT[8:], xr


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
    setup = mission.prepare()
    lin = linear.linearize(setup, "sas")
    K, keep, ii, E = design(lin)
    print(f"LQR on {len(keep)} + {len(ii)} states; slowest closed-loop root {E.real.max():.4f} 1/s, "
          f"least damping ratio {np.min(-E.real / np.abs(E)):.3f}")
    t0 = time.perf_counter()
    t, X, U, T, _ = fly_lqr(setup, lin, K, keep, ii)
    print(f"LQR flight: {t[-1]:.0f} s in {time.perf_counter() - t0:.1f} s (CasADi VM)")
    run = mission.run(setup=setup)
    s = run.series
    yc = {k: s[f"yc_{k}"].to_numpy() for k in ("xbar", "ybar", "z4")}
    u0, T0 = setup.trim.u, setup.trim.T
    paper = metrics(s["t"].to_numpy(), np.vstack([s[n].to_numpy() * (DEG if n[:-1] in ("phi", "theta", "psi", "p", "q", "r") else 1.0)
                                                 for n in signals.STATE]),
                    np.vstack([s[c].to_numpy() * DEG for c in signals.CONTROLS]),
                    np.vstack([s[f"T{i}"].to_numpy() for i in (1, 2, 3, 4)]), yc["xbar"], yc["ybar"], yc["z4"], u0, T0)
    n = X.shape[1]
    lqr = metrics(t, X, U, T, yc["xbar"][:n], yc["ybar"][:n], yc["z4"][:n], u0, T0)
    print("\n| figure | paper's controller | LQR |\n|---|---|---|")
    for k in paper:
        print(f"| {k} | {paper[k]:.3g} | {lqr[k]:.3g} |")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "lqr_vs_paper.json").write_text(json.dumps({"paper": paper, "lqr": lqr, "quick": args.quick,
                                                       "closed_loop_eigenvalues": [[float(e.real), float(e.imag)] for e in E]},
                                                      indent=2))
    from matplotlib.figure import Figure
    fig = Figure(figsize=(11, 6))
    axs = fig.subplots(2, 2)
    ix = {nm: i for i, nm in enumerate(signals.STATE)}
    xb_l = (X[ix["x1"]] + X[ix["x2"]]) / 2
    xb_p = (s["x1"] + s["x2"]).to_numpy() / 2
    axs[0, 0].plot(s["t"], xb_p - yc["xbar"], label="paper's controller")
    axs[0, 0].plot(t, xb_l - yc["xbar"][:n], label="LQR")
    axs[0, 0].set_ylabel("xbar - command (ft)")
    axs[0, 1].plot(s["t"], -(s["z4"] - yc["z4"]), t, -(X[ix["z4"]] - yc["z4"][:n]))
    axs[0, 1].set_ylabel("load height error (ft, up)")
    axs[1, 0].plot(s["t"], s["x4"] - xb_p, t, X[ix["x4"]] - xb_l)
    axs[1, 0].set_ylabel("x4 - xbar (ft)")
    axs[1, 1].plot(s["t"], s["theta1"], t, X[ix["theta1"]] / DEG)
    axs[1, 1].set_ylabel("theta1 (deg)")
    for ax in axs.ravel():
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
    axs[0, 0].legend()
    fig.tight_layout()
    fig.savefig(out / "lqr_vs_paper.png", dpi=110)
    print(f"\nwrote {out / 'lqr_vs_paper.png'} and {out / 'lqr_vs_paper.json'}")
    return paper, lqr


if __name__ == "__main__":
    main()
