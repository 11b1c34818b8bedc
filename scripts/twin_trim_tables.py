"""Tables of docs/twinlift_trim.md: the paper's Table 2 side by side, the sensitivity of the
trim to the helicopter weight and to h, and the paper's settle method against the
rootfinder.

Trims: twinlift.flight.trim.trim (Eq. 59, two UH-60As of 16,400 lb, parameters of
twinlift/data/parameters.yaml, sea level); the paper's Table 2 from twinlift/data/references.yaml.
The settle method (twinlift.flight.settle.settle) flies the closed loop from the h = 0 trim with the
hold-loop gains of twinlift.flight.settle.settle_control_vector for up to 1500 s. Prints only;
writes no files.

    .venv/bin/python scripts/twin_trim_tables.py [--no-settle]     (a few seconds)
    .venv/bin/python scripts/twin_trim_tables.py --quick

--quick trims the Table 2 cases and three of the seven sensitivity cases, and lets the closed
loop settle for 120 s instead of up to 1500 s (not long enough to come to rest: the
difference it prints is not the converged one).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from twinlift.model import params  # noqa: E402
from twinlift.model.structure import Structure  # noqa: E402
from twinlift.analysis import references  # noqa: E402
from twinlift.flight import settle, trim  # noqa: E402

RHO = 0.0023769   # slug/ft^3, sea level (the mission files' system.air_density_slug_ft3)
G = 32.174        # ft/s^2 (parameters.yaml g)
SETTLE_S, QUICK_SETTLE_S = 1500.0, 120.0   # simulated seconds of the settle method at most
KEYS = ("phi", "theta", "theta0", "B1s", "A1s", "theta0TR")
PAPER = {h: [row[f"{k}_deg"] for k in KEYS] for h, row in references.table2().items()}
TOL = (0.5, 0.5, 1.0, 1.0, 1.0, 2.0)


def row(t):
    h = t.helicopter(0)
    return [h[f"{k}_deg"] for k in KEYS]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--no-settle", action="store_true", help="skip the settle method")
    ap.add_argument("--quick", action="store_true",
                    help="three sensitivity cases; settle for 120 s instead of up to 1500 s")
    args = ap.parse_args(argv)
    plant = Structure()  # the paper's
    P = params.defaults()
    print("## Table 2 side by side (deg; both helicopters trim alike)\n")
    print("| h (ft) | | " + " | ".join(["phi", "theta", "theta0", "B1s", "A1s", "theta0TR"]) + " |")
    print("|---|---|" + "---|" * 6)
    trims = {}
    for h in (0.0, 3.6):
        t = trim.trim(plant, dict(P, h1=h, h2=h), RHO)
        trims[h] = t
        r = row(t)
        print(f"| {h:g} | twinlift | " + " | ".join(f"{v:.2f}" for v in r) + " |")
        print(f"| {h:g} | paper | " + " | ".join(f"{v:.2f}" for v in PAPER[h]) + " |")
        print(f"| {h:g} | difference | " + " | ".join(
            f"{v - p:+.2f}{'' if abs(v - p) <= tol else ' (!)'}" for v, p, tol in zip(r, PAPER[h], TOL)) + " |")
    print(f"\ntolerances: {dict(zip(KEYS, TOL))}; tensions {np.round(trims[3.6].T, 1).tolist()} lb; "
          f"residual {trims[3.6].residual:.1e}\n")

    print("## Sensitivity (h = 3.6 ft unless stated; deg)\n")
    print("| case | " + " | ".join(KEYS) + " | T1 (lb) |")
    print("|---|" + "---|" * 7)
    cases = [("nominal (16,400 lb each)", {})]
    for W in (14760, 18040):
        cases.append((f"helicopter weight {W:,} lb ({(W / 16400 - 1) * 100:+.0f} %)",
                      {"m1": W / G, "m2": W / G}))
    for h in (0.0, 1.8, 5.4):
        cases.append((f"h = {h:g} ft", {"h1": h, "h2": h}))
    cases.append(("load 10 % heavier", {"m4": P["m4"] * 1.1}))
    if args.quick:
        cases = cases[:2] + cases[-1:]
    for name, over in cases:
        t = trim.trim(plant, dict(P, **over), RHO)
        print(f"| {name} | " + " | ".join(f"{v:.2f}" for v in row(t)) + f" | {t.T[0]:.0f} |")

    if not args.no_settle:
        t0 = time.perf_counter()
        r = settle.settle(plant, P, RHO, trims[0.0], settle.settle_control_vector(),
                        duration=QUICK_SETTLE_S if args.quick else SETTLE_S)
        ref = trims[3.6]
        diff = np.degrees(np.r_[r.attitudes - ref.attitudes, r.u - ref.u])
        print("\n## The paper's method (settle from the h = 0 trim) against the rootfinder, h = 3.6 ft\n")
        print("| | phi1 | theta1 | phi2 | theta2 | theta0_1 | A1s_1 | B1s_1 | theta0TR_1 |")
        print("|---|" + "---|" * 8)
        vals = lambda a, u: np.degrees(np.r_[a, u[:4]])  # noqa: E731
        print("| settled | " + " | ".join(f"{v:.4f}" for v in vals(r.attitudes, r.u)) + " |")
        print("| rootfinder | " + " | ".join(f"{v:.4f}" for v in vals(ref.attitudes, ref.u)) + " |")
        print(f"\nlargest difference over the 12 unknowns: {np.abs(diff).max():.5f} deg after "
              f"{r.time_s:.0f} s of simulated time ({time.perf_counter() - t0:.1f} s wall)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
