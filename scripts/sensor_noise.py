"""The hover's error growth with sensor noise (issue 28): the paper's law and kind lqr fly a
hover of the paper's mission with mission.sensors' noise scaled from 0 to 4 times a base
level (0.1 ft, 0.1 ft/s, 0.05 deg, 0.1 deg/s), three seeds each; the load's RMS distance
from its trim position and the peak |T1 - T2| against the scale.

    python scripts/sensor_noise.py [--out DIR] [--quick]

Writes DIR/sensor_noise.png and DIR/sensor_noise.json (default docs/figures/); --quick: two
scales, one seed, 5 s, into a temporary folder.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import twinlift as tl
import twinlift.examples
from script_out import DOCS, out_dir

BASE = {"position_ft": 0.1, "velocity_fps": 0.1, "attitude_deg": 0.05, "rate_dps": 0.1}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    out = out_dir(args.out, args.quick, DOCS / "figures", "sensor_noise-")
    scales, seeds, end = ((0.0, 2.0), (1,), 5) if args.quick else ((0.0, 0.5, 1.0, 2.0, 4.0), (1, 2, 3), 30)
    hover = tl.Mission.from_yaml(twinlift.examples.path("paper_mission"),
                                 [f"mission.end_time_s={end}", "mission.segments=[]", "output.figures=false"])
    rows = []
    for kind in ("paper", "lqr"):
        for k in scales:
            for seed in seeds:
                m = hover.with_overrides({"mission.controller.kind": kind, "mission.sensors": {
                    "seed": seed, "noise": {n: k * v for n, v in BASE.items()}}})
                run = m.run()
                s = run.series
                d = np.hypot(s["x4"] - s["x4"].iloc[0], s["y4"] - s["y4"].iloc[0])
                rows.append({"kind": kind, "scale": k, "seed": seed, "complete": run.complete,
                             "load_rms_ft": float(np.sqrt(np.mean(d ** 2 + (s["z4"] - s["z4"].iloc[0]) ** 2))),
                             "peak_dT_lb": float((s["T1"] - s["T2"]).abs().max())})
                print(rows[-1], flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "sensor_noise.json").write_text(json.dumps({"base": BASE, "end_time_s": end, "rows": rows}, indent=1))
    from matplotlib.figure import Figure
    fig = Figure(figsize=(9, 3.6), layout="constrained")
    axs = fig.subplots(1, 2)
    for kind in ("paper", "lqr"):
        r = [x for x in rows if x["kind"] == kind]
        for ax, key in zip(axs, ("load_rms_ft", "peak_dT_lb")):
            mean = [np.mean([x[key] for x in r if x["scale"] == k]) for k in scales]
            ax.plot(scales, mean, "o-", label="paper's law" if kind == "paper" else "lqr")
    axs[0].set_ylabel("load's RMS distance from trim (ft)")
    axs[1].set_ylabel("peak |T1 - T2| (lb)")
    for ax in axs:
        ax.set_xlabel("noise / (0.1 ft, 0.1 ft/s, 0.05 deg, 0.1 deg/s)")
        ax.grid(alpha=0.3)
    axs[0].legend()
    fig.savefig(out / "sensor_noise.png", dpi=110)
    print(f"wrote {out / 'sensor_noise.png'}")


if __name__ == "__main__":
    main()
