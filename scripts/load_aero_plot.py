"""Plot the container's static aerodynamic coefficients and estimate its yaw in the paper's mission.

    .venv/bin/python scripts/load_aero_plot.py [--out DIR]      (a few seconds)
    .venv/bin/python scripts/load_aero_plot.py --quick [--out DIR]

Writes load_coefficients.png (default: docs/figures/; an --out ending in .png names the file
itself), the figure of force and moment coefficients of twinlift.aero.load
(twinlift/aero/data/load.yaml; on S_ref = 64 ft^2, l_ref = 20 ft) against sideslip and angle of
attack, and prints (a) the sanity values quoted in docs/load_aero.md (sea level, 25 kt) and (b) a
one-degree-of-freedom estimate of the load's yaw psi4(t) in the paper's mission (Eq. 62): the
load translates along +x at the command speed of xbar, in still air, and yaws freely about its
ball joint under the aerodynamic yaw moment alone (Izz4 from paper Table 1), for five variants
of x_cp0 and K_rate.

--quick draws the curves at 5-deg steps instead of 0.5 deg, estimates the yaw for the default
and x_cp0 = 0 only, and writes the figure into --out (default: a new temporary folder), never
into docs/.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import casadi as ca
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from twinlift.aero import load  # noqa: E402
from script_out import out_dir  # noqa: E402

RHO = 0.0023769        # slug/ft^3, sea level
IZZ4 = 39709.96        # slug ft^2, paper Table 1
KT = 1.6878099         # ft/s per knot
ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
FIGURE = "load_coefficients.png"


def plot(out: Path, PL, step_deg=0.5):
    beta = np.radians(np.linspace(-90, 90, int(round(180 / step_deg)) + 1))
    alpha = np.radians(np.linspace(-180, 180, int(round(360 / step_deg)) + 1))
    fig, axs = plt.subplots(2, 2, figsize=(11, 8), sharex="col")
    styles = {"CX": "C0", "CY": "C1", "CZ": "C2", "CD": "k", "CL": "C4",
              "Cl": "C0", "Cm": "C1", "Cn": "C2"}
    for a0, ls in ((0.0, "-"), (30.0, "--")):
        C = load.coefficients(np.radians(a0) + 0 * beta, beta, PL)
        for key in ("CX", "CY", "CZ", "CD"):
            axs[0, 0].plot(np.degrees(beta), C[key], ls, color=styles[key],
                           label=f"{key}, alpha = {a0:g} deg")
        for key in ("Cl", "Cm", "Cn"):
            axs[1, 0].plot(np.degrees(beta), C[key], ls, color=styles[key],
                           label=f"{key}, alpha = {a0:g} deg")
    for b0, ls in ((0.0, "-"), (30.0, "--")):
        C = load.coefficients(alpha, np.radians(b0) + 0 * alpha, PL)
        for key in ("CX", "CY", "CZ", "CD", "CL"):
            axs[0, 1].plot(np.degrees(alpha), C[key], ls, color=styles[key],
                           label=f"{key}, beta = {b0:g} deg")
        for key in ("Cl", "Cm", "Cn"):
            axs[1, 1].plot(np.degrees(alpha), C[key], ls, color=styles[key],
                           label=f"{key}, beta = {b0:g} deg")
    axs[0, 0].set_title("forces vs sideslip (body axes; CD along -V)")
    axs[0, 1].set_title("forces vs angle of attack (CL normal to V, up)")
    axs[1, 0].set_title(f"moments about c.g. vs sideslip (x_cp0 = {PL['x_cp0']:g} ft)")
    axs[1, 1].set_title(f"moments about c.g. vs angle of attack (x_cp0 = {PL['x_cp0']:g} ft)")
    axs[1, 0].set_xlabel("sideslip beta = asin(v/V), deg")
    axs[1, 1].set_xlabel("angle of attack alpha = atan2(w, u), deg")
    for ax in axs.ravel():
        ax.grid(True, alpha=0.4)
        ax.axhline(0, color="0.5", lw=0.8)
        ax.legend(fontsize=7, ncol=2)
    for ax in axs[:, 1]:
        ax.set_xticks(np.arange(-180, 181, 45))
    for ax in axs[:, 0]:
        ax.set_xticks(np.arange(-90, 91, 30))
    axs[0, 0].set_ylabel("force coefficient on 64 ft^2")
    axs[1, 0].set_ylabel("moment coefficient on 64 ft^2 x 20 ft")
    fig.suptitle("8 x 8 x 20 ft container, face-normal model (twinlift/aero/data/load.yaml); "
                 "moments scale with x_cp0", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


def sanity(PL):
    V = 25 * KT
    q = 0.5 * RHO * V**2
    c = np.sqrt(0.5)
    print(f"25 kt = {V:.2f} ft/s, qbar = {q:.3f} lb/ft^2")
    for name, va in (("end-on", [V, 0, 0]), ("beta = 45 deg", [V * c, V * c, 0]),
                     ("broadside", [0, V, 0]), ("from below", [0, 0, V])):
        F, M = load.wrench(va, [0, 0, 0], PL, RHO)
        F, M = np.array(F).ravel(), np.array(M).ravel()
        D = -F @ np.array(va) / V
        print(f"  {name:14s} drag {D:7.1f} lb  F = {np.round(F, 1)} lb  M = {np.round(M, 1)} ft lb")


def command_speed(t):
    """d xbar_c / dt of the paper's Eq. 62 (forward segment 6-106 s), ft/s."""
    s = np.clip((t - 6.0) / 100.0, 0.0, 1.0)
    return 2250.0 / 100.0 * (30 * s**2 - 60 * s**3 + 30 * s**4)


def yaw_estimate(PL, label):
    psi_s, r_s, V_s = ca.SX.sym("psi"), ca.SX.sym("r"), ca.SX.sym("V")
    va = ca.vertcat(V_s * ca.cos(psi_s), -V_s * ca.sin(psi_s), 0)     # (V, 0, 0) in body axes
    _, M = load.wrench(va, ca.vertcat(0, 0, r_s), PL, RHO)
    N = ca.Function("N", [psi_s, r_s, V_s], [M[2]])

    def rhs(t, y):
        return [y[1], float(N(y[0], y[1], command_speed(t))) / IZZ4]

    sol = solve_ivp(rhs, (0.0, 112.0), [np.radians(-45.0), 0.0], max_step=0.25, rtol=1e-8, atol=1e-10)
    psi = np.degrees(sol.y[0])
    cross = sol.t[np.nonzero(psi < -90.0)[0]]
    t90 = f"{cross[0]:.0f} s" if cross.size else "never"
    late = sol.t > 56.0
    print(f"  {label:34s} psi4: min {psi.min():7.1f}, max {psi.max():6.1f} deg, "
          f"first at -90 deg: {t90}, range 56-112 s: [{psi[late].min():.0f}, {psi[late].max():.0f}] deg, "
          f"final {psi[-1]:.0f} deg")


VARIANTS = (({}, "default (x_cp0 = 3 ft, K_rate = 1)"), ({"K_rate": 0.0}, "x_cp0 = 3 ft, no rate damping"),
            ({"x_cp0": 5.0}, "x_cp0 = 5 ft"), ({"x_cp0": 0.0}, "x_cp0 = 0 (forces only)"),
            ({"x_cp0": -3.0}, "x_cp0 = -3 ft (opposite sign)"))


def figure_path(out, quick):
    """The figure's file: in --out (a name ending in .png: that file), else docs/figures
    (--quick: a new temporary folder; never docs/)."""
    if out is not None and out.suffix == ".png":
        return out_dir(out, quick, out, "")
    return out_dir(out, quick, DOCS / "figures", "twinlift-load-") / FIGURE


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="5-deg curves; the yaw of two variants only")
    ap.add_argument("--out", type=Path, metavar="DIR",
                    help="folder of the figure, or the .png file (default docs/figures; with --quick a "
                         "temporary folder)")
    args = ap.parse_args(argv)
    PL = load.load_params()
    plot(figure_path(args.out, args.quick), PL, step_deg=5.0 if args.quick else 0.5)
    sanity(PL)
    print("1-DOF yaw of the load in the mission (translation at the xbar command speed, still air):")
    for over, label in (VARIANTS[::3] if args.quick else VARIANTS):
        yaw_estimate(load.load_params(over), label)


if __name__ == "__main__":
    main()
