"""Issue 17 evidence: rotor losses, the main-rotor wake on the tail and tail-rotor options of the
UH-60A model, against TM-85890 Table 4, and the rotor's hover time constants.

    python scripts/rotor_fidelity.py [--quick] [--out DIR]

Writes into DIR (default docs/figures/uh60; with --quick a new temporary folder, never docs/):

* ``rotor_fidelity.md``: the markdown tables of docs/uh60.md section 11 (Table 4 at every tabulated
  speed for each option, the 20-60 kt targets of issue 17, hover power and figure of merit, the
  low-speed aperiodic mode, the loaded-hover tail-rotor collective band, the twin-lift trim
  margins of examples/paper_mission.yaml, the Pitt-Peters and flapping time constants);
* ``rotor_fidelity.json``: the same numbers;
* figures ``table4_options.png``, ``hover_power.png``, ``low_speed_divergence.png``,
  ``tr_collective_band.png``.

Options are overrides of twinlift/aero/data/uh60.yaml (the same names work as
``twinlift-trim --set NAME=VALUE`` and, in a mission file or on the command line,
``system.aero.uh60.NAME``); the defaults are the current model. The twin-lift trims run
``twinlift-trim examples/paper_mission.yaml --set system.aero.uh60.NAME=VALUE --json`` in a
subprocess. --quick: fewer options, speeds and combinations (about a minute less), for a check.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from twinlift import config  # noqa: E402
from twinlift import linear  # noqa: E402
from twinlift.analysis import references  # noqa: E402
from twinlift.aero import frames as fr  # noqa: E402
from twinlift.aero import main_rotor, tail_rotor, uh60  # noqa: E402
from twinlift.errors import TrimError  # noqa: E402
from twinlift.flight.trim_single import trim_single, trim_wrench  # noqa: E402
from script_out import out_dir  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
FIG_DIR = DOCS / "figures" / "uh60"
MISSION = ROOT / "examples" / "paper_mission.yaml"
#: the UH-60 options that meet issue 17's Table 4 targets (docs/uh60.md 11.9), from their example
TABLE4_SET = {k: float(v) for k, v in
              config.load(ROOT / "examples" / "paper_mission_table4_model.yaml").system.aero.uh60.items()}

# TM-85890 Table 4: kt -> (delta_e + aft, delta_a, delta_c, delta_p) in, theta, phi deg
TABLE4 = {int(v): tuple(row.values()) for v, row in references.table4().items()}
TABLE2 = {h: tuple(row.values()) for h, row in references.table2().items()}
COLS = (("θ", "theta_deg", 4, "deg"), ("φ", "phi_deg", 5, "deg"), ("δc", "delta_c_in", 2, "in"),
        ("δe", "delta_e_in", 0, "in"), ("δa", "delta_a_in", 1, "in"), ("δp", "delta_p_in", 3, "in"))
#: tolerances of the hover check (tests/test_trim_single.py) and the scale of the overall score
TOL = {"theta_deg": 0.5, "phi_deg": 0.5, "delta_c_in": 0.5, "delta_e_in": 1.0, "delta_a_in": 1.0, "delta_p_in": 1.0}
#: issue 17's targets at 20-60 kt
TARGET = {"delta_a_in": 0.5, "phi_deg": 0.5, "theta_deg": 0.5}
TARGET_KT = (20, 40, 60)
CABLE = {"force_ned": (0.0, 0.0, 12300.0), "point_body": (0.0, 0.0, 3.6)}  # paper Table 2, h = 3.6 ft
LIFT_DEG = 1.56  # collective the paper mission's 25-ft lift uses (docs/mission.md)
LIMITS = {"theta0": (13.0, 29.0), "A1s": (-11.0, 11.0), "B1s": (-17.7, 17.7), "theta0TR": (-12.0, 32.0)}

# (label, overrides): the candidates named in twinlift/aero/data/uh60.yaml
OPTIONS = (
    ("current model (defaults)", {}),
    ("MR tip loss B = 0.973", {"mr_tip_loss": 0.973}),
    ("MR kappa = 1.15 in the inflow", {"mr_kappa": 1.15}),
    ("MR kappa = 1.15 in the power only", {"mr_kappa": 1.15, "kappa_in_inflow": 0.0}),
    ("MR B = 0.973 and kappa = 1.15", {"mr_tip_loss": 0.973, "mr_kappa": 1.15}),
    ("wake skew: GenHel k_zt, k_xt at the tail", {"tail_wake_model": 1.0}),
    ("TR tip loss B = 0.92 (GenHel)", {"tr_tip_loss": 0.92}),
    ("TR kappa = 1.15", {"tr_kappa": 1.15}),
    ("TR coning 0.001455 deg/lb (GenHel)", {"tr_coning_deg_per_lb": 0.001455}),
    ("TR fin blockage 0.9 (GenHel)", {"tr_blockage": 0.9}),
    ("all losses: MR B 0.973, kappa 1.15; TR B 0.92, kappa 1.15",
     {"mr_tip_loss": 0.973, "mr_kappa": 1.15, "tr_tip_loss": 0.92, "tr_kappa": 1.15}),
    ("MR steady inflow gradient (Pitt-Peters first harmonic, mr_inflow_gradient = 1)", {"mr_inflow_gradient": 1.0}),
    ("GenHel stabilator tables (hs_surface_tables = 1)", {"hs_surface_tables": 1.0}),
    ("stabilator downwash 2 v_i (hs_k_mr = 2.0)", {"hs_k_mr": 2.0}),
    ("gradient and GenHel stabilator tables", {"mr_inflow_gradient": 1.0, "hs_surface_tables": 1.0}),
    ("gradient and hs_k_mr = 2.0", {"mr_inflow_gradient": 1.0, "hs_k_mr": 2.0}),
    ("Table 4 set: gradient, GenHel stabilator tables, hs_k_mr = 2.0 (examples/paper_mission_table4_model.yaml)",
     TABLE4_SET),
    ("Table 4 set with the moment forcing of the steady inflow (mr_inflow_moments = 1: the dynamic rotor's "
     "steady state)", {**TABLE4_SET, "mr_inflow_moments": 1.0}),
)
QUICK_OPTIONS = (0, 2, 5, 9, 11, 16)
FIG_OPTIONS = (0, 4, 5, 11, 16)  # curves in table4_options.png
FINE_KT = (1, 10, 20, 30, 40, 50, 60, 70, 80, 100, 120, 140)
EIG_KT = (1, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60)
QUICK_EIG_KT = (20, 25, 30, 40)
EIG_VARIANTS = (("current model", {}), ("GenHel wake skew (tail_wake_model = 1)", {"tail_wake_model": 1.0}),
                ("no main-rotor downwash on the stabilator (hs_k_mr = 0)", {"hs_k_mr": 0.0}),
                ("no downwash on stabilator and fin (hs_k_mr = vf_k_mr = 0)", {"hs_k_mr": 0.0, "vf_k_mr": 0.0}),
                ("Table 4 set (11.9)", TABLE4_SET))
# tail-rotor band: coning x fin interaction x TR tip loss x TR kappa
TR_CONING = (("P", {}), ("C", {"tr_coning_option": 1.0}), ("G", {"tr_coning_deg_per_lb": 0.001455}))
TR_FIN = (("no fin effect", {}), ("fin wash k_TR = 1", {"vf_k_tr": 1.0}), ("fin blockage 0.9", {"tr_blockage": 0.9}))
TR_B = (("B 1", {}), ("B 0.92", {"tr_tip_loss": 0.92}))
TR_K = (("kappa 1", {}), ("kappa 1.15", {"tr_kappa": 1.15}))


def params(ov):
    return uh60.load_params({**ov})


# ------------------------------------------------------------------------------------ Table 4
def table4_trims(ov, speeds=tuple(TABLE4)):
    P = params(ov)
    return {v: trim_single(v, P) for v in speeds}


def table4_errors(res):
    """{kt: {key: model - table}} at the Table 4 speeds."""
    return {v: {key: getattr(res[v], key) - TABLE4[v][col] for _, key, col, _ in COLS} for v in TABLE4 if v in res}


def score(err):
    """RMS over every speed and quantity of (model - table) / tolerance, and the hover verdict."""
    e = [err[v][k] / TOL[k] for v in err for k in TOL]
    hover_ok = all(abs(err[1][k]) <= TOL[k] for k in TOL)
    targets = {k: float(max(abs(err[v][k]) for v in TARGET_KT)) for k in TARGET}
    return float(np.sqrt(np.mean(np.square(e)))), hover_ok, targets


def table4_markdown(label, res):
    err = table4_errors(res)
    rms, hover_ok, _ = score(err)
    lines = [(f"**{label}** (model / Table 4; normalized RMS {rms:.2f}, hover {'within' if hover_ok else 'OUTSIDE'}"
              " tolerance)"), "",
             "| kt | " + " | ".join(f"{n} ({u})" for n, _, _, u in COLS) + " |", "|" + "---|" * (len(COLS) + 1)]
    for v in TABLE4:
        lines.append(f"| {v} | " + " | ".join(f"{getattr(res[v], key):.2f} / {TABLE4[v][col]:.2f}"
                                               for _, key, col, _ in COLS) + " |")
    return "\n".join(lines)


def summary_markdown(rows):
    """One line per option: its change against the current model and the targets."""
    head = ("| option | normalized RMS (all speeds) | hover within tolerance | max abs. error 20-60 kt: δa (in) "
            "| φ (deg) | θ (deg) | hover δc - table (in) | hover power MR (hp) | FM |")
    lines = [head, "|" + "---|" * 9]
    for r in rows:
        t = r["targets"]
        flags = {k: (" ✓" if t[k] <= TARGET[k] else "") for k in t}
        lines.append(f"| {r['label']} | {r['rms']:.2f} | {'yes' if r['hover_ok'] else 'no'} "
                     f"| {t['delta_a_in']:.2f}{flags['delta_a_in']} | {t['phi_deg']:.2f}{flags['phi_deg']} "
                     f"| {t['theta_deg']:.2f}{flags['theta_deg']} | {r['hover_dc']:+.2f} | {r['hover_p_mr']:.0f} "
                     f"| {r['fm']:.3f} |")
    return "\n".join(lines)


def targets_markdown(rows):
    """Lateral stick, roll and pitch at 20, 40, 60 kt: model (model - table), ✓ within issue 17's target."""
    keys = (("δa", "delta_a_in", 1, "in"), ("φ", "phi_deg", 5, "deg"), ("θ", "theta_deg", 4, "deg"))
    speeds = " / ".join(str(v) for v in TARGET_KT)
    lines = ["| option | " + " | ".join(f"{n} {speeds} kt ({u})" for n, _, _, u in keys) + " |", "|---|---|---|---|",
             "| TM-85890 Table 4 | " + " | ".join(" / ".join(f"{TABLE4[v][col]:.2f}" for v in TARGET_KT)
                                               for _, _, col, _ in keys) + " |"]
    for r in rows:
        cells = []
        for _, key, col, _ in keys:
            parts = []
            for v in TARGET_KT:
                m = getattr(r["res"][v], key)
                e = m - TABLE4[v][col]
                parts.append(f"{m:.2f} ({e:+.2f}){' ✓' if abs(e) <= TARGET[key] else ''}")
            cells.append(" / ".join(parts))
        lines.append(f"| {r['label']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def delta_markdown(base, rows):
    """Change of each Table 4 quantity (option - current model) at every speed."""
    lines = ["| option | " + " | ".join(f"{v} kt" for v in TABLE4) + " |", "|" + "---|" * (len(TABLE4) + 1)]
    for r in rows[1:]:
        cells = []
        for v in TABLE4:
            d = {key: getattr(r["res"][v], key) - getattr(base[v], key) for _, key, _, _ in COLS}
            cells.append("θ {theta_deg:+.2f} φ {phi_deg:+.2f} δc {delta_c_in:+.2f} δe {delta_e_in:+.2f} "
                         "δa {delta_a_in:+.2f} δp {delta_p_in:+.2f}".format(**d))
        lines.append(f"| {r['label']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


# ------------------------------------------------------------------------------- hover power
def hover_power(ov):
    """Hover (0 kt) main-rotor power against momentum theory: (T lb, P_MR hp, P_ideal hp, FM, P_TR hp)."""
    P = params(ov)
    r = trim_single(0.0, P)
    area = math.pi * P["mr_radius"] ** 2
    p_ideal = r.thrust_lb * math.sqrt(r.thrust_lb / (2 * P["rho"] * area)) / fr.HP
    return r.thrust_lb, r.power_hp_mr, p_ideal, p_ideal / r.power_hp_mr, r.power_hp_tr


def power_curve(ov, weights):
    out = []
    for W in weights:
        try:
            T, pm, pi, fm, _ = hover_power({**ov, "weight": W})
        except TrimError:
            continue
        out.append((W, T, pm, pi, fm))
    return out


# ---------------------------------------------------------------------- low-speed aperiodic mode
def largest_real_root(ov, v):
    P = params(ov)
    lin = linear.linearize_helicopter(P, airspeed_kt=v, mode="bank")
    ev = np.linalg.eigvals(lin.A[:8, :8])  # heading is neutral
    real = [e.real for e in ev if abs(e.imag) < 1e-9]
    cplx = [e.real for e in ev if abs(e.imag) >= 1e-9]
    return max(real) if real else float("nan"), max(cplx) if cplx else float("nan")


# ------------------------------------------------------------------------- tail-rotor band
def tr_band(combos):
    out = []
    for parts in combos:
        label = ", ".join(p[0] for p in parts)
        ov = {}
        for p in parts:
            ov.update(p[1])
        r = trim_wrench(params(ov), 0.0, enforce_limits=False, **CABLE)
        out.append({"label": label, "overrides": ov, "theta0TR_deg": r.theta0TR_deg, "theta0_deg": r.theta0_deg,
                    "delta_p_in": r.delta_p_in, "phi_deg": r.phi_deg})
    return out


# -------------------------------------------------------------------------- twin-lift trim margins
def twin_trim(ov):
    # the limits are widened so that a trim beyond them still gives its numbers (its margin is then < 0;
    # twinlift-trim's --ignore-limits does not apply to mission files)
    cmd = [sys.executable, "-m", "twinlift.cli.trim", str(MISSION), "--json",
           "--set", "system.limits_deg.theta0=[13, 40]", "--set", "system.limits_deg.theta0TR=[-12, 40]"]
    for k, v in ov.items():
        cmd += ["--set", f"system.aero.uh60.{k}={v}"]
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, check=False)
    if p.returncode != 0:
        return {"error": (p.stderr or p.stdout).strip().splitlines()[-1:]}
    d = json.loads(p.stdout)
    h = d["helicopters"][0]
    margins = {"theta0": LIMITS["theta0"][1] - h["theta0_deg"], "theta0TR": LIMITS["theta0TR"][1] - h["theta0TR_deg"],
               "A1s": LIMITS["A1s"][1] - abs(h["A1s_deg"]), "B1s": LIMITS["B1s"][1] - abs(h["B1s_deg"])}
    return {"theta0_deg": h["theta0_deg"], "theta0TR_deg": h["theta0TR_deg"], "A1s_deg": h["A1s_deg"],
            "B1s_deg": h["B1s_deg"], "phi_deg": h["phi_deg"], "theta_deg": h["theta_deg"], "margins": margins}


def twin_markdown(rows):
    lines = [("| option | φ | θ | θ0 | B1s | A1s | θ0TR (deg) | margin θ0 | margin θ0TR | θ0 margin after the 25-ft lift "
              f"({LIFT_DEG} deg) |"), "|" + "---|" * 10]
    ref = TABLE2[3.6]
    lines.append(f"| paper Table 2 (h = 3.6 ft) | {ref[0]:.2f} | {ref[1]:.2f} | {ref[2]:.2f} | {ref[3]:.2f} | {ref[4]:.2f} "
                 f"| {ref[5]:.2f} | {29 - ref[2]:.2f} | {32 - ref[5]:.2f} | {29 - ref[2] - LIFT_DEG:.2f} |")
    for r in rows:
        t = r["twin"]
        if "error" in t:
            lines.append(f"| {r['label']} | failed: {' '.join(t['error'])} |" + " |" * 9)
            continue
        m = t["margins"]
        lines.append(f"| {r['label']} | {t['phi_deg']:.2f} | {t['theta_deg']:.2f} | {t['theta0_deg']:.2f} "
                     f"| {t['B1s_deg']:.2f} | {t['A1s_deg']:.2f} | {t['theta0TR_deg']:.2f} | {m['theta0']:.2f} "
                     f"| {m['theta0TR']:.2f} | {m['theta0'] - LIFT_DEG:+.2f} |")
    return "\n".join(lines)


# ---------------------------------------------------------------------- time constants at hover
def time_constants():
    """Pitt-Peters inflow and flapping time constants of one UH-60A at hover (16,400 lb, sea level)."""
    P = params({})
    r = trim_single(0.0, P)
    rho = P["rho"]
    rd = main_rotor.data(P, rho)
    om = P["mr_omega"]
    lam0 = -r.lambda_mr  # induced inflow ratio (+ down); hover: mu_z = 0
    ct = r.thrust_lb / (rho * math.pi * rd.radius**2 * (om * rd.radius) ** 2)
    # the model's own thrust slope dC_T/dlambda (flapping included) at the trim controls
    u = np.radians([r.theta0_deg, r.A1s_deg, r.B1s_deg, r.theta0TR_deg])
    kin = main_rotor.kinematics([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], P)
    from twinlift.aero import rotor
    fs = rotor.flapping_system(kin, u[0], u[1], u[2], rd)
    a_c, a_l = rotor.flapping_affine(fs)
    _, ct1 = rotor.thrust_coefficient_affine(fs, a_c, a_l, rd)
    ct1 = float(ct1)
    a_sigma = rd.lift_slope * rd.sigma
    m11, m22 = 128 / (75 * math.pi), 16 / (45 * math.pi)
    gam, eps = float(rd.lock), float(rd.eps)
    c4 = (1 - eps) ** 4 / 4 + eps * (1 - eps) ** 3 / 3
    D = gam / 2 * c4  # rotating-frame flap damping per rev (hover, u_T = x)
    p2 = float(rd.p2)
    regress = complex(-D / 2, math.sqrt(p2 - D * D / 4) - 1)  # fixed-frame regressing flap root per rev
    # tail rotor (GenHel's inflow lag (4/3 pi)/(Omega_T V_T), V_T = lambda_T in hover)
    rt = tail_rotor.data(P, rho)
    ct_tr = r.thrust_tr_lb / (rho * math.pi * rt.radius**2 * (rt.omega * rt.radius) ** 2)
    lam_tr = math.sqrt(ct_tr / 2)
    # the dynamic rotor's rotor block (body held), with the moment forcing of Pitt-Peters
    block = np.linalg.eigvals(linear.linearize_helicopter(P, 0.0, rotor_model="dynamic").A[9:, 9:])
    slow = max(block, key=lambda e: e.real)
    fast = min((e for e in block if abs(e.imag) > 1e-9), key=lambda e: e.real)
    k_eff = lam0 / (lam0 + a_sigma / 16)  # quasi-static cyclic inflow: Lock number times this
    rows = [
        ("C_T, lambda_0 = sqrt(C_T/2), a sigma, gamma, eps, P^2", "",
         f"{ct:.5f}, {lam0:.4f}, {a_sigma:.3f}, {gam:.3f}, {eps:.4f}, {p2:.4f}", "trim at 0 kt"),
        ("Pitt-Peters uniform, inflow alone", "M11/(4 lambda_0 Omega), M11 = 128/(75 pi)",
         f"{m11 / (4 * lam0 * om):.3f} s", "Peters' perturbation mass flow 2 V_m = 4 lambda_0"),
        ("Pitt-Peters uniform, with the thrust change", "M11/(Omega (4 lambda_0 + dC_T/dlambda))",
         f"{m11 / (om * (4 * lam0 + ct1)):.3f} s", f"dC_T/dlambda = {ct1:.4f} from the model (a sigma/4 = {a_sigma / 4:.4f})"),
        ("Pitt-Peters uniform, uncorrected M11 = 8/(3 pi)", "M11/(4 lambda_0 Omega)", f"{8 / (3 * math.pi) / (4 * lam0 * om):.3f} s",
         "Pitt and Peters 1981 'uncorrected' value (MBDyn note)"),
        ("Pitt-Peters cyclic (lambda_1s, lambda_1c)", "M22/(lambda_0 Omega), M22 = 16/(45 pi)",
         f"{m22 / (lam0 * om):.3f} s", "without the aerodynamic-moment forcing"),
        ("tip-path plane, textbook", "16/(gamma Omega)", f"{16 / (gam * om):.3f} s", "eps = 0"),
        ("tip-path plane, this hinge offset", "2/(D Omega), D = (gamma/2) c4",
         f"{2 / (D * om):.3f} s", (f"c4 = (1-eps)^4/4 + eps (1-eps)^3/3 = {c4:.4f}; regressing root "
                                   f"{regress.real * om:.2f} {regress.imag * om:+.2f}i rad/s")),
        ("tip-path plane with the moment forcing, cyclic inflow quasi-static", "tau_f (1 + a sigma/(16 lambda_0))",
         f"{2 / (D * om) / k_eff:.3f} s", "effective Lock number gamma lambda_0/(lambda_0 + a sigma/16), central hinge"),
        ("flapping with the cyclic inflow and its moment forcing (dynamic rotor, body held)",
         "roots of uh60.main_rotor_dynamics",
         f"{slow.real:.2f} {abs(slow.imag):+.2f}i and {fast.real:.2f} {abs(fast.imag):+.2f}i rad/s",
         "the slow pair the flapping, the fast one the cyclic inflow (tests/hover_rotor_model.py agrees to 1 %)"),
        ("coning mode", "rotating root -D/2 +- i sqrt(P^2 - D^2/4)",
         f"zeta {D / (2 * math.sqrt(p2)):.2f}, {math.sqrt(p2) * om:.1f} rad/s", "oscillatory: keep a0 quasi-steady or second order"),
        ("tail-rotor inflow lag", "(4/(3 pi))/(Omega_T lambda_T)", f"{4 / (3 * math.pi) / (rt.omega * lam_tr):.3f} s",
         "J-GenHel XKINF form"),
    ]
    return rows, {"CT": ct, "lambda0": lam0, "a_sigma": a_sigma, "gamma": gam, "eps": eps, "P2": p2, "dCT_dlambda": ct1,
                  "tau_pp0": m11 / (4 * lam0 * om), "tau_pp0_thrust": m11 / (om * (4 * lam0 + ct1)),
                  "tau_pp1": m22 / (lam0 * om), "tau_flap_textbook": 16 / (gam * om), "tau_flap_offset": 2 / (D * om),
                  "tau_tr_inflow": 4 / (3 * math.pi) / (rt.omega * lam_tr),
                  "flap_root_with_moments": [slow.real, abs(slow.imag)], "cyclic_inflow_root_with_moments": [fast.real, abs(fast.imag)]}


def constants_markdown(rows):
    lines = ["| quantity | formula | value | note |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return "\n".join(lines)



# ------------------------------------------------------------------------------------- figures
def plot_table4(curves, path):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    panels = (("lateral stick δa (in, + right)", "delta_a_in", 1), ("roll φ (deg)", "phi_deg", 5),
              ("pitch θ (deg)", "theta_deg", 4))
    tv = np.array(list(TABLE4))
    for ax, (title, key, col) in zip(axes, panels):
        for k, (label, res) in enumerate(curves):
            v = sorted(res)
            ax.plot(v, [getattr(res[x], key) for x in v], "-" if k == 0 else "--", lw=1.6 if k == 0 else 1.1,
                    label=label)
        tab = np.array([TABLE4[v][col] for v in TABLE4])
        ax.plot(tv, tab, "o", color="k", label="TM-85890 Table 4")
        for v in TARGET_KT:
            ax.errorbar(v, TABLE4[v][col], yerr=TARGET[key], color="k", capsize=4, lw=0.8)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("airspeed (kt)")
        ax.axvspan(20, 60, color="0.9", zorder=0)
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle("UH-60A trim against TM-85890 Table 4 with the issue-17 options (bars: the 20-60 kt targets; "
                 "bank trims below 60 kt, wings level above)", fontsize=10)
    fig.tight_layout(rect=(0, 0.13, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_power(curves, path):
    fig, ax = plt.subplots(figsize=(6.8, 4.4))
    for k, (label, pts) in enumerate(curves):
        if not pts:
            continue
        T = [p[1] for p in pts]
        ref = min(pts, key=lambda p: abs(p[0] - 16400.0))
        ax.plot(T, [p[2] for p in pts], ("o-", "s--", "^-", "v--")[k % 4], ms=4, mfc="none",
                label=f"{label} (FM {ref[4]:.3f} at {ref[0]:.0f} lb)")
        if k == 0:
            ax.plot(T, [p[3] for p in pts], "k:", label="momentum theory (ideal induced power)")
    ax.set_xlabel("main-rotor thrust in hover (lb)")
    ax.set_ylabel("main-rotor shaft power (hp)")
    ax.set_title("Hover power against momentum theory (sea level, weight swept)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_eig(eig, path):
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    for k, (label, pts) in enumerate(eig.items()):
        v = sorted(pts)
        grow = [max(pts[x]) for x in v]
        ax.plot(v, grow, "-", color=f"C{k}", lw=1.2, label=label)
        ax.plot([x for x in v if pts[x][0] >= pts[x][1]], [pts[x][0] for x in v if pts[x][0] >= pts[x][1]], "o",
                color=f"C{k}", ms=4)
        ax.plot([x for x in v if pts[x][0] < pts[x][1]], [pts[x][1] for x in v if pts[x][0] < pts[x][1]], "x",
                color=f"C{k}", ms=5)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.axvspan(25, 40, color="0.9", zorder=0)
    ax.set_xlabel("airspeed (kt)")
    ax.set_ylabel("largest real part of an eigenvalue (1/s)")
    ax.set_title("Least stable mode of one UH-60A, open loop, 16,400 lb (o aperiodic, x oscillatory)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_band(band, path):
    band = sorted(band, key=lambda b: b["theta0TR_deg"])
    fig, ax = plt.subplots(figsize=(7.5, 0.22 * len(band) + 1.6))
    y = np.arange(len(band))
    ax.barh(y, [b["theta0TR_deg"] for b in band], color=["C3" if b["theta0TR_deg"] > 32 else "C0" for b in band])
    ax.set_yticks(y, [b["label"] for b in band], fontsize=6)
    ax.axvline(32.0, color="C3", lw=1, label="limit 32 deg")
    ax.axvline(TABLE2[3.6][5], color="k", ls="--", lw=1, label=f"paper Table 2 {TABLE2[3.6][5]} deg")
    ax.set_xlim(26, max(34.0, max(b["theta0TR_deg"] for b in band) + 0.5))
    ax.set_xlabel("tail-rotor collective θ0TR in the loaded hover (deg; 12,300 lb at 3.6 ft)")
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3, axis="x")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ---------------------------------------------------------------------------------------- main
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer options, speeds and combinations")
    parser.add_argument("--out", type=Path, metavar="DIR",
                        help="folder of the tables and figures (default docs/figures/uh60; --quick: a temporary folder)")
    args = parser.parse_args(argv)
    out = out_dir(args.out, args.quick, FIG_DIR, "twinlift-rotor-fidelity-")
    out.mkdir(parents=True, exist_ok=True)
    options = [OPTIONS[i] for i in QUICK_OPTIONS] if args.quick else list(OPTIONS)

    md, js = [], {"options": []}
    rows = []
    for label, ov in options:
        res = table4_trims(ov)
        rms, hover_ok, targets = score(table4_errors(res))
        T, pm, pi, fm, ptr = hover_power(ov)
        loaded = trim_wrench(params(ov), 0.0, enforce_limits=False, **CABLE)
        twin = twin_trim(ov)
        rows.append({"label": label, "overrides": ov, "res": res, "rms": rms, "hover_ok": hover_ok, "targets": targets,
                     "hover_dc": res[1].delta_c_in - TABLE4[1][2], "hover_p_mr": pm, "fm": fm, "twin": twin})
        js["options"].append({"label": label, "overrides": ov, "rms": rms, "hover_ok": hover_ok, "targets": targets,
                              "table4": {v: {key: getattr(res[v], key) for _, key, _, _ in COLS} for v in res},
                              "hover": {"thrust_lb": T, "power_hp_mr": pm, "power_hp_ideal": pi, "FM": fm,
                                        "power_hp_tr": ptr},
                              "loaded_hover": {"theta0_deg": loaded.theta0_deg, "theta0TR_deg": loaded.theta0TR_deg},
                              "twin_trim": twin})
        print(f"{label}: RMS {rms:.2f}, hover {'ok' if hover_ok else 'outside'}, 20-60 kt max errors "
              + ", ".join(f"{k} {float(t):.2f}" for k, t in targets.items()), flush=True)
    md.append("## Summary: each option against TM-85890 Table 4 and the issue-17 targets\n")
    md.append(summary_markdown(rows))
    md.append("\n## Issue 17's targets at 20-60 kt: lateral stick within 0.5 in, roll and pitch within 0.5 deg "
              "(model (model - table))\n")
    md.append(targets_markdown(rows))
    md.append("\n## Change against the current model at every Table 4 speed (option - current)\n")
    md.append(delta_markdown(rows[0]["res"], rows))
    md.append("\n## Table 4 at every tabulated speed\n")
    for r in rows:
        md.append(table4_markdown(r["label"], r["res"]) + "\n")
    md.append("## Twin-lift trim of examples/paper_mission.yaml (Eq. 59, h = 3.6 ft) and its margins\n")
    md.append(twin_markdown(rows))

    # figures: trim curves and hover power
    fig_opts = [OPTIONS[i] for i in (FIG_OPTIONS if not args.quick else (0, 5, 16))]
    speeds = tuple(TABLE4) if args.quick else FINE_KT
    curves = [(label, table4_trims(ov, speeds)) for label, ov in fig_opts]
    plot_table4(curves, out / "table4_options.png")
    weights = (16400.0,) if args.quick else (12000.0, 14000.0, 16400.0, 18000.0, 20000.0, 22000.0)
    pw = [(label, power_curve(ov, weights)) for label, ov in
          (OPTIONS[0], OPTIONS[1], OPTIONS[2], OPTIONS[4])]
    plot_power(pw, out / "hover_power.png")
    js["hover_power_curves"] = {label: pts for label, pts in pw}

    # low-speed aperiodic mode
    kts = QUICK_EIG_KT if args.quick else EIG_KT
    eig = {label: {v: largest_real_root(ov, v) for v in kts} for label, ov in EIG_VARIANTS}
    plot_eig(eig, out / "low_speed_divergence.png")
    md.append("\n## Least stable modes of one helicopter, open loop: largest real eigenvalue (1/s; in brackets "
              "the largest real part of the oscillatory modes)\n")
    md.append("| variant | " + " | ".join(f"{v} kt" for v in kts) + " |")
    md.append("|" + "---|" * (len(kts) + 1))
    for label, pts in eig.items():
        md.append(f"| {label} | " + " | ".join(f"{pts[v][0]:+.3f} ({pts[v][1]:+.3f})" for v in kts) + " |")
    js["eigenvalues"] = {label: {str(v): pts[v] for v in pts} for label, pts in eig.items()}

    # tail-rotor band
    if args.quick:
        combos = [(c, f, TR_B[0], TR_K[0]) for c in TR_CONING for f in TR_FIN]
    else:
        combos = [(c, f, b, k) for c in TR_CONING for f in TR_FIN for b in TR_B for k in TR_K]
    band = tr_band(combos)
    plot_band(band, out / "tr_collective_band.png")
    vals = [b["theta0TR_deg"] for b in band]
    md.append(f"\n## Loaded-hover tail-rotor collective (paper Table 2 case, h = 3.6 ft) across tail-rotor options: "
              f"{min(vals):.2f} to {max(vals):.2f} deg ({sum(v > 32 for v in vals)} of {len(vals)} beyond the 32 deg "
              "limit)\n")
    md.append("| coning, fin, TR tip loss, TR kappa | θ0TR (deg) | δp (in) | θ0 (deg) | φ (deg) |")
    md.append("|---|---|---|---|---|")
    for b in sorted(band, key=lambda b: b["theta0TR_deg"]):
        md.append(f"| {b['label']} | {b['theta0TR_deg']:.2f} | {b['delta_p_in']:.2f} | {b['theta0_deg']:.2f} "
                  f"| {b['phi_deg']:.2f} |")
    js["tr_band"] = band

    # time constants
    rows_tc, tc = time_constants()
    md.append("\n## Hover time constants of the rotor (formulas with the model's UH-60A data)\n")
    md.append(constants_markdown(rows_tc))
    js["time_constants"] = tc

    (out / "rotor_fidelity.md").write_text("\n".join(md) + "\n", encoding="utf-8")
    (out / "rotor_fidelity.json").write_text(json.dumps(js, indent=1, default=float), encoding="utf-8")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
