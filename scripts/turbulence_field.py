"""The turbulence each body meets (issue 30): the Dryden field against its specification.

    .venv/bin/python scripts/turbulence_field.py [--out DIR] [--seeds N] [--duration S]
    .venv/bin/python scripts/turbulence_field.py --quick [--out DIR]

The case: examples/hover_turbulence.yaml (a hover at 158 ft rotor height in a 10-kt wind
with log shear, moderate MIL-F-8785C turbulence) with the wind from 135 deg, so that the two
helicopters, 107 ft apart along the 45-deg line, are side by side across the wind. The air
is the step's own input (setup.air: the nominal points, model dryden), evaluated for
--seeds seeds (default 8) over --duration s (default 900; the first 10 s, the climb, left
out), and compared with the Dryden forms written out here from MIL-F-8785C / Etkin (not
the package's):

* the gust correlation between the helicopters' main rotor hubs, per component, against the
  component-wise isotropic Dryden value g + (f - g)(r_c/r)^2, f = exp(-r/L),
  g = (1 - r/2L) exp(-r/L) (L the component's 8785C length at the rotors' height), and for
  the earlier 1-D record (model dryden_line);
* the correlation against separation, 0-300 ft across and along the wind, of the
  helicopters' field sampled along the rotors' path (the same realisation);
* the one-sided PSD (per Hz, Welch) at main rotor 1 and at the load against the 8785C
  spectra at each one's speed through the air, in ten log bands from 0.05 to 2 Hz, and the
  earlier record's at the rotor.

Writes field.png and field.json (default docs/figures/turbulence/) and prints the numbers
docs/atmosphere.md section 7 quotes. --quick: one seed, 120 s, into a temporary folder
(its numbers are not quotable: the estimates need the long records).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.signal import welch  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from twinlift import Mission, signals  # noqa: E402
from twinlift.air import dryden_field as dfield  # noqa: E402
from twinlift.air import points as air  # noqa: E402
from twinlift.examples import path as example  # noqa: E402
from script_out import out_dir  # noqa: E402

DOCS = ROOT / "docs" / "figures" / "turbulence"
WIND_FROM_DEG = 135.0
SETTLE_S = 10.0
BAND_HZ = (0.05, 2.0)
SEPARATIONS_FT = np.array([0, 10, 25, 50, 75, 107, 150, 200, 250, 300], float)


# ------------------------------------------------ the references (MIL-F-8785C, Etkin)

def f_long(r, L):
    """Dryden longitudinal correlation: separation along the component."""
    return np.exp(-np.abs(r) / L)


def g_lat(r, L):
    """Dryden lateral correlation: separation across the component."""
    x = np.abs(r) / L
    return (1.0 - 0.5 * x) * np.exp(-x)


def corr_expected(sep, axis, L):
    """Correlation of the component along unit vector `axis` at separation vector `sep`
    (isotropic form with the component's own L): g + (f - g) (r_c / r)^2."""
    r = float(np.linalg.norm(sep))
    if r == 0:
        return 1.0
    c = float(sep @ axis) / r
    return g_lat(r, L) + (f_long(r, L) - g_lat(r, L)) * c * c


def psd_hz(f, sigma, L, V, longitudinal):
    """8785C one-sided PSD per Hz of a body crossing the frozen field at V (ft/s):
    2 pi Phi(2 pi f / V) / V with Phi_u = sigma^2 (2L/pi)/(1 + (L W)^2) and
    Phi_v,w = sigma^2 (L/pi)(1 + 3 (L W)^2)/(1 + (L W)^2)^2."""
    W = 2 * math.pi * np.asarray(f) / V
    x2 = (L * W) ** 2
    if longitudinal:
        phi = sigma**2 * (2 * L / math.pi) / (1 + x2)
    else:
        phi = sigma**2 * (L / math.pi) * (1 + 3 * x2) / (1 + x2) ** 2
    return 2 * math.pi * phi / V


def bands(f, measured, expected, n=10):
    """Ratios of band means (measured / expected) in n log bands over BAND_HZ."""
    edges = np.geomspace(*BAND_HZ, n + 1)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        k = (f >= a) & (f < b)
        out.append(float(measured[k].mean() / expected[k].mean()) if k.any() else float("nan"))
    return edges, np.array(out)


# ------------------------------------------------ the case

def case(duration, quick):
    sets = ["output.figures=false", f"atmosphere.wind.from_deg={WIND_FROM_DEG:g}", f"mission.end_time_s={duration:g}"]
    m = Mission.from_yaml(example("hover_turbulence.yaml"), sets)
    setup = m.prepare()
    return m, setup


def turbulence_axes(from_rad):
    c, s = math.cos(from_rad), math.sin(from_rad)
    return np.array([[-c, -s, 0.0], [s, -c, 0.0], [0.0, 0.0, 1.0]])  # u_g, v_g, w_g (NED)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seeds", type=int, default=None)
    ap.add_argument("--duration", type=float, default=None)
    args = ap.parse_args(argv)
    seeds = args.seeds or (1 if args.quick else 8)
    duration = args.duration or (120.0 if args.quick else 900.0)
    out = out_dir(args.out, args.quick, DOCS, "turbulence-field-")
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()

    m, setup = case(duration, args.quick)
    prov = setup.air
    names = signals.AIR_POINTS
    i1, i2, iL = names.index("mr_1"), names.index("mr_2"), names.index("load")
    t = np.arange(setup.n_steps + 1) * setup.dt
    keep = t >= SETTLE_S
    pts = prov._points(t)
    axes = turbulence_axes(prov.spec.wind_from_rad)
    heli = prov.field.groups[0]
    loadg = prov.field.groups[2]
    par_h, par_l = heli["parameters"], loadg["parameters"]
    sep = pts[keep, i2] - pts[keep, i1]
    sep = sep.mean(axis=0)
    r_sep = float(np.linalg.norm(sep))
    across = abs(float(sep @ axes[1])) / r_sep
    fs = 1.0 / setup.dt
    nper = 2**11 if args.quick else 2**13

    def speed(group_index):
        G = prov.field._groups[group_index]
        ref = pts[:, list(G.spec.reference)].mean(axis=1)
        dv = np.gradient(G.drift, t, axis=0)
        return float(np.linalg.norm(np.gradient(ref, t, axis=0) - dv, axis=1)[keep].mean())

    V_h, V_l = speed(0), speed(2)

    corr = {"field": [], "line": []}
    psd_h, psd_l, psd_line = [], [], []
    curve_across, curve_along = [], []
    fspec = prov.field.spec
    for s in range(seeds):
        ft = dfield.FormationTurbulence(t, prov._points, air.field_groups(), dataclasses.replace(fspec, seed=s + 1),
                                        prov.spec)
        comps = ft.at(t, pts)[keep] @ axes.T  # (N, 12, 3): u_g, v_g, w_g
        corr["field"].append([np.corrcoef(comps[:, i1, c], comps[:, i2, c])[0, 1] for c in range(3)])
        f, P1 = welch(comps[:, i1, :], fs=fs, nperseg=nper, axis=0)
        psd_h.append(P1)
        psd_l.append(welch(comps[:, iL, :], fs=fs, nperseg=nper, axis=0)[1])
        # the same realisation against separation: its field along the rotor 1's path
        G = ft._groups[0]
        xi = ft.field_positions(t[keep], pts[keep])[0][:, G.spec.points.index(i1)]  # (N, 3)
        sub = xi[::8]
        for direction, store in ((axes[1], curve_across), (axes[0], curve_along)):
            P = sub[:, None, :] + SEPARATIONS_FT[None, :, None] * direction
            fld_d = dfield.DrydenField(G.parameters[:3], G.parameters[3:], prov.spec.wind_from_rad, s + 1,
                                       G.spec.key, fspec.lines, G.field.ds)
            fld_d.cover(P)
            c = fld_d.components(P)
            store.append([[np.corrcoef(c[:, 0, k], c[:, j, k])[0, 1] for k in range(3)]
                          for j in range(SEPARATIONS_FT.size)])
        # the earlier model: one 1-D record (model dryden_line), same seed
        m_line = m.with_overrides({"atmosphere.turbulence.model": "dryden_line", "atmosphere.turbulence.seed": s + 1})
        prov_line = air.Provider(dataclasses.replace(setup, mission=m_line))
        a = np.hstack([prov_line(t[k:k + 4000]) for k in range(0, t.size, 4000)])
        turb_line = (a[signals.AIR.slice("plant")] - a[signals.AIR.slice("controller")]).T.reshape(t.size, -1, 3)
        cl = turb_line[keep] @ axes.T
        corr["line"].append([np.corrcoef(cl[:, i1, c], cl[:, i2, c])[0, 1] for c in range(3)])
        psd_line.append(welch(cl[:, i1, :], fs=fs, nperseg=nper, axis=0)[1])
        print(f"seed {s + 1}: correlation u, v, w {np.round(corr['field'][-1], 3)} (line model "
              f"{np.round(corr['line'][-1], 3)})", file=sys.stderr)

    corr = {k: np.array(v) for k, v in corr.items()}
    expected = [corr_expected(sep, axes[c], par_h[3 + c]) for c in range(3)]
    P_h, P_l, P_line = (np.mean(x, axis=0) for x in (psd_h, psd_l, psd_line))
    spec_h = np.stack([psd_hz(f, par_h[c], par_h[3 + c], V_h, c == 0) for c in range(3)], axis=1)
    spec_l = np.stack([psd_hz(f, par_l[c], par_l[3 + c], V_l, c == 0) for c in range(3)], axis=1)
    edges, r_h = zip(*[bands(f, P_h[:, c], spec_h[:, c]) for c in range(3)])
    _, r_l = zip(*[bands(f, P_l[:, c], spec_l[:, c]) for c in range(3)])
    _, r_line = zip(*[bands(f, P_line[:, c], spec_h[:, c]) for c in range(3)])
    ca, cg = np.mean(curve_across, axis=0), np.mean(curve_along, axis=0)
    ref_across = np.array([[corr_expected(d * axes[1], axes[k], par_h[3 + k]) for k in range(3)] for d in SEPARATIONS_FT])
    ref_along = np.array([[corr_expected(d * axes[0], axes[k], par_h[3 + k]) for k in range(3)] for d in SEPARATIONS_FT])

    res = {
        "case": f"examples/hover_turbulence.yaml, wind from {WIND_FROM_DEG:g} deg, {duration:g} s, {seeds} seeds, "
                f"{SETTLE_S:g} s left out",
        "quick": args.quick,
        "separation_ft": r_sep, "separation_across_fraction": across,
        "heli_group": {"height_ft": heli["height_ft"], "parameters": list(par_h), "speed_fps": V_h,
                       "ds_ft": heli["ds_ft"]},
        "load_group": {"height_ft": loadg["height_ft"], "parameters": list(par_l), "speed_fps": V_l},
        "rotor_correlation": {"components": "u_g, v_g, w_g", "field_mean": corr["field"].mean(0).tolist(),
                              "field_seeds_min": corr["field"].min(0).tolist(),
                              "field_seeds_max": corr["field"].max(0).tolist(),
                              "dryden": expected, "line_model_mean": corr["line"].mean(0).tolist()},
        "rotor_psd_band_ratio": {"band_edges_hz": edges[0].tolist(), "field": [x.tolist() for x in r_h],
                                 "line_model": [x.tolist() for x in r_line]},
        "load_psd_band_ratio": {"field": [x.tolist() for x in r_l]},
        "curve_across": {"separation_ft": SEPARATIONS_FT.tolist(), "field": ca.tolist(), "dryden": ref_across.tolist()},
        "curve_along": {"separation_ft": SEPARATIONS_FT.tolist(), "field": cg.tolist(), "dryden": ref_along.tolist()},
        "field_memory_MB": prov.field.nbytes / 1e6,
        "seconds": time.perf_counter() - t_start,
    }
    (out / "field.json").write_text(json.dumps(res, indent=1))
    figure(out / "field.png", res, f, P_h, spec_h, P_line, P_l, spec_l)

    comp = ("u_g", "v_g", "w_g")
    print(f"case: {res['case']}")
    print(f"rotors {r_sep:.1f} ft apart ({across:.3f} of it across the wind), rotor group at "
          f"{heli['height_ft']:.0f} ft: sigma {par_h[0]:.2f}/{par_h[1]:.2f}/{par_h[2]:.2f} ft/s, "
          f"L {par_h[3]:.0f}/{par_h[4]:.0f}/{par_h[5]:.0f} ft, through the air at {V_h:.1f} ft/s; load at "
          f"{loadg['height_ft']:.0f} ft: L {par_l[3]:.0f}/{par_l[4]:.0f}/{par_l[5]:.0f} ft at {V_l:.1f} ft/s")
    print("| component | field: correlation mr_1-mr_2 (mean; seeds min-max) | Dryden | 1-D record (dryden_line) |")
    print("|---|---|---|---|")
    for c in range(3):
        print(f"| {comp[c]} | {corr['field'][:, c].mean():.3f} ({corr['field'][:, c].min():.3f}-"
              f"{corr['field'][:, c].max():.3f}) | {expected[c]:.3f} | {corr['line'][:, c].mean():.3f} |")
    print(f"| component | rotor PSD / 8785C, bands {BAND_HZ[0]:g}-{BAND_HZ[1]:g} Hz: min-max | 1-D record | "
          "load PSD / 8785C |")
    print("|---|---|---|---|")
    for c in range(3):
        print(f"| {comp[c]} | {np.nanmin(r_h[c]):.2f}-{np.nanmax(r_h[c]):.2f} | {np.nanmin(r_line[c]):.2f}-"
              f"{np.nanmax(r_line[c]):.2f} | {np.nanmin(r_l[c]):.2f}-{np.nanmax(r_l[c]):.2f} |")
    dev = np.abs(ca - ref_across).max(), np.abs(cg - ref_along).max()
    print(f"correlation vs separation 0-{SEPARATIONS_FT[-1]:.0f} ft: largest difference from Dryden "
          f"{dev[0]:.3f} across the wind, {dev[1]:.3f} along it")
    print(f"field records {res['field_memory_MB']:.1f} MB ({duration:g}-s mission); {res['seconds']:.0f} s; wrote "
          f"{out / 'field.png'}")
    return 0


def figure(path, res, f, P_h, spec_h, P_line, P_l, spec_l):
    comp = ("u_g (along the wind)", "v_g (lateral)", "w_g (vertical)")
    fig, axs = plt.subplots(2, 3, figsize=(14, 8.5))
    d = np.array(res["curve_across"]["separation_ft"])
    for k in range(3):
        ax = axs[0, k]
        ax.plot(d, np.array(res["curve_across"]["dryden"])[:, k], "k-", lw=1.5, label="Dryden, across the wind")
        ax.plot(d, np.array(res["curve_across"]["field"])[:, k], "C0o", label="field, across")
        ax.plot(d, np.array(res["curve_along"]["dryden"])[:, k], "k--", lw=1, label="Dryden, along the wind")
        ax.plot(d, np.array(res["curve_along"]["field"])[:, k], "C1s", ms=4, label="field, along")
        r = res["separation_ft"]
        ax.plot([r], [res["rotor_correlation"]["field_mean"][k]], "C3*", ms=12, label="mr_1-mr_2 (flown air)")
        ax.plot([r], [res["rotor_correlation"]["line_model_mean"][k]], "C7x", ms=10, mew=2,
                label="mr_1-mr_2, 1-D record")
        ax.set_ylim(-0.1, 1.05)
        ax.set_xlabel("separation (ft)")
        ax.set_title(f"correlation of {comp[k]}")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.set_ylabel("correlation coefficient")
            ax.legend(fontsize=7.5, loc="lower left")
        ax = axs[1, k]
        band = (f > 0.01) & (f < 10)
        ax.loglog(f[band], spec_h[band, k], "k-", lw=1.5, label=f"8785C at the rotor, {res['heli_group']['speed_fps']:.1f} ft/s")
        ax.loglog(f[band], P_h[band, k], "C0-", lw=0.8, label="field at main rotor 1")
        ax.loglog(f[band], P_line[band, k], "C7-", lw=0.8, label="1-D record at main rotor 1")
        ax.loglog(f[band], spec_l[band, k], "k:", lw=1.2, label=f"8785C at the load, {res['load_group']['speed_fps']:.1f} ft/s")
        ax.loglog(f[band], P_l[band, k], "C2-", lw=0.6, alpha=0.8, label="field at the load")
        for x in BAND_HZ:
            ax.axvline(x, color="0.6", lw=0.6, ls="--")
        ax.set_xlabel("frequency (Hz)")
        ax.set_title(f"PSD of {comp[k]}")
        ax.grid(alpha=0.3, which="both")
        if k == 0:
            ax.set_ylabel("one-sided PSD ((ft/s)^2/Hz)")
            ax.legend(fontsize=7.5, loc="lower left")
    fig.suptitle(f"Dryden turbulence as a field: {res['case']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
