"""SAS gain design for the UH-60A (paper Eq. 44) and the hover eigenvalues with and without it.

Applies the single-axis pole-placement rule (twinlift.control.sas_gains.design_gains) with the targets
of twinlift/data/sas.yaml to the hover linearization of one free UH-60A, compares with the
gains stored in sas.yaml, and prints in markdown (for docs/sas.md): the on-axis derivatives, the
gains, the hover eigenvalues without and with the SAS (free helicopter at 16,400 lb, and
hovering with the 12,300 lb cable load at h = 3.6 ft below the c.g. as a force that stays
vertical), the sign checks, the authority and the slowest roots at low speed (0, 10, 25 and
40 kt, same gains). Writes sas_eigenvalues.png (default: docs/figures/). Model: twinlift.linear.single
(one UH-60A, twinlift/aero/data/uh60.yaml); cable load (m3 + m4) g / 2 (paper-notes.md), h from
paper Table 1.

    .venv/bin/python scripts/sas_design.py [--out DIR]            (about 3 s)
    .venv/bin/python scripts/sas_design.py --quick [--out DIR]

--quick prints the same tables but the low-speed one at 0 and 40 kt only, and writes the figure
into --out (default: a new temporary folder), never into docs/.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from twinlift import linear  # noqa: E402
from twinlift.linear import single  # noqa: E402
from twinlift.control import sas_gains  # noqa: E402
from twinlift.control.sas import GAIN_NAMES  # noqa: E402
from script_out import out_dir  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
FIGURE = "sas_eigenvalues.png"    # in docs/figures unless --out
SPEEDS_KT = (0.0, 10.0, 25.0, 40.0)
QUICK_SPEEDS_KT = (0.0, 40.0)
CABLE_LOAD_LB = 12300.0   # (m3 + m4) g / 2, paper-notes.md static check
H_FT = 3.6                # paper Table 1
UNITS = {"K_w": "in/(ft/s)", "K_q": "in/(rad/s)", "K_theta": "in/rad", "K_p": "in/(rad/s)",
         "K_phi": "in/rad", "K_r": "in/(rad/s)"}


def cases():
    free = linear.linearize_helicopter(inputs="stick")
    loaded = linear.linearize_helicopter(force_ned=(0.0, 0.0, CABLE_LOAD_LB), point_body=(0.0, 0.0, H_FT), inputs="stick")
    return {"free hover, 16,400 lb": free,
            f"hover with the {CABLE_LOAD_LB:,.0f} lb cable load at h = {H_FT} ft": loaded}


def derivative_table(lin):
    A, B = lin.A, lin.B_stick
    rows = [("Z_w = A[w,w]", A[2, 2], "1/s"), ("Z_c = B[w,delta_c]", B[2, 0], "ft/s^2/in"),
            ("M_q = A[q,q]", A[4, 4], "1/s"), ("M_e = B[q,delta_e]", B[4, 1], "rad/s^2/in"),
            ("L_p = A[p,p]", A[3, 3], "1/s"), ("L_a = B[p,delta_a]", B[3, 2], "rad/s^2/in"),
            ("N_r = A[r,r]", A[5, 5], "1/s"), ("N_p = B[r,delta_p]", B[5, 3], "rad/s^2/in")]
    lines = ["| derivative | value | unit |", "|---|---|---|"]
    lines += [f"| {n} | {v:.4f} | {u} |" for n, v, u in rows]
    return "\n".join(lines)


def gain_table(rule, stored):
    lines = ["| gain | rule | sas.yaml | unit | per degree (sas.yaml) |", "|---|---|---|---|---|"]
    for n, r, s in zip(GAIN_NAMES, rule, stored):
        per_deg = "" if n == "K_w" else f"{s * math.pi / 180:.4f} in/deg{'/s' if n in ('K_q', 'K_p', 'K_r') else ''}"
        lines.append(f"| {n} | {r:.4f} | {s:.4f} | {UNITS[n]} | {per_deg} |")
    return "\n".join(lines)


def primary_table(open_modes, closed_modes):
    lines = ["| axis | without SAS: mode (share) | Re | with SAS: mode (share) | Re |", "|---|---|---|---|---|"]
    for ax in ("roll", "pitch", "yaw", "heave"):
        o, c = linear.primary_mode(open_modes, ax), linear.primary_mode(closed_modes, ax)
        lines.append(f"| {ax} | {o.name} ({o.shares[ax]:.2f}) | {o.eig.real:.3f} | "
                     f"{c.name} ({c.shares[ax]:.2f}) | {c.eig.real:.3f} |")
    return "\n".join(lines)


def sign_table(lin, gains):
    unit = {"w": ("ft/s", "ft/s^2"), "q": ("rad/s", "rad/s^2"), "theta": ("rad", "rad/s^2"),
            "p": ("rad/s", "rad/s^2"), "phi": ("rad", "rad/s^2"), "r": ("rad/s", "rad/s^2")}
    names = ("delta_c", "delta_e", "delta_a", "delta_p")
    lines = ["| disturbance | SAS stick (in) | SAS-caused acceleration | restoring |", "|---|---|---|---|"]
    for s, (step, dd, resp, ok) in single.sas_sign_check(lin, gains).items():
        k = int(np.argmax(np.abs(dd)))
        lines.append(f"| {s} = +{step:g} {unit[s][0]} | {names[k]} = {dd[k]:+.4f} | "
                     f"d{single.SIGN_CHECK_RESPONSE[s]}/dt {resp:+.4f} {unit[s][1]} | {'yes' if ok else 'NO'} |")
    return "\n".join(lines)


def authority_table(gains, authority):
    sat = sas_gains.saturation_levels(gains, authority)
    conv = {"w": (1.0, "ft/s"), "q": (180 / math.pi, "deg/s"), "theta": (180 / math.pi, "deg"),
            "p": (180 / math.pi, "deg/s"), "phi": (180 / math.pi, "deg"), "r": (180 / math.pi, "deg/s")}
    lines = ["| SAS input | saturates its channel alone at |", "|---|---|"]
    for s, v in sat.items():
        f, u = conv[s]
        lines.append(f"| {s} | {v * f:.1f} {u} |")
    return "\n".join(lines)


def _draw(ax, op, cl, title, zoom):
    for ml, mk, lab in ((op, "x", "without SAS"), (cl, "o", "with SAS")):
        ev = np.array([m.eig for m in ml] + [m.eig.conjugate() for m in ml if m.eig.imag > 1e-12])
        ax.plot(ev.real, ev.imag, mk, ms=8, mfc="none" if mk == "o" else None, label=lab)
    for ml, color, dy in ((op, "0.4", -11), (cl, "k", 4)):
        for i, m in enumerate(ml):
            inside = m.eig.real > -1.3 and abs(m.eig.imag) < 1.1
            if m.eig.imag >= -1e-12 and abs(m.eig) > 1e-9 and inside == zoom and (zoom or ml is cl or abs(m.eig) > 0.6):
                ax.annotate(m.name, (m.eig.real, m.eig.imag), fontsize=6.5, color=color,
                            xytext=(3, dy - (9 * (i % 2) if dy < 0 else 0)), textcoords="offset points")
    ax.axvline(0.0, color="k", lw=0.6)
    ax.axhline(0.0, color="k", lw=0.6)
    if zoom:
        ax.set_xlim(-1.3, 0.15)
        ax.set_ylim(-1.1, 1.1)
    ax.set_xlabel("Re (1/s)")
    ax.set_ylabel("Im (rad/s)")
    ax.set_title(title + (" (zoom near the origin)" if zoom else ""), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")


def speed_table(gains, speeds=SPEEDS_KT):
    """Slowest non-heading root without and with the SAS at low speed (gains unchanged)."""
    lines = ["| airspeed (kt) | free: max Re without | with SAS | loaded: max Re without | with SAS |",
             "|---|---|---|---|---|"]
    for kt in speeds:
        row = [f"{kt:g}"]
        for kw in ({}, dict(force_ned=(0.0, 0.0, CABLE_LOAD_LB), point_body=(0.0, 0.0, H_FT))):
            lin = linear.linearize_helicopter(airspeed_kt=kt, **kw)
            for A in (lin.A, single.close_sas(lin, gains)):
                ev = np.linalg.eigvals(A)
                row.append(f"{max(ev.real[np.abs(ev) > 1e-9]):+.3f}")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def plot(results, path):
    fig, axes = plt.subplots(2, len(results), figsize=(12, 9))
    for j, (title, (op, cl)) in enumerate(results.items()):
        _draw(axes[0, j], op, cl, title, zoom=False)
        _draw(axes[1, j], op, cl, title, zoom=True)
    fig.suptitle("UH-60A hover eigenvalues without (x, grey names) and with (o, black names) the SAS\n"
                 "rigid body + quasi-steady aerodynamics, twinlift.linear.single; heading root at 0", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the low-speed table at 0 and 40 kt only")
    ap.add_argument("--out", type=Path, metavar="DIR",
                    help="folder of the figure (default docs/figures; with --quick a temporary folder)")
    args = ap.parse_args(argv)
    figure = out_dir(args.out, args.quick, DOCS / "figures", "twinlift-sas-") / FIGURE
    gains, authority = sas_gains.load_sas()
    targets = sas_gains.design_targets()
    cs = cases()
    free = next(iter(cs.values()))
    rule = sas_gains.design_gains(free.A, free.B_stick, targets)
    print("## On-axis hover derivatives (free helicopter)\n")
    print(derivative_table(free), "\n")
    print("## Design targets\n")
    print(", ".join(f"{k} = {v:g}" for k, v in targets.items()), "\n")
    print("single-axis target poles (1/s):", sas_gains.target_poles(targets), "\n")
    print("## Gains\n")
    print(gain_table(rule, gains), "\n")
    dev = np.max(np.abs(rule - gains) / np.abs(rule))
    print(f"largest relative difference rule vs sas.yaml: {dev:.2%}\n")
    results = {}
    for title, lin in cs.items():
        op, cl = linear.modes(lin), linear.modes(single.close_sas(lin, gains), lin.state_names)
        results[title] = (op, cl)
        tr = lin.trim
        print(f"## {title}\n")
        print(f"trim: phi {tr.phi_deg:.2f} deg, theta {tr.theta_deg:.2f} deg, theta0 {tr.theta0_deg:.2f}, "
              f"A1s {tr.A1s_deg:.2f}, B1s {tr.B1s_deg:.2f}, theta0TR {tr.theta0TR_deg:.2f} deg; "
              f"|f(x0, u0)| = {np.max(np.abs(lin.f0)):.1e}\n")
        print(single.mode_table(op, "without SAS"), "\n")
        print(single.mode_table(cl, "with SAS"), "\n")
        print(primary_table(op, cl), "\n")
        print("sign checks (nonlinear model, twinlift.control.sas.stick_perturbation):\n")
        print(sign_table(lin, gains), "\n")
    print("## Authority\n")
    print("authority (+- in): " + ", ".join(f"{n} {a:g}" for n, a in zip(sas_gains.AUTHORITY_NAMES, authority)), "\n")
    g = dict(zip(GAIN_NAMES, gains))
    d5 = math.radians(5.0)
    print(f"5 deg/s + 5 deg together: delta_e {g['K_q'] * d5 + g['K_theta'] * d5:.2f} in, "
          f"delta_a {g['K_p'] * d5 + g['K_phi'] * d5:.2f} in; 5 deg/s yaw rate: delta_p {g['K_r'] * d5:.2f} in; "
          f"5 ft/s sink: delta_c {abs(g['K_w']) * 5:.2f} in\n")
    print(authority_table(gains, authority), "\n")
    print("## Low speed, same gains (bank-mode trims)\n")
    print(speed_table(gains, QUICK_SPEEDS_KT if args.quick else SPEEDS_KT), "\n")
    plot(results, figure)
    print(f"wrote {figure.resolve().relative_to(ROOT) if ROOT in figure.resolve().parents else figure}")


if __name__ == "__main__":
    main()
