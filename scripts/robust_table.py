"""The robust controller's must-show cases (issue 28) beside the paper's law.

Each case is an example mission with overrides (CASES); each is flown with
mission.controller.kind paper and robust. ``--write`` rewrites the block
``<!-- figures:robust -->`` of docs/controllers.md and docs/figures/robust.json (the
numbers behind it); ``--check`` recomputes into memory and exits 1 naming the block if it
differs (`make check-docs`). ``--only NAME`` flies one case and prints it.

    python scripts/robust_table.py --write
    python scripts/robust_table.py --check
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from twinlift import Mission  # noqa: E402
from twinlift.examples import path as example  # noqa: E402
from twinlift.io.results import finite  # noqa: E402

DOC = ROOT / "docs" / "controllers.md"
NUMBERS = ROOT / "docs" / "figures" / "robust.json"
M4 = 734.59          # slug, the paper's load (Table 1)
INTO = "trim.formation_heading_deg=into_wind"


def _turb(intensity, seed):
    return f"atmosphere.turbulence={{model: dryden, intensity: {intensity}, seed: {seed}}}"


#: name -> (label, example mission, overrides, what must hold)
CASES = {
    **{f"cw15_moderate_s{s}": (f"15-kt crosswind, moderate turbulence, seed {s}", "paper_mission_crosswind.yaml",
                               [INTO, _turb("moderate", s)], "complete") for s in (1, 2, 3)},
    "cw25_moderate": ("25-kt crosswind, moderate turbulence", "paper_mission_crosswind.yaml",
                      [INTO, "atmosphere.wind.speed_kt=25", _turb("moderate", 1)], "complete"),
    "load_plus15": ("plant's load 15 % heavier than the controller's model", "paper_mission.yaml",
                    [f"m4={M4 * 1.15:.4f}", f"mission.controller_model_parameters={{m4: {M4}}}"], "complete"),
    "dynamic_cw15_light": ("dynamic rotor, 15-kt crosswind, light turbulence", "paper_mission_dynamic_rotor.yaml",
                           ["atmosphere.wind={speed_kt: 15, from_deg: 90, shear: none}", INTO, _turb("light", 1)],
                           "complete"),
    "table4_light": ("Table 4 model set, light turbulence", "paper_mission_table4_model.yaml",
                     [_turb("light", 1)], "complete"),
    "headwind20_hold": ("steady 20-kt headwind, 30-s hold", "paper_mission_hold.yaml",
                        ["atmosphere.wind={speed_kt: 20, from_deg: 0, shear: none}"], "within 2 ft"),
}
KINDS = ("paper", "robust")


def fly(name, kind):
    label, f, sets, _ = CASES[name]
    m = Mission.from_yaml(example(f), ["output.figures=false", f"mission.controller.kind={kind}", *sets])
    t0 = time.perf_counter()
    r = m.run()
    met = r.summary["metrics"]
    out = {"complete": bool(r.complete), "final_error_ft": met.get("final_position_error_ft"),
           "T1_minus_T2_peak_lb": met.get("T1_minus_T2_peak_lb"),
           "heading_change_peak_deg": max(met.get("heading_change_peak_deg_1") or 0, met.get("heading_change_peak_deg_2") or 0),
           "seconds": time.perf_counter() - t0}
    if not r.complete:
        st = r.summary["stopped"]
        out["stop"] = {"time_s": st["time_s"], "kind": st["kind"], "cause": st["cause"]}
    return out


def _g(v, digits=1):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:,.0f}" if abs(v) >= 1000 else f"{v:.{digits}f}"


def _ends(r):
    return "complete" if r["complete"] else f"stopped at {r['stop']['time_s']:.1f} s ({r['stop']['kind']})"


def block(results) -> str:
    """The markdown table of the cases, paper beside robust."""
    rows = ["| case (example mission + overrides) | must | paper: ends | final error | robust: ends | final error "
            "| peak abs(T1 - T2) paper / robust | holds |", "|---|---|---|---|---|---|---|---|"]
    for name, (label, f, _, must) in CASES.items():
        p, q = results[name]["paper"], results[name]["robust"]
        ok = q["complete"] and (must != "within 2 ft" or (q["final_error_ft"] or 1e9) < 2.0)
        rows.append(f"| {label} (`{f}`) | {'fly to the end' if must == 'complete' else 'load within 2 ft at the end'} "
                    f"| {_ends(p)} | {_g(p['final_error_ft'])} ft | {_ends(q)} | {_g(q['final_error_ft'])} ft "
                    f"| {_g(p['T1_minus_T2_peak_lb'], 0)} / {_g(q['T1_minus_T2_peak_lb'], 0)} lb | {'yes' if ok else 'NO'} |")
    return "\n".join(rows) + "\n"


def flown():
    out = {}
    for n in CASES:
        out[n] = {}
        for k in KINDS:
            print(f"flying {n} with kind {k} ...", file=sys.stderr, flush=True)
            r = fly(n, k)
            r.pop("seconds")
            out[n][k] = r
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true", help="rewrite the block of docs/controllers.md and the JSON")
    g.add_argument("--check", action="store_true", help="exit 1 if the block differs from the code's figures")
    g.add_argument("--only", nargs="+", help="fly these cases and print them")
    ap.add_argument("--kinds", nargs="*", default=list(KINDS))
    a = ap.parse_args(argv)
    if a.only:
        for n in a.only:
            for k in a.kinds:
                print(n, k, json.dumps(finite(fly(n, k))), flush=True)
        return 0
    import re
    res = flown()
    text = DOC.read_text()
    pat = re.compile(r"(<!-- figures:robust -->\n)(.*?)(<!-- /figures:robust -->)", re.S)
    if not pat.search(text):
        print(f"{DOC.relative_to(ROOT)}: no block <!-- figures:robust --> ... <!-- /figures:robust -->", file=sys.stderr)
        return 1
    new = pat.sub(lambda m: m.group(1) + block(res) + m.group(3), text)
    if a.write:
        DOC.write_text(new)
        NUMBERS.parent.mkdir(parents=True, exist_ok=True)
        NUMBERS.write_text(json.dumps(finite(res), indent=1, sort_keys=True, allow_nan=False) + "\n")
        print(f"wrote {DOC.relative_to(ROOT)} and {NUMBERS.relative_to(ROOT)}")
        return 0
    if new != text:
        print(f"{DOC.relative_to(ROOT)}: figures differ from the code's in block robust "
              "(run python scripts/robust_table.py --write, or make docs-figures)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
