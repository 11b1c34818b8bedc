"""The load-swing damping sweep behind mission.swing_damping's default (docs/controller.md).

For each (along, across) gain pair (1/s) it flies a 25-ft lift and a 100-ft move in 40 s
along x, then along y (blended heading policy), holds for 74 s, and prints the half-life
of the load's horizontal swing relative to the helicopters after the move (s; from an
exponential fitted to the swing's peaks), and the peak |T1 - T2| (lb).

    python scripts/swing_damping.py                 # the default grid
    python scripts/swing_damping.py 0.5,0.5 0,0.5   # chosen pairs (along,across)
"""

from __future__ import annotations

import sys


from twinlift import Mission
from twinlift.examples import path as example
from twinlift.scorecard import half_life

GRID = ["0,0", "0.5,0.5", "0,0.5", "0.5,0", "0.8,0.8", "1.0,1.0"]


def fly(along, across, channel, duration=40.0, distance=100.0):
    sw = "{enabled: false}" if along == across == 0 else \
        f"{{enabled: true, along_per_s: {along}, across_per_s: {across}}}"
    m = Mission.from_yaml(example("paper_mission.yaml"), [
        "mission.end_time_s=120", "output.figures=false", "mission.heading={policy: blended}",
        f"mission.segments=[{{channel: height, start_s: 0, duration_s: 6, target_ft: 25}}, "
        f"{{channel: {channel}, start_s: 6, duration_s: {duration}, target_ft: {distance}}}]",
        f"mission.swing_damping={sw}"])
    r = m.run()
    s = r.series
    t = s["t"].to_numpy()
    out = []
    for c in "xy":
        e = (s[f"{c}4"] - (s[f"{c}1"] + s[f"{c}2"]) / 2).to_numpy()
        out.append(half_life(t, e - e[-1], 6 + duration))
    return out, float((s["T1"] - s["T2"]).abs().max()), r.complete


def main(argv):
    print("along across  move  half-life x (s)  half-life y (s)  |T1-T2| peak (lb)  complete")
    for pair in argv or GRID:
        along, across = map(float, pair.split(","))
        for ch in ("xbar", "ybar"):
            (hx, hy), dT, ok = fly(along, across, ch)
            print(f"{along:5.2f} {across:6.2f}  {ch}  {hx:15.1f}  {hy:15.1f}  {dT:17.0f}  {ok}")


if __name__ == "__main__":
    main(sys.argv[1:])
