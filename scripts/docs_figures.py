"""The figures quoted in README.md and docs/, made by the code (issue 18).

The documents carry generated blocks between two markers:

    <!-- figures:NAME -->
    ... (written by this script; do not edit by hand)
    <!-- /figures:NAME -->

``--write`` flies the missions, trims the system and rewrites every block (and
docs/figures.json, the numbers behind them, and docs/figures/weather/disturbed.png);
``--check`` does the same into memory and
exits 1, naming the file and block, if any block differs from what the code gives now
(`make check-docs`, run by CI). Numbers are printed at the precision the text quotes, so
rounding noise between machines does not show.

    python scripts/docs_figures.py --write
    python scripts/docs_figures.py --check
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from twinlift import Mission, signals  # noqa: E402
from twinlift.analysis import references, scorecard  # noqa: E402
from twinlift.io.results import finite  # noqa: E402
from twinlift.examples import path as example  # noqa: E402

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: blocks another script makes and checks (make check-docs runs it): name -> script
ELSEWHERE = {"robust": "scripts/robust_table.py"}
BLOCK = re.compile(r"(<!-- figures:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /figures:(?P=name) -->)", re.S)


def _g(v, unit="", digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if abs(v) >= 1000:
        text = f"{v:,.0f}"
    else:
        text = f"{v:.{digits}g}"
    return f"{text} {unit}".strip()


def _runs():
    """name -> Run of the missions the documents quote (figures off, nothing written)."""
    off = ["output.figures=false"]
    plan = {
        "paper": ("paper_mission.yaml", []),
        "paper_hold": ("paper_mission_hold.yaml", []),
        "lateral_turns": ("lateral_turns.yaml", []),
        "lateral_fast": ("lateral_turns.yaml", ["mission.segments[1].duration_s=45"]),
        "route_square": ("route_square.yaml", []),
        "route_square_undamped": ("route_square.yaml", ["mission.swing_damping.enabled=false"]),
        "hover_turn": ("hover_turn.yaml", []),
        "heavy_load": ("heavy_load.yaml", []),
        "mass_minus30": ("paper_mission.yaml", ["m4=514.21", "mission.controller_model_parameters={m4: 734.59}",
                                                "mission.heading={policy: blended}"]),
        "mass_plus30": ("paper_mission.yaml", ["m4=954.97", "mission.controller_model_parameters={m4: 734.59}",
                                               "mission.heading={policy: blended}"]),
        "crosswind": ("paper_mission_crosswind.yaml", []),
        "turbulence": ("hover_turbulence.yaml", []),
        "gust": ("hover_gust.yaml", []),
    }
    out = {}
    for name, (f, sets) in plan.items():
        print(f"flying {name} ...", file=sys.stderr)
        out[name] = Mission.from_yaml(example(f), [*off, *sets]).run()
    return out


def scorecard_block(runs) -> tuple[str, dict]:
    card = runs["paper"].summary
    hold = runs["paper_hold"].summary
    rows = ["| the paper's claim | twinlift (112 s) | limit (why) | |", "|---|---|---|---|"]
    for k, v in card["paper_claims"].items():
        if v["status"] == scorecard.NOT_APPLICABLE:
            continue
        rows.append(f"| {k} | {_g(v['value'], v['unit'])} | {v['limit']} ({v['reason']}) | {v['status']} |")
    v = hold["paper_claims"]["lateral_deviation_vanishes"]
    rows.append(f"| lateral_deviation_vanishes, with a 30-s hold (paper_mission_hold.yaml) | "
                f"{_g(v['value'], v['unit'])} | {v['limit']} | {v['status']} |")
    rows += ["", "| the project's own check | twinlift (112 s) | limit (why) | |", "|---|---|---|---|"]
    for k, v in card["checks"].items():
        rows.append(f"| {k} | {_g(v['value'], v['unit'])} | {v['limit']} ({v['reason']}) | {v['status']} |")
    rows += ["", f"112 s: {scorecard.verdict(card)}. With the hold (142 s): {scorecard.verdict(hold)}."]
    nums = {k: v["value"] for k, v in card["paper_claims"].items()}
    nums.update({f"check.{k}": v["value"] for k, v in card["checks"].items()})
    return "\n".join(rows) + "\n", nums


def trim_block() -> tuple[str, dict]:
    """Table 2: the paper's trims at h = 0 and 3.6 ft beside twinlift's (helicopter 1)."""
    t2 = references.table2()
    keys = ("phi", "theta", "theta0", "B1s", "A1s", "theta0TR")
    rows = ["| h (ft) | | phi | theta | theta0 | B1s | A1s | theta0TR (deg) | T1, T3 (lb) |",
            "|---|---|---|---|---|---|---|---|---|"]
    nums = {}
    for h in sorted(t2):
        tr = Mission.from_yaml(example("paper_mission.yaml"), [f"h1={h}", f"h2={h}", "output.figures=false"]).trim()
        d = tr.helicopter(0)
        vals = {k: float(d[f"{k}_deg"]) for k in keys}
        nums[f"h{h:g}"] = {**vals, "T_lb": [float(v) for v in tr.T]}
        paper = t2[h]
        rows.append(f"| {h:g} | twinlift | " + " | ".join(f"{vals[k]:.2f}" for k in keys)
                    + f" | {tr.T[0]:,.1f}, {tr.T[2]:,.1f} |")
        rows.append(f"| {h:g} | paper | " + " | ".join(f"{paper[k + '_deg']:g}" for k in keys) + " | |")
    return "\n".join(rows) + "\n", nums


def wind_trim_block() -> tuple[str, dict]:
    """The trim in steady air (issue 12): still air, the 15-kt crosswind of
    examples/paper_mission_crosswind.yaml, a 20-kt headwind and 20 kt of forward flight in
    still air (the Galilean pair): tilt, controls, tensions, where the load hangs."""
    cases = {
        "still air (Eq. 59)": ("paper_mission.yaml", []),
        "15-kt crosswind (from +y), hover": ("paper_mission_crosswind.yaml", []),
        "20-kt headwind (from +x), hover": ("paper_mission.yaml", ["atmosphere.wind={speed_kt: 20, from_deg: 0}"]),
        "20 kt forward (+x), still air": ("paper_mission.yaml", ["trim.airspeed_kt=20"]),
    }
    rows = ["| trim | phi1, theta1 (deg) | tilt 1 (deg) | theta0_1, theta0TR_1 (deg) | T1, T3 (lb) "
            "| load's horizontal shift, against the helicopters' mid-point, from still air (ft) | residual |",
            "|---|---|---|---|---|---|---|"]
    nums = {}
    ref = None
    for name, (f, sets) in cases.items():
        tr = Mission.from_yaml(example(f), ["output.figures=false", *sets]).trim()
        d = tr.helicopter(0)
        g = tr.geometry()
        r = {n: tr.x[signals.body_position(n)] for n in (1, 2, 4)}
        off = r[4][:2] - 0.5 * (r[1][:2] + r[2][:2])
        ref = off if ref is None else ref
        off = off - ref
        nums[name] = {"phi_deg": float(d["phi_deg"]), "theta_deg": float(d["theta_deg"]),
                      "tilt_deg": g["helicopter_tilt_deg"][0], "theta0_deg": float(d["theta0_deg"]),
                      "theta0TR_deg": float(d["theta0TR_deg"]), "T_lb": [float(v) for v in tr.T],
                      "load_offset_xy_ft": [float(v) for v in off], "residual": float(tr.residual)}
        rows.append(f"| {name} | {d['phi_deg']:.2f}, {d['theta_deg']:.2f} | {g['helicopter_tilt_deg'][0]:.2f} "
                    f"| {d['theta0_deg']:.2f}, {d['theta0TR_deg']:.2f} | {tr.T[0]:,.0f}, {tr.T[2]:,.0f} "
                    f"| {'-' if name.startswith('still') else f'x {off[0]:+.2f}, y {off[1]:+.2f}'} | {'< 1e-8' if tr.residual < 1e-8 else f'{tr.residual:.1e}'} |")
    return "\n".join(rows) + "\n", nums


def beyond_block(runs) -> tuple[str, dict]:
    """The missions beyond the paper's: how each ends, and the figures of issue 13."""
    what = {
        "paper_hold": "the paper's mission + 30-s hold",
        "lateral_turns": "lateral 1000 ft in 80 s, turning into the path",
        "lateral_fast": "the same in 45 s",
        "route_square": "1000-ft square route at 15 kt, swing damping on",
        "route_square_undamped": "the same, swing damping off",
        "hover_turn": "hover turn of the formation, 90 deg in 40 s",
        "heavy_load": "paper's mission, m4 = 900 slug",
        "mass_minus30": "plant's load 30 % lighter than the controller's",
        "mass_plus30": "plant's load 30 % heavier than the controller's",
        "crosswind": "paper's mission in a 15-kt crosswind",
        "turbulence": "hover, 10-kt wind, moderate Dryden turbulence",
        "gust": "hover, 15-ft/s 1-cosine side gust",
    }
    rows = ["| mission | ends | final error | peak abs(T1 - T2) | peak sideslip > 15 kt | peak heading change "
            "| peak power (heli 1) | swing half-life x / y |", "|---|---|---|---|---|---|---|---|"]
    nums = {}
    for name, label in what.items():
        r = runs[name]
        m = r.summary["metrics"]
        if r.complete:
            ends = "complete"
        else:
            st = r.summary["stopped"]
            ends = f"stopped at {st['time_s']:.1f} s ({st['kind']})"
        nums[name] = {"complete": r.complete, **{k: m.get(k) for k in (
            "final_position_error_ft", "T1_minus_T2_peak_lb", "sideslip_peak_deg_1", "heading_change_peak_deg_1",
            "power_peak_hp_1", "swing_half_life_s_x", "swing_half_life_s_y")}}
        rows.append(f"| {label} | {ends} | {_g(m.get('final_position_error_ft'), 'ft', 2)} | "
                    f"{_g(m.get('T1_minus_T2_peak_lb'), 'lb')} | {_g(m.get('sideslip_peak_deg_1'), 'deg', 2)} | "
                    f"{_g(m.get('heading_change_peak_deg_1'), 'deg', 2)} | {_g(m.get('power_peak_hp_1'), 'hp')} | "
                    f"{_g(m.get('swing_half_life_s_x'), '', 2)} / {_g(m.get('swing_half_life_s_y'), 's', 2)} |")
        if not r.complete:
            nums[name]["stop"] = r.summary["stopped"]["cause"]
    return "\n".join(rows) + "\n", nums


def stops_block(runs) -> tuple[str, dict]:
    """The stop messages of the missions that stop, verbatim."""
    lines, nums = [], {}
    for name in ("heavy_load", "mass_plus30", "turbulence", "gust", "crosswind"):
        r = runs[name]
        if not r.complete:
            lines.append(f"- `{name}`: {r.summary['stopped']['cause']} (t = {r.summary['stopped']['time_s']:.2f} s)")
            nums[name] = r.summary["stopped"]["cause"]
    return ("\n".join(lines) + "\n") if lines else "- (every mission completes)\n", nums


#: the disturbed examples of docs/atmosphere.md section 10: (run, label)
WEATHER = (("paper", "still air: the paper's mission"), ("crosswind", "the paper's mission in a 15-kt crosswind"),
           ("turbulence", "hover, 10-kt wind, moderate Dryden turbulence"),
           ("gust", "hover, 15-ft/s 1-cosine side gust"))
WEATHER_FIGURE = ROOT / "docs" / "figures" / "weather" / "disturbed.png"


def weather_block(runs) -> tuple[str, dict]:
    """What the wind and turbulence do to the scorecard's disturbed-flight entries."""
    keys = (("rms_error_xbar_ft", "ft"), ("rms_error_ybar_ft", "ft"), ("rms_error_z4_ft", "ft"),
            ("load_swing_rms_ft", "ft"), ("load_swing_peak_ft", "ft"), ("T1_minus_T2_peak_lb", "lb"),
            ("wind_peak_fps", "ft/s"), ("final_position_error_ft", "ft"))
    rows = ["| mission | ends | RMS error xbar, ybar, z4 | load swing RMS / peak | peak abs(T1 - T2) | "
            "peak wind at a body | final error |", "|---|---|---|---|---|---|---|"]
    nums = {}
    for name, label in WEATHER:
        r = runs[name]
        m = r.summary["metrics"]
        nums[name] = {"complete": r.complete, **{k: m.get(k) for k, _ in keys}}
        ends = "complete" if r.complete else f"stopped at {r.summary['stopped']['time_s']:.1f} s"
        rows.append(f"| {label} | {ends} | {_g(m.get('rms_error_xbar_ft'), '', 2)}, "
                    f"{_g(m.get('rms_error_ybar_ft'), '', 2)}, {_g(m.get('rms_error_z4_ft'), 'ft', 2)} | "
                    f"{_g(m.get('load_swing_rms_ft'), '', 2)} / {_g(m.get('load_swing_peak_ft'), 'ft', 2)} | "
                    f"{_g(m.get('T1_minus_T2_peak_lb'), 'lb')} | {_g(m.get('wind_peak_fps'), 'ft/s', 2)} | "
                    f"{_g(m.get('final_position_error_ft'), 'ft', 2)} |")
    return "\n".join(rows) + "\n", nums


def weather_figure(runs, path: Path) -> None:
    """docs/figures/weather/disturbed.png: for each disturbed example (a column), the load's
    deviation from its command (ft; height up), the cable tensions (lb) and the air velocity
    at the load (ft/s, inertial axes; z down)."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from twinlift.io.plots import envelope
    cols = [(n, lab) for n, lab in WEATHER if n != "paper"]
    fig = Figure(figsize=(13, 8.5))
    axes = fig.subplots(3, len(cols), sharex="col")
    for j, (name, label) in enumerate(cols):
        d = runs[name].series
        t = d["t"].to_numpy()

        def ln(ax, y, lab, style="-"):
            ax.plot(*envelope(t, np.asarray(y, float)), style, lw=1.1, label=lab)
        x4c = d["x4"].iloc[0] + (d["xbar_c"] - d["xbar_c"].iloc[0])
        y4c = d["y4"].iloc[0] + (d["ybar_c"] - d["ybar_c"].iloc[0])
        ax = axes[0, j]
        ln(ax, d["x4"] - x4c, "x4 - command")
        ln(ax, d["y4"] - y4c, "y4 - command", "--")
        ln(ax, -(d["z4"] - d["z4_c"]), "height - command", ":")
        ax.set_title(label, fontsize=9)
        ax.set_ylabel("load deviation (ft)")
        ax = axes[1, j]
        for i, st in zip((1, 2, 3, 4), ("-", "--", "-.", ":")):
            ln(ax, d[f"T{i}"], f"T{i}", st)
        ax.set_ylabel("cable tension (lb)")
        ax = axes[2, j]
        for c, st in (("u", "-"), ("v", "--"), ("w", ":")):
            ln(ax, d[f"wind_{c}_4"], f"{c} (inertial{', down' if c == 'w' else ''})", st)
        ax.set_ylabel("air velocity at the load (ft/s)")
        ax.set_xlabel("time (s)")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="best")
    fig.subplots_adjust(left=0.06, right=0.99, bottom=0.06, top=0.96, wspace=0.28, hspace=0.12)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    print(f"wrote {path.relative_to(ROOT)}")


def series_groups_block() -> tuple[str, dict]:
    """docs/mission.md: the groups output.columns takes (twinlift.signals.SERIES_GROUPS)."""
    lines = ["| group | columns |", "|---|---|"]
    for g, cols in signals.SERIES_GROUPS.items():
        shown = " ".join(f"`{c}`" for c in cols) if len(cols) <= 16 else \
            " ".join(f"`{c}`" for c in cols[:6]) + f" ... `{cols[-1]}` ({len(cols)})"
        extra = {"drive": " (only with system.engines)", "measured": " (only with mission.sensors)",
                 "events": " (only with mission.events)", "ground": " (only with system.ground)"}.get(g, "")
        lines.append(f"| `{g}` | {shown}{extra} |")
    return "\n".join(lines) + "\n", {}


#: the benchmark's JSON output the documents quote (scripts/benchmark.py --json): copied
#: here from a run, with its date, machine and load, so that its figures are not typed by hand
BENCHMARK_JSON = ROOT / "docs" / "benchmark.json"


def benchmark_block(parts=("paper", "e2e", "cold", "campaign", "sample_map")) -> tuple[str, dict]:
    """README, docs/performance.md (every part), docs/campaigns.md (the campaign's): the
    figures of the last recorded benchmark run (BENCHMARK_JSON)."""
    if not BENCHMARK_JSON.is_file():
        return "(no benchmark recorded: run `python scripts/benchmark.py --json docs/benchmark.json`)\n", {}
    R = json.loads(BENCHMARK_JSON.read_text())
    m = R.get("machine", {})
    load = m.get("load_avg_start") or [float("nan")] * 3
    load_end = m.get("load_avg_end") or [float("nan")] * 3
    rows = [f"Recorded {R.get('date', '?')} on {m.get('cpus', '?')} CPUs (Python {m.get('python', '?')}, "
            f"CasADi {m.get('casadi', '?')}), best of {R.get('repeat', '?')}; load average (1, 5, 15 min) "
            f"{load[0]:.1f}, {load[1]:.1f}, {load[2]:.1f} at the start, {load_end[0]:.1f} at the end "
            "(a load above the 2 cores means other work shared them: read the ratios).", "",
            "| figure | value |", "|---|---|"]
    def part(name):  # the JSON's section, if this block shows it
        return (R.get(name) or {}) if name in parts else {}

    p = part("paper")
    if p.get("flight_fused_s"):
        rows.append(f"| the flight of the paper's mission ({p['end_time_s']:.0f} s), fused chunks | {p['flight_fused_s']:.3f} s "
                    f"({p['end_time_s'] / p['flight_fused_s']:.0f} x real time, {p['steps_per_s']:,.0f} steps/s); step by step "
                    f"{p['flight_steps_s']:.2f} s ({p['flight_steps_s'] / p['flight_fused_s']:.1f} x) |")
        rows.append(f"| trim + prepare + first flight, fresh process, warm cache | {p['first_flight_total_s']:.2f} s "
                    f"(of it trim + prepare {p['prepare_s']:.2f} s) |")
    e = part("e2e")
    for key, tag in (("no_figures", "--no-figures`"), ("figures", "`, with the 8 figures")):
        r = e.get(key)
        if not r:
            continue
        rows.append(f"| `twinlift-sim examples/paper_mission.yaml{' ' if tag.startswith('-') else ''}{tag}, warm | {r['wall_s']:.2f} s, "
                    f"{r['over_physics']:.1f} x its own trim + prepare + flight ({r['trim_prepare_flight_s']:.2f} s), "
                    f"peak {r['rss_mb']:.0f} MB |")
        if "against_wall_s" in r:
            rows.append(f"| the same on {Path(r['against']).name}'s checkout, interleaved | {r['against_wall_s']:.2f} s: "
                        f"this is {r['speedup']:.2f} x faster (median of pairs {r['speedup_median_pairs']:.2f}) |")
    k = part("cold")
    if k.get("wall_s"):
        rows.append(f"| `twinlift-sim examples/paper_mission.yaml`, cold (empty compile cache, tiered) | "
                    f"{k['wall_s']:.2f} s (trim + -O0 compile {k['prepare_s']:.2f} s, flight {k['tier0_flight_s']:.2f} s); "
                    f"the -O1 library ready {k['background_ready_s']:.1f} s after; {k['wall_s'] / k['warm_wall_s']:.1f} x "
                    f"the warm run ({k['warm_wall_s']:.2f} s); untiered {k['untiered_wall_s']:.1f} s |")
    c = part("campaign")
    if c.get("workers"):
        rows.append(f"| one sample alone (`Mission(...).run()`, new m4) | {c['single_sample_s']:.2f} s "
                    f"(flight {c['single_flight_s']:.2f} s) |")
        for w, r in sorted(c["workers"].items(), key=lambda kv: int(kv[0])):
            rows.append(f"| campaign of {c['samples']} samples, {w} worker{'s' if int(w) > 1 else ''} | "
                        f"{r['wall_s']:.1f} s in all ({r['cluster_start_s']:.1f} s cluster start, "
                        f"{r['warm_up_s']:.1f} s warm-up), {r['samples_per_min']:.0f} samples/min, "
                        f"per-sample overhead {1000 * r['per_sample_overhead_s']:+.0f} ms |")
        if "speedup_wall" in c:
            cl = c.get("load_avg") or [float("nan")]
            rows.append(f"| 2 workers against 1, cluster start included | {c['speedup_wall']:.2f} x "
                        f"(samples/min {c['speedup']:.2f} x; load average {cl[0]:.1f} after it) |")
    sm = part("sample_map")
    if sm.get("one_per_call_s"):
        rows.append(f"| {sm['samples']} samples flown one per compiled call, against all in one call per chunk "
                    f"(the chunk mapped over samples) | {sm['one_per_call_s']:.2f} s against {sm['map_serial_s']:.2f} s "
                    f"(map serial: {sm['one_per_call_s'] / sm['map_serial_s']:.2f} x) and {sm['map_thread2_s']:.2f} s "
                    f"(2 threads: {sm['one_per_call_s'] / sm['map_thread2_s']:.2f} x); same states |")
    return "\n".join(rows) + "\n", {}


def blocks(figures: bool = False) -> tuple[dict, dict]:
    runs = _runs()
    out, nums = {}, {}
    for name, fn in (("scorecard", lambda: scorecard_block(runs)), ("trim", trim_block),
                     ("wind_trim", wind_trim_block),
                     ("beyond", lambda: beyond_block(runs)), ("stops", lambda: stops_block(runs)),
                     ("weather", lambda: weather_block(runs)), ("series_groups", series_groups_block),
                     ("benchmark", benchmark_block),
                     ("benchmark_campaign", lambda: benchmark_block(("campaign",)))):
        out[name], nums[name] = fn()
    if figures:
        weather_figure(runs, WEATHER_FIGURE)
    return out, nums


def render(text: str, made: dict) -> tuple[str, list]:
    unknown = []

    def sub(m):
        name = m["name"]
        if name not in made:
            if name not in ELSEWHERE:
                unknown.append(name)
            return m.group(0)
        return m.group(1) + made[name] + m.group(4)
    return BLOCK.sub(sub, text), unknown


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true", help="rewrite the blocks and docs/figures.json")
    g.add_argument("--check", action="store_true", help="exit 1 if a block differs from the code's figures")
    a = ap.parse_args(argv)
    made, nums = blocks(figures=a.write)
    bad = []
    for f in DOCS:
        text = f.read_text()
        new, unknown = render(text, made)
        for u in unknown:
            bad.append(f"{f.relative_to(ROOT)}: block '{u}' is not made by scripts/docs_figures.py")
        if new != text:
            if a.write:
                f.write_text(new)
                print(f"wrote {f.relative_to(ROOT)}")
            else:
                names = [m["name"] for m in BLOCK.finditer(text) if m.group(0) not in new]
                bad.append(f"{f.relative_to(ROOT)}: figures differ from the code's in block(s) "
                           f"{', '.join(names)} (run make docs-figures)")
    fig = ROOT / "docs" / "figures.json"
    # strict JSON (NaN, inf -> null), like every JSON file twinlift writes
    fig_text = json.dumps(finite(nums), indent=1, sort_keys=True,
                          allow_nan=False) + "\n"
    if a.write:
        fig.write_text(fig_text)
    for line in bad:
        print(line, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
