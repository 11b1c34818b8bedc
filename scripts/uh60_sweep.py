"""UH-60A level-flight trim sweep against NASA TM-85890 Table 4, and power required.

Writes uh60_trim_sweep.png and uh60_power.png (default: docs/figures/) and prints, in markdown,
the validation summary of docs/uh60.md (hover check and compact sweep), the Table 4 comparison (also
with the alternative vf_k_tr = 1, tail-rotor wash on the fin), the trim internals and the paper's
Table 2 (hover with the cable load) comparison. Model: twinlift.flight.trim_single (one UH-60A,
twinlift/aero/data/uh60.yaml, 16,400 lb, sea level).

    .venv/bin/python scripts/uh60_sweep.py [--set name=value ...] [--out DIR]     (a few seconds)
    .venv/bin/python scripts/uh60_sweep.py --quick [--out DIR]

--quick computes every table as above but the figures' sweep at 6 airspeeds instead of 35, and
writes the figures into --out (default: a new temporary folder), never into docs/.

Table 4 (16,400 lb, GenHel trim as transcribed by coasho/DecisionDRLTest aircraft/uh60/uh60.toml
[targets]) and the paper's Table 2 come from twinlift/data/references.yaml (twinlift.analysis.references,
sources there). Sticks are in TM senses: longitudinal + aft. The model's sticks include the
steady pitch bias actuator (TM-85890 Fig. 11); "no PBA" columns are without it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from twinlift.analysis import references  # noqa: E402
from twinlift.aero import uh60  # noqa: E402
from twinlift.cli.trim import parse_sets  # noqa: E402
from twinlift.flight.trim_single import trim_single, trim_wrench  # noqa: E402
from script_out import out_dir  # noqa: E402

DOCS = Path(__file__).resolve().parents[1] / "docs"
FIG_DIR = DOCS / "figures"
FINE_KT = [0, 1, 5] + list(range(10, 161, 5))   # the figures' sweep
QUICK_KT = [0, 1, 40, 80, 120, 160]             # the same with --quick

# TM-85890 Table 4 and the paper's Table 2 (twinlift/data/references.yaml, sources there):
# Table 4: kt -> (delta_e + aft, delta_a, delta_c, delta_p) in, theta, phi deg
TABLE4 = {int(v): tuple(row.values()) for v, row in references.table4().items()}
# Table 2: h -> (phi, theta, theta0, B1s, A1s, theta0TR) deg
TABLE2 = {h: tuple(row.values()) for h, row in references.table2().items()}


# validation summary of docs/uh60.md: (label, TrimResult attribute, TABLE4 column, hover tolerance)
SUMMARY = (
    ("pitch θ (deg)", "theta_deg", 4, 0.5),
    ("roll φ (deg)", "phi_deg", 5, 0.5),
    ("collective δc (in)", "delta_c_in", 2, 0.5),
    ("longitudinal δe (in, + aft)", "delta_e_in", 0, 1.0),
    ("lateral δa (in, + right)", "delta_a_in", 1, 1.0),
    ("pedal δp (in, + right)", "delta_p_in", 3, 1.0),
)


def hover_check_markdown(r):
    lines = ["| quantity | model | Table 4 | difference | tolerance |", "|" + "---|" * 5]
    for name, key, col, tol in SUMMARY:
        got, ref = getattr(r, key), TABLE4[1][col]
        flag = "" if abs(got - ref) <= tol else " (exceeded)"
        lines.append(f"| {name} | {got:.2f} | {ref:.2f} | {got - ref:+.2f} | {tol:g}{flag} |")
    return "\n".join(lines)


def summary_markdown(results):
    head = "| kt | θ (deg) | φ (deg) | δc (in) | δe (in, + aft) | δa (in) | δp (in) |"
    lines = [head, "|" + "---|" * 7]
    for v, r in results.items():
        cells = [f"{getattr(r, key):.2f} / {TABLE4[v][col]:.2f}" for _, key, col, _ in SUMMARY]
        lines.append(f"| {v} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table4_markdown(results):
    head = ("| kt | mode | long. δe (in, + aft) | no PBA | lat. δa (in) | coll. δc (in) | pedal δp (in) "
            "| θ (deg) | φ (deg) | β (deg) |")
    lines = [head, "|" + "---|" * 10]
    for v, r in results.items():
        de, da, dc, dp, th, ph = TABLE4[v]
        lines.append(
            f"| {v} | {r.mode} | {r.delta_e_in:.3f} ({de:.3f}) | {r.delta_e_in_nopba:.3f} | {r.delta_a_in:.3f} ({da:.3f}) "
            f"| {r.delta_c_in:.3f} ({dc:.3f}) | {r.delta_p_in:.3f} ({dp:.3f}) | {r.theta_deg:.2f} ({th:.2f}) "
            f"| {r.phi_deg:.2f} ({ph:.2f}) | {r.beta_deg:.2f} |")
    return "\n".join(lines)


def internals_markdown(results):
    lines = ["| kt | θ0 | A1s | B1s | θ0TR (deg) | a0 | a1 | b1 (deg) | T (lb) | T_TR (lb) | μ | λ "
             "| i_HS (deg) | P_MR | P_TR | P total (hp) |", "|" + "---|" * 16]
    for v, r in results.items():
        lines.append(f"| {v} | {r.theta0_deg:.2f} | {r.A1s_deg:.2f} | {r.B1s_deg:.2f} | {r.theta0TR_deg:.2f} "
                     f"| {r.a0_deg:.2f} | {r.a1_deg:.2f} | {r.b1_deg:.2f} | {r.thrust_lb:.0f} | {r.thrust_tr_lb:.0f} "
                     f"| {r.mu:.4f} | {r.lambda_mr:.4f} | {r.i_HS_deg:.1f} | {r.power_hp_mr:.0f} | {r.power_hp_tr:.0f} "
                     f"| {r.power_hp_total:.0f} |")
    return "\n".join(lines)


def table2_markdown(P):
    variants = (("default (TR option P, no fin wash k_TR = 0)", {}), ("TR option C", {"tr_coning_option": 1.0}),
                ("TR option P, fin wash (k_TR = 1)", {"vf_k_tr": 1.0}))
    lines = ["| variant | h (ft) | φ | θ | θ0 | B1s | A1s | θ0TR (deg) | δc (in) |", "|" + "---|" * 9]
    for h, ref in TABLE2.items():
        lines.append(f"| paper Table 2 | {h} | " + " | ".join(f"{x:.2f}" for x in ref) + " | |")
        for name, ov in variants:
            r = trim_wrench({**P, **ov}, 0.0, force_ned=(0.0, 0.0, 12300.0), point_body=(0.0, 0.0, h),
                            enforce_limits=False)
            lines.append(f"| {name} | {h} | {r.phi_deg:.2f} | {r.theta_deg:.2f} | {r.theta0_deg:.2f} | {r.B1s_deg:.2f} "
                         f"| {r.A1s_deg:.2f} | {r.theta0TR_deg:.2f} | {r.delta_c_in:.2f} |")
    return "\n".join(lines)


def plot_sweep(fine, results, path):
    v = np.array(list(fine))
    tv = np.array(list(TABLE4))
    tab = np.array(list(TABLE4.values()))
    panels = (
        ("collective δc (in)", "delta_c_in", None, 2),
        ("longitudinal δe (in, + aft)", "delta_e_in", "delta_e_in_nopba", 0),
        ("lateral δa (in, + right)", "delta_a_in", None, 1),
        ("pedal δp (in, + right)", "delta_p_in", None, 3),
        ("pitch θ (deg)", "theta_deg", None, 4),
        ("roll φ (deg)", "phi_deg", None, 5),
    )
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharex=True)
    for ax, (title, key, key2, col) in zip(axes.ravel(), panels):
        ax.plot(v, [getattr(fine[x], key) for x in fine], "-", color="C0", label="model (with PBA)" if key2 else "model")
        if key2:
            ax.plot(v, [getattr(fine[x], key2) for x in fine], "--", color="C0", alpha=0.6, label="model, no PBA")
        ax.plot(tv, tab[:, col], "o", color="C3", label="TM-85890 Table 4")
        if key == "phi_deg":
            ax.plot(v, [fine[x].beta_deg for x in fine], ":", color="C2", label="model sideslip β")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        ax.axvline(60, color="0.6", lw=0.8, ls=":")
    for ax in axes[1]:
        ax.set_xlabel("airspeed (kt)")
    for ax in axes.ravel():
        ax.legend(fontsize=7)
    fig.suptitle("UH-60A level-flight trim, 16,400 lb, sea level (bank trims below 60 kt, wings level above)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def plot_power(fine, path):
    v = np.array(list(fine))
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.plot(v, [fine[x].power_hp_total for x in fine], "-", label="total")
    ax.plot(v, [fine[x].power_hp_mr for x in fine], "--", label="main rotor")
    ax.plot(v, [fine[x].power_hp_tr for x in fine], ":", label="tail rotor")
    ax.set_xlabel("airspeed (kt)")
    ax.set_ylabel("shaft power (hp)")
    ax.set_title("UH-60A power required, 16,400 lb, sea level (model)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", dest="sets",
                        help="override an entry of twinlift/aero/data/uh60.yaml (repeatable)")
    parser.add_argument("--quick", action="store_true", help="the figures' sweep at 6 airspeeds instead of 35")
    parser.add_argument("--out", type=Path, metavar="DIR",
                        help="folder of the figures (default docs/figures; with --quick a temporary folder)")
    args = parser.parse_args(argv)
    out = out_dir(args.out, args.quick, FIG_DIR, "twinlift-uh60-")
    P = uh60.load_params(parse_sets(args.sets))
    results = {v: trim_single(v, P) for v in TABLE4}
    fine = {v: trim_single(v, P) for v in (QUICK_KT if args.quick else FINE_KT)}
    out.mkdir(parents=True, exist_ok=True)
    plot_sweep(fine, results, out / "uh60_trim_sweep.png")
    plot_power(fine, out / "uh60_power.png")
    print("## Hover check (1 kt) against TM-85890 Table 4\n")
    print(hover_check_markdown(results[1]))
    print("\n## Validation summary sweep (model / Table 4)\n")
    print(summary_markdown(results))
    print("\n## TM-85890 Table 4 comparison (model (table))\n")
    print(table4_markdown(results))
    finwash = {v: trim_single(v, {**P, "vf_k_tr": 1.0}) for v in TABLE4}
    print("\n## Alternative: tail-rotor wash on the fin (vf_k_tr = 1), model / Table 4\n")
    print(summary_markdown(finwash))
    print("\n## Trim internals\n")
    print(internals_markdown(results))
    print("\n## Paper Table 2: hover with a vertical 12,300 lb cable force\n")
    print(table2_markdown(P))
    best = min(fine, key=lambda x: fine[x].power_hp_total)
    print(f"\nminimum power {fine[best].power_hp_total:.0f} hp at {best} kt; hover (0 kt) {fine[0].power_hp_total:.0f} hp")
    print(f"wrote {out / 'uh60_trim_sweep.png'} and {out / 'uh60_power.png'}")


if __name__ == "__main__":
    main()
