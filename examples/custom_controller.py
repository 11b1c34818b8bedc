"""Fly a custom control law through twinlift's front door, from Python and from a mission file.

    python examples/custom_controller.py [--out DIR] [--quick]

The law is examples/custom_law.py (build(c): the named signals in, the eight blade angles
out; docs/controllers.md). It is compiled into the fused step with the plant once and cached
by its source's hash; its numbers are inputs, so the second flight (other gains) compiles
nothing. The third flies examples/custom_controller.yaml, which names the same law
(mission.controller: {kind: custom, law: custom_law.py:build}). Prints a table of the three
flights and the paper's and writes each run's files under DIR.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import twinlift as tl
from twinlift.control.interface import Controller

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import custom_law  # noqa: E402  (examples/custom_law.py, beside this file)


def figures(run) -> dict:
    """The load's final distance from its target (ft), the peak swing change (ft), the peak tension difference (lb)."""
    s = run.series
    xbar, ybar = (s["x1"] + s["x2"]) / 2, (s["y1"] + s["y2"]) / 2
    miss = np.hypot(xbar - s["yc_xbar"], ybar - s["yc_ybar"]).iloc[-1]
    swing = np.hypot(s["x4"] - xbar, s["y4"] - ybar)
    return {"complete": run.complete, "final position error (ft)": float(miss),
            "final height error (ft)": float(abs(s["z4"] - s["yc_z4"]).iloc[-1]),
            "peak swing change (ft)": float((swing - swing.iloc[0]).abs().max()),
            "peak T1 - T2 difference (lb)": float((s["T1"] - s["T2"]).abs().max())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/custom_controller", help="folder for the runs' files")
    ap.add_argument("--quick", action="store_true", help="20 s (the lift and the start of the move)")
    args = ap.parse_args(argv)
    quick = ({"mission.end_time_s": 20, "mission.segments[1].duration_s": 14, "mission.segments[1].target_ft": 100}
             if args.quick else {})
    mission = tl.Mission.from_yaml(HERE / "custom_controller.yaml", quick)
    law = Controller(custom_law.build, name="custom_law")
    runs = {"paper's law": mission.with_controller("paper").run(),
            "custom (Python)": mission.run(controller=law),
            "custom, other gains": mission.run(controller=law.with_parameters(xbar_wn_rad_s=0.2)),
            "custom (mission file)": mission.run()}
    out = Path(args.out)
    for name, run in runs.items():
        run.save(out / name.replace(" ", "_").replace(",", "").replace("(", "").replace(")", "").replace("'", ""),
                 figures=False, overwrite=True)
    rows = {name: figures(run) for name, run in runs.items()}
    keys = list(next(iter(rows.values())))
    print("| flight | " + " | ".join(keys) + " |\n|---|" + "---|" * len(keys))
    for name, f in rows.items():
        print(f"| {name} | " + " | ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in f.values()) + " |")
    print(f"wrote {out}/")
    return rows


if __name__ == "__main__":
    main()
