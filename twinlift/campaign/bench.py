"""Campaign throughput: samples per minute on the embedded cluster against the ideal.

The ideal is what the machine's cores give if every core flies samples back to back with
no overhead at all: cores / (the time of one sample flown alone in this process, the way a
user would loop over samples: ``Mission.from_yaml(path, {"m4": ...}).run()``: a new mission,
its trim, prepare, the flight and its scorecard, warm compile cache). The campaign's rate
is measured from the first submission to the last result (the cluster's start-up and
warm-up are reported apart: they are paid once per campaign, not per sample). The samples
vary the load mass (1 % standard deviation), so each one trims anew: the worst case for the
workers' caches.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path


def _line(label, value, note=""):
    print(f"  {label:62s} {value:>14s} {note}")


def benchmark_throughput(mission_path, samples: int = 16, line=None, workers=(1, 2)) -> dict:
    """Measure samples per minute of `mission_path` with 1 and 2 embedded workers.

    Parameters
    ----------
    mission_path : path of the mission file (the paper's mission: 112 s of flight)
    samples : samples flown per measurement
    line : callable line(label, value_text, note) that prints one figure
    workers : the worker counts to measure

    Returns
    -------
    dict with single_sample_s, single_flight_s, cores, ideal_per_min, and per worker count
    {samples_per_min, execution_s, pct_of_ideal, cluster_start_s, warm_up_s, complete};
    speedup (the largest count against the smallest) and pct_of_ideal (the largest count
    against cores / single_sample_s).
    """
    from ..flight.mission import Mission
    from . import Campaign
    from .execution import default_workers
    line = line or _line
    mission_path = Path(mission_path).resolve()
    base = Mission.from_yaml(mission_path)
    m4 = float(base.parameters["m4"])
    # compile cache (-O1, not the tiered -O0) and trim functions warm, as the workers will be
    base.run(setup=base.prepare(tiered=False))
    singles, flights = [], []
    for k in range(3):
        t = time.perf_counter()
        r = Mission.from_yaml(mission_path, {"m4": m4 * (1 + 0.002 * (k + 1))}).run()
        singles.append(time.perf_counter() - t)
        flights.append(r.flight.wall_seconds)
    t1, tf = min(singles), min(flights)
    cores = default_workers()
    ideal = cores * 60.0 / t1
    out = {"mission": str(mission_path), "samples": samples, "single_sample_s": t1, "single_flight_s": tf,
           "cores": cores, "ideal_per_min": ideal, "workers": {}}
    line("one sample alone, this process: Mission(...).run(), new m4", f"{t1:.3f} s",
         f"(flight alone {tf:.3f} s; trim, prepare, scorecard the rest)")
    line(f"ideal on {cores} cores: cores / that time", f"{ideal:.0f} /min")
    for w in workers:
        spec = {"mission": str(mission_path), "samples": samples, "seed": 1,
                "vary": [{"name": "m4", "distribution": "normal", "mean": m4, "std_pct": 1.0}]}
        with tempfile.TemporaryDirectory(prefix="twinlift-bench-") as d:
            t_all = time.perf_counter()
            res = Campaign.from_dict(spec, source="<benchmark>").run(Path(d) / "out", workers=w, progress=False,
                                                                     figures=False)
            wall = time.perf_counter() - t_all
        ex = res.timing["execution_s"]
        rate = samples * 60.0 / ex
        ideal_w = min(w, cores) * 60.0 / t1
        # per-sample overhead: what a worker spends per sample beyond the sample flown alone
        # in this process (t1): scheduling, sending the job and the row, the journal
        overhead = ex * min(w, cores) / samples - t1
        out["workers"][w] = {"samples_per_min": rate, "execution_s": ex, "pct_of_ideal": 100.0 * rate / ideal_w,
                             "wall_s": wall, "per_sample_overhead_s": overhead,
                             "cluster_start_s": res.timing.get("cluster_start_s"),
                             "compile_here_s": res.timing.get("compile_here_s"),
                             "warm_up_s": res.timing.get("warm_up_s"), "complete": res.stats["complete"]}
        line(f"embedded cluster, {w} worker{'s' if w > 1 else ''}: {samples} samples", f"{rate:.0f} /min",
             f"{100.0 * rate / ideal_w:.0f} % of the ideal on {min(w, cores)} core{'s' if min(w, cores) > 1 else ''}; "
             f"{res.stats['complete']}/{samples} complete")
        line("  start-up + warm-up of that cluster (once per campaign)",
             f"{res.timing.get('cluster_start_s', 0) + res.timing.get('warm_up_s', 0):.1f} s")
        line("  the whole campaign as the user waits for it (start included)", f"{wall:.1f} s",
             f"per-sample overhead {overhead * 1000:+.0f} ms against a sample flown alone")
    lo, hi = min(workers), max(workers)
    if lo != hi:
        sp = out["workers"][hi]["samples_per_min"] / out["workers"][lo]["samples_per_min"]
        out["speedup"] = sp
        line(f"{hi} workers against {lo}", f"{sp:.2f} x", "(samples per minute)")
        spw = out["workers"][lo]["wall_s"] / out["workers"][hi]["wall_s"]
        out["speedup_wall"] = spw
        line(f"{hi} workers against {lo}, cluster start included", f"{spw:.2f} x", "(target >= 1.8 x on 2 cores)")
    pct = 100.0 * out["workers"][hi]["samples_per_min"] / ideal
    out["pct_of_ideal"] = pct
    line(f"{hi} workers against the ideal on {cores} cores", f"{pct:.0f} %", "(target >= 80 %)")
    return out
