"""The load-swing damping sweep behind mission.swing_damping's defaults (docs/controller.md).

Each case is along,across[,offset]: the rate gains along and across the bar (1/s) and the
stiffness of the load's offset, K_P of outputs 7 and 8 of Eq. 50 (1/s^2; Table 3's 0.25
if left out). "0,0" (or "0,0,0.25") is the paper's controller, damping off. For each case
it flies a 25-ft lift and a 100-ft move in 40 s along x, then along y (blended heading
policy), holds for 74 s, and prints the half-life of the load's horizontal swing relative
to the helicopters after the move (s; from an exponential fitted to the swing's peaks;
the time to halve where fewer than three peaks exceed 0.05 ft;
nan: no swing above 0.05 ft), how far the load passes the 100-ft target
(ft) and the peak |T1 - T2| (lb).

    python scripts/swing_damping.py                     # the grid of docs/controller.md
    python scripts/swing_damping.py 0.5,0.5 0,0.5,0.5   # chosen cases
    python scripts/swing_damping.py --linear 0.5,1.0    # the outer loop's roots instead

--linear prints, for each case, the oscillatory roots below 1.5 rad/s of the closed loop
linearized at the hover trim (twinlift.linear, loop "outer"; 1/s) with their half-lives,
and the largest real part of all roots (> 0: unstable; the neutral translations give 0).
"""

from __future__ import annotations

import math
import sys

from twinlift import Mission
from twinlift.examples import path as example
from twinlift.analysis.scorecard import half_life

TABLE3_OFFSET_K_P = 0.25
GRID = ["0,0", "0.5,0.5", "0,0.5", "0.5,0", "0.8,0.8", "0,0,0.5", "0.5,0.5,0.5"]


def parse(case: str) -> tuple[float, float, float]:
    v = [float(x) for x in case.split(",")]
    return v[0], v[1], v[2] if len(v) > 2 else TABLE3_OFFSET_K_P


def overrides(along, across, offset) -> dict:
    if along == across == 0 and offset == TABLE3_OFFSET_K_P:
        return {"mission.swing_damping": {"enabled": False}}
    return {"mission.swing_damping": {"enabled": True, "along_per_s": along, "across_per_s": across,
                                      "offset_K_P_per_s2": offset}}


def fly(along, across, offset, channel, duration=40.0, distance=100.0):
    m = Mission.from_yaml(example("paper_mission.yaml"), [
        "mission.end_time_s=120", "output.figures=false", "mission.heading={policy: blended}",
        f"mission.segments=[{{channel: height, start_s: 0, duration_s: 6, target_ft: 25}}, "
        f"{{channel: {channel}, start_s: 6, duration_s: {duration}, target_ft: {distance}}}]"]
    ).with_overrides(overrides(along, across, offset))
    r = m.run()
    s = r.series
    t = s["t"].to_numpy()
    out = []
    for c in "xy":
        e = (s[f"{c}4"] - (s[f"{c}1"] + s[f"{c}2"]) / 2).to_numpy()
        out.append(half_life(t, e - e[-1], 6 + duration))
    past = float(s["x4" if channel == "xbar" else "y4"].max() - distance)
    return out, past, float((s["T1"] - s["T2"]).abs().max()), r.complete


def linear_roots(along, across, offset):
    from twinlift import linear
    m = Mission.from_yaml(example("paper_mission.yaml")).with_overrides(overrides(along, across, offset))
    e = linear.linearize(m, loop="outer").eigenvalues()
    slow = sorted((x for x in e if 0.05 < x.imag < 1.5), key=lambda x: x.real, reverse=True)
    text = "  ".join(f"{x.real:+.4f}{x.imag:+.3f}i ({math.log(2) / -x.real:.0f} s)" if x.real < 0 else
                     f"{x.real:+.4f}{x.imag:+.3f}i (unstable)" for x in slow)
    return text, float(e.real.max())


def main(argv):
    if argv and argv[0] == "--linear":
        print("along across offset  max Re (1/s)  slow oscillatory roots (half-life)")
        for case in argv[1:] or GRID:
            along, across, offset = parse(case)
            text, worst = linear_roots(along, across, offset)
            print(f"{along:5.2f} {across:6.2f} {offset:6.2f}  {worst:+12.4f}  {text}")
        return
    print("along across offset  move  half-life x (s)  half-life y (s)  past target (ft)  |T1-T2| peak (lb)  complete")
    for case in argv or GRID:
        along, across, offset = parse(case)
        for ch in ("xbar", "ybar"):
            (hx, hy), past, dT, ok = fly(along, across, offset, ch)
            print(f"{along:5.2f} {across:6.2f} {offset:6.2f}  {ch}  {hx:15.1f}  {hy:15.1f}  {past:16.2f}  {dT:17.0f}  {ok}")


if __name__ == "__main__":
    main(sys.argv[1:])
