"""Speed of twinlift where users feel it (docs/performance.md): figures, not a test.

    python scripts/benchmark.py [--quick] [--repeat N] [--only SECTION ...] [--json FILE]

(`make benchmark` runs it; `make benchmark QUICK=1` the quick mode CI runs.) Sections:
  paper    the paper's mission (112 s), warm compile cache: import, trim + prepare and the
           first flight in fresh processes; the flight on the fast path (fused chunks)
           and step by step, in one process
  e2e      `twinlift-sim examples/paper_mission.yaml` end to end, warm, and its peak memory
  cold     the same with an empty compile cache: the tiered compile (fly on -O0, -O1 built
           in the background), where the time goes, when the -O1 library is ready, a second
           run in that cache; and the cold run with TWINLIFT_TIERED=0
  numbers  every number is a run-time input: a run with a never-used load coefficient, a
           never-used wind and a new turbulence seed (fresh processes, no compile), against
           a warm run; and the flight with the data folded into the compiled code as
           constants against the flight with them as inputs (the cost of inputs: best
           against best, and the median of interleaved pairs' ratios)
  recipe   the compile flags: -O1 (the default) against -O3, compile time and flight
  campaign samples per minute of the paper's mission on the embedded Dask cluster, 1 and 2
           workers, against the ideal (cores / single-flight time)
  plants   the dynamic rotor and the Table 4 set against the paper's plant, interleaved
  turbulence  examples/hover_turbulence.yaml with the turbulence field (model dryden), the
           1-D record (dryden_line) and none (the mean wind alone): building the air, reading
           it, the flights interleaved; and (not --quick) the field of a 3,000-s hover and of
           a 3,000-s flight at 60 kt: memory, grid, time to build and to read
  controllers  the laws of issue 28 (twinlift.control.interface) against the paper's, per
           step: the paper's law written as a custom law, examples/custom_law.py, kind lqr;
           and the paper's law as a Python function (kind python) against it compiled, at
           20 Hz and 80 Hz (every step)
  optimize the optimizer (twinlift-optimize, docs/optimize.md): the closed loop's exact
           Jacobians per point, stage 1 (minimum time on the trim's linear model, IPOPT) and,
           in full mode, the whole of examples/optimize_move.yaml once (stage 2 flies the
           closed loop up to 30 times), its wall time split by stage; quick: stage 1 on 10
           intervals instead of 40, no stage 2
--quick flies 10 s instead of 112 s, repeats twice, and skips cold, recipe and campaign.

Methodology: the machine is shared and noisy, so every figure is the best of N runs
(--repeat, default 5), comparisons are ratios measured in one run, interleaved where two
variants are compared. Fresh-process figures come from subprocesses (--worker); peak
memory from os.wait4 of the subprocess.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MISSION = ROOT / "examples" / "paper_mission.yaml"
BIN = Path(sys.executable).parent


def run_measured(cmd, env=None, cwd=ROOT, timeout=3600):
    """(seconds, peak RSS MB, stdout, stderr) of a child process."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, cwd=cwd, env={**os.environ, **(env or {})}, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    out, err = "", ""
    _, status, usage = os.wait4(p.pid, 0)
    dt = time.perf_counter() - t0
    out, err = p.stdout.read(), p.stderr.read()
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}): {err[-2000:]}")
    return dt, usage.ru_maxrss / 1024, out, err


def worker(mode, *args, env=None):
    _, rss, out, _ = run_measured([sys.executable, __file__, "--worker", mode, *map(str, args)], env=env)
    d = json.loads(out.strip().splitlines()[-1])
    d["rss_mb"] = rss
    return d


def best(values):
    return min(values)


def line(label, value, note=""):
    print(f"  {label:62s} {value:>14s} {note}")


def s(v):
    return f"{v:.3f} s" if v < 10 else f"{v:.1f} s"


# --------------------------------------------------------------------------- workers

def shortened(end_time) -> list:
    """--set items of the paper's mission flown for end_time s (the lift alone when short)."""
    if float(end_time) >= 112:
        return [f"mission.end_time_s={end_time}"]
    return [f"mission.end_time_s={end_time}",
            "mission.segments=[{channel: height, start_s: 0, duration_s: 6, target_ft: 25}]"]


def worker_prepare(end_time, sets_json):
    t0 = time.perf_counter()
    import twinlift as tl
    t_import = time.perf_counter() - t0
    m = tl.Mission.from_yaml(MISSION, [*shortened(end_time), *json.loads(sets_json)])
    t1 = time.perf_counter()
    setup = m.prepare()
    t2 = time.perf_counter()
    run = m.run(setup=setup)
    t3 = time.perf_counter()
    from twinlift import compiled
    return {"import_s": t_import, "prepare_s": t2 - t1, "flight_s": run.flight.wall_seconds,
            "first_flight_total_s": t3 - t1, "trim_s": setup.trim_seconds,
            "hits": len(compiled.LOG.hits), "misses": len(compiled.LOG.misses)}


# --------------------------------------------------------------------------- sections

def section_paper(args, R):
    end = 10 if args.quick else 112
    print(f"\n1. The paper's mission, trim + {end} s flown, warm compile cache")
    worker("prepare", end, "[]")  # warm the cache
    runs = [worker("prepare", end, "[]") for _ in range(args.repeat)]
    imp = best(r["import_s"] for r in runs)
    prep = best(r["prepare_s"] for r in runs)
    first = best(r["first_flight_total_s"] for r in runs)
    line("import twinlift (fresh process)", s(imp))
    line("trim + prepare (load the compiled step), fresh process", s(prep))
    line(f"trim + prepare + first flight of {end} s, fresh process", s(first), f"{end / first:.0f}x real time")
    line("the same with the import", s(first + imp))
    import twinlift as tl
    m = tl.Mission.from_yaml(MISSION, shortened(end))
    setup = m.prepare()
    from twinlift.flight import fly
    fused = best(fly.fly(setup).wall_seconds for _ in range(args.repeat * 2))
    steps = best(fly.fly(setup, path="steps").wall_seconds for _ in range(max(1, args.repeat // 2)))
    n = setup.n_steps
    line("flight, fast path (fused chunks of 400 steps)", s(fused), f"{end / fused:.0f}x real time, "
         f"{n / fused:,.0f} steps/s")
    line("flight, step by step (one compiled call per step)", s(steps), f"{steps / fused:.1f} x the fast path")
    R["paper"] = {"end_time_s": end, "import_s": imp, "prepare_s": prep, "first_flight_total_s": first,
                  "flight_fused_s": fused, "flight_steps_s": steps, "steps_per_s": n / fused}


def _sim_run(sim, sets, figures: bool):
    """(wall s, peak MB, flight s and total s of the run's own summary) of one warm twinlift-sim."""
    with tempfile.TemporaryDirectory() as d:
        cmd = [str(sim), str(MISSION), "--out", d, "--overwrite", "--quiet", *sets]
        dt, mem, _, _ = run_measured(cmd + ([] if figures else ["--no-figures"]))
        wall = json.loads((Path(d) / "summary.json").read_text()).get("wall_time_s", {})
    return dt, mem, wall


def section_e2e(args, R):
    """Warm twinlift-sim end to end, with and without figures, over its own trim + flight;
    with --against DIR the same runs of DIR's checkout (DIR/.venv/bin/twinlift-sim),
    interleaved with these, so that the before/after ratio comes from one run."""
    print("\n2. twinlift-sim end to end, warm")
    sets = [a for item in shortened(10) for a in ("--set", item)] if args.quick else []
    sims = {"this": BIN / "twinlift-sim"}
    if args.against:
        sims["against"] = Path(args.against).resolve() / ".venv" / "bin" / "twinlift-sim"
    out = {}
    for figures in (False, True):
        for sim in sims.values():  # warm each one's compile cache and .pyc files
            _sim_run(sim, sets, figures)
        times = {k: [] for k in sims}
        rss = {k: [] for k in sims}
        flown = []
        for _ in range(args.repeat):
            for k, sim in sims.items():   # interleaved: the same load for both
                dt, mem, wall = _sim_run(sim, sets, figures)
                times[k].append(dt)
                rss[k].append(mem)
                if k == "this":
                    flown.append(wall.get("flight", float("nan")) + wall.get("trim_and_setup", 0.0))
        tag = "with the 8 figures" if figures else "--no-figures"
        b = best(times["this"])
        phys = min(flown)
        line(f"twinlift-sim examples/paper_mission.yaml {tag}", s(b),
             f"peak memory {min(rss['this']):.0f} MB; {b / phys:.1f} x its own trim + prepare + flight ({s(phys)})")
        rec = {"wall_s": b, "rss_mb": min(rss["this"]), "trim_prepare_flight_s": phys, "over_physics": b / phys}
        if "against" in sims:
            a = best(times["against"])
            pairs = [x / y for x, y in zip(times["against"], times["this"])]
            line(f"  the same on {args.against}", s(a),
                 f"{a / b:.2f} x this (best against best; median of pairs {statistics.median(pairs):.2f})")
            rec.update(against=str(args.against), against_wall_s=a, speedup=a / b,
                       speedup_median_pairs=statistics.median(pairs))
        out["figures" if figures else "no_figures"] = rec
    R["e2e"] = {**out["figures"], "no_figures": out["no_figures"], "figures": out["figures"],
                "load_avg": os.getloadavg()}


def _background_done(cache: str, limit_s: float = 180.0) -> float:
    """Seconds until the tiered compile's background build has installed its library in
    `cache` (two step libraries, no build folder left); inf past limit_s."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < limit_s:
        libs = list(Path(cache).glob("step_*.so"))
        if len(libs) >= 2 and not list(Path(cache).glob(".build-*")):
            return time.perf_counter() - t0
        time.sleep(0.2)
    return float("inf")


def section_cold(args, R):
    print("\n3. Cold start: an empty compile cache")
    cold, ready, warm, flat = [], [], [], []
    sim = [str(BIN / "twinlift-sim"), str(MISSION), "--overwrite", "--quiet"]
    for _ in range(max(1, args.repeat // 2)):
        with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
            tiered = {"TWINLIFT_CACHE": cache, "TWINLIFT_TIERED": "1"}
            cold.append(run_measured([*sim, "--out", out], env=tiered)[0])
            ready.append(_background_done(cache))
            warm.append(run_measured([*sim, "--out", out], env=tiered)[0])
        with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
            flat.append(run_measured([*sim, "--out", out], env={"TWINLIFT_CACHE": cache, "TWINLIFT_TIERED": "0"})[0])
    with tempfile.TemporaryDirectory() as cache:
        parts = worker("prepare", 112, "[]", env={"TWINLIFT_CACHE": cache, "TWINLIFT_TIERED": "1"})
        _background_done(cache)
    line("twinlift-sim examples/paper_mission.yaml, empty cache (tiered)", s(best(cold)),
         "flies on the -O0 build")
    line("  of it: trim + compile at -O0 (Mission.prepare); the -O0 flight", s(parts["prepare_s"]),
         f"flight {parts['flight_s']:.2f} s")
    line("  the -O1 library installed by the background build, after the run", s(best(ready)))
    line("the same run again, -O1 loaded from the cache", s(best(warm)))
    line("empty cache, TWINLIFT_TIERED=0 (compile -O1 before flying)", s(best(flat)))
    R["cold"] = {"wall_s": best(cold), "warm_wall_s": best(warm), "prepare_s": parts["prepare_s"],
                 "tier0_flight_s": parts["flight_s"], "background_ready_s": best(ready),
                 "untiered_wall_s": best(flat)}


def section_numbers(args, R):
    print("\n4. Every number a run-time input")
    end = 10 if args.quick else 112
    worker("prepare", end, "[]")
    variants = {"warm (the same mission again)": [],
                "a never-used load drag coefficient": ["system.aero.load.C_x={v}"],
                "a never-used wind (from 30 deg)": ["atmosphere.wind.speed_kt={w}", "atmosphere.wind.from_deg=30"],
                "a new turbulence seed": ["atmosphere.turbulence={{intensity: light, seed: {seed}}}"]}
    res = {k: [] for k in variants}
    for rep in range(args.repeat):
        for k, sets in variants.items():
            filled = [x.format(v=1.05 + 0.001 * rep + time.time() % 1e-3, w=5 + rep * 0.37, seed=1000 + rep)
                      for x in sets]
            r = worker("prepare", end, json.dumps(filled))
            assert r["misses"] == 0, f"{k}: compiled something"
            res[k].append(r["first_flight_total_s"])
    for k, v in res.items():
        line(f"trim + prepare + flight, fresh process: {k}", s(best(v)), "no compile")
    R["numbers"] = {k: best(v) for k, v in res.items()}
    # folded constants against inputs, interleaved in one process
    import casadi as ca
    import numpy as np

    import twinlift as tl
    from twinlift import compiled
    from twinlift.flight import fly, mission, simulate
    m = tl.Mission.from_yaml(MISSION, shortened(end))
    setup = m.prepare()
    parts = simulate.step_parts(setup.structure)
    consts = {n: getattr(setup, n)
              for n in ("plant_parameters", "controller_parameters", "plant_aero", "controller_aero")}

    def folded_parts():
        fns = []
        for f in parts.functions():
            ins = f.sx_in()
            args_ = [ca.DM(consts[n]) if n in consts else x for n, x in zip(f.name_in(), ins)]
            fns.append(ca.Function(f.name() + "_folded", ins, f.call(args_), f.name_in(), f.name_out()))
        return fns
    name = "benchmark_folded_step"
    folded = compiled.compile_cached(name, "folded:" + json.dumps([list(map(float, setup.plant_aero[:5]))]),
                                     lambda: compiled.Parts(folded_parts(), lambda p: _rename(parts.glue(p), name)))
    setup_f = mission.Setup(**{**setup.__dict__, "stepper": simulate.Stepper(setup.structure, step=folded)})
    # interleaved pairs, the order alternating: on a shared machine the two flights of a pair
    # meet about the same load, so the median of the pairs' ratios is the steadier figure
    t_in, t_f = [], []
    for k in range(args.repeat * 4):
        pair = [(t_in, setup), (t_f, setup_f)]
        for out, st in (pair if k % 2 == 0 else pair[::-1]):
            out.append(fly.fly(st).wall_seconds)
    ratios = [x / y for x, y in zip(t_in, t_f)]
    q1, median, q3 = statistics.quantiles(ratios, n=4)
    a, b = fly.fly(setup), fly.fly(setup_f)
    diff = float(np.abs(a.data - b.data).max())
    line("flight, the data as run-time inputs (the default)", s(best(t_in)))
    line("flight, the data folded into the compiled code as constants", s(best(t_f)),
         f"inputs cost {100 * (best(t_in) / best(t_f) - 1):+.1f} % (best against best); "
         f"largest difference {diff:.1e}")
    line(f"  the same, median of {len(ratios)} interleaved pairs' ratios", f"{100 * (median - 1):+.1f} %",
         f"(quartiles {100 * (q1 - 1):+.1f} to {100 * (q3 - 1):+.1f} %)")
    R["numbers"].update({"flight_inputs_s": best(t_in), "flight_folded_s": best(t_f),
                         "inputs_cost_pct": 100 * (best(t_in) / best(t_f) - 1),
                         "inputs_cost_median_pct": 100 * (median - 1)})


def _rename(f, name):
    import casadi as ca
    return ca.Function(name, f.mx_in(), f.call(f.mx_in()), f.name_in(), f.name_out())


def section_recipe(args, R):
    print("\n5. Compile recipe: -O1 (default) against -O0 and -O3, all -march=native -ffp-contract=off")
    out = {}
    for label, flags in (("-O0", "-O0 -march=native -ffp-contract=off"),
                         ("-O1", "-O1 -march=native -ffp-contract=off"),
                         ("-O3", "-O3 -march=native -ffp-contract=off")):
        with tempfile.TemporaryDirectory() as cache:
            env = {"TWINLIFT_CACHE": cache, "TWINLIFT_CFLAGS": flags}
            cold = worker("prepare", 112, "[]", env=env)
            warm = [worker("prepare", 112, "[]", env=env)["flight_s"] for _ in range(args.repeat)]
        out[label] = {"compile_s": cold["prepare_s"], "flight_s": best(warm)}
        line(f"{label}: trim + compile, then the flight of 112 s", s(cold["prepare_s"]), s(best(warm)))
    R["recipe"] = out


def section_campaign(args, R):
    print("\n6. Campaigns on the embedded Dask cluster (the paper's mission, 112 s)")
    try:
        from twinlift.campaign.bench import benchmark_throughput
    except ImportError:
        line("twinlift.campaign", "not available")
        return
    R["campaign"] = benchmark_throughput(MISSION, samples=8 if args.quick else args.samples, line=line)
    R["campaign"]["load_avg"] = os.getloadavg()


def plant_variants() -> dict:
    """--set items of the paper's mission for the plants of issue 17, from their example files:
    the dynamic rotor with its pitch-rate gain, and the Table 4 set of UH-60 options."""
    from twinlift import config
    dyn = config.load(ROOT / "examples" / "paper_mission_dynamic_rotor.yaml")
    t4 = config.load(ROOT / "examples" / "paper_mission_table4_model.yaml")
    return {"the paper's (quasi-steady rotor)": [],
            "dynamic rotor (paper_mission_dynamic_rotor.yaml)": [
                f"system.rotor_model={dyn.system.rotor_model}", f"mission.gains.K_D={list(dyn.mission.gains.K_D)}"],
            "the Table 4 set (paper_mission_table4_model.yaml)": [
                f"system.aero.uh60.{k}={v}" for k, v in t4.system.aero.uh60.items()]}


def section_plants(args, R):
    end = 10 if args.quick else 112
    print(f"\n7. The plants of issue 17: {end} s of the paper's mission, flights interleaved in one process")
    import twinlift as tl
    from twinlift.flight import fly
    setups = {k: tl.Mission.from_yaml(MISSION, [*shortened(end), *sets]).prepare()
              for k, sets in plant_variants().items()}
    times = {k: [] for k in setups}
    for _ in range(args.repeat):
        for k, setup in setups.items():
            times[k].append(fly.fly(setup).wall_seconds)
    base = best(times[next(iter(setups))])
    for k, v in times.items():
        line(f"flight, {k}", s(best(v)), f"{best(v) / base:.2f} x the paper's")
    R["plants"] = {k: best(v) for k, v in times.items()}


def turbulence_variants() -> dict:
    """--set items of examples/hover_turbulence.yaml: the field (its own model), the 1-D
    record, and no turbulence (the mean wind alone)."""
    return {"field (model dryden)": [], "1-D record (model dryden_line)": ["atmosphere.turbulence.model=dryden_line"],
            "no turbulence (mean wind only)": ["atmosphere.turbulence=null"]}


def section_turbulence(args, R):
    end = 10 if args.quick else 120
    ex = ROOT / "examples" / "hover_turbulence.yaml"
    print(f"\n8. Turbulence (issue 30): {ex.name}, {end} s; the air provider built and read, flights interleaved")
    import numpy as np

    import twinlift as tl
    from twinlift.air import points
    from twinlift.flight import fly as flying
    setups = {k: tl.Mission.from_yaml(ex, [f"mission.end_time_s={end}", "output.figures=false", *sets]).prepare()
              for k, sets in turbulence_variants().items()}
    build, read, fly = ({k: [] for k in setups} for _ in range(3))
    for _ in range(args.repeat):
        for k, setup in setups.items():
            t0 = time.perf_counter()
            prov = points.Provider(setup)
            t1 = time.perf_counter()
            t = np.arange(setup.n_steps + 1) * setup.dt
            for j in range(0, t.size, 400):
                prov(t[j:j + 400])
            t2 = time.perf_counter()
            build[k].append(t1 - t0)
            read[k].append(t2 - t1)
            fly[k].append(flying.fly(setup).wall_seconds)
    base = next(reversed(setups))
    out = {}
    for k, setup in setups.items():
        f = getattr(setup.air, "field", None)
        mem = f"; records {f.nbytes / 1e6:.1f} MB" if f is not None else ""
        line(f"air, {k}: build / read every chunk", f"{s(best(build[k]))} / {s(best(read[k]))}", mem.lstrip("; "))
        line(f"flight, {k}", s(best(fly[k])), f"{best(fly[k]) / best(fly[base]):.2f} x without turbulence; "
             f"build + flight {(best(build[k]) + best(fly[k])) / best(fly[base]):.2f} x")
        out[k] = {"build_s": best(build[k]), "read_s": best(read[k]), "flight_s": best(fly[k]),
                  "bytes": f.nbytes if f is not None else 0}
    R["turbulence"] = out
    if args.quick:
        return
    for label, sets in (("3,000-s hover (10-kt wind)", ["mission.end_time_s=3000"]),
                        ("3,000 s at 60 kt (10-kt headwind)", ["mission.end_time_s=3000", "trim.airspeed_kt=60"])):
        m = tl.Mission.from_yaml(ex, ["output.figures=false", *sets])
        t0 = time.perf_counter()
        setup = m.prepare()
        t1 = time.perf_counter()
        prov = setup.air
        t = np.arange(setup.n_steps + 1) * setup.dt
        for j in range(0, t.size, 400):
            prov(t[j:j + 400])
        t2 = time.perf_counter()
        f = prov.field
        grids = ", ".join(f"{g['name']} {g['ds_ft']:.2g} ft" for g in f.groups)
        line(f"{label}: field records", f"{f.nbytes / 1e6:.0f} MB", f"grid {grids}"
             + (f"; coarsened x{f.scale:g}" if f.scale != 1 else ""))
        line(f"{label}: prepare (trim + the field) / read every chunk", f"{s(t1 - t0)} / {s(t2 - t1)}",
             f"{setup.n_steps:,} steps")
        R["turbulence"][label] = {"bytes": f.nbytes, "prepare_s": t1 - t0, "read_s": t2 - t1, "scale": f.scale,
                                  "warnings": setup.warnings[-1:] if f.warnings else []}


def section_controllers(args, R):
    end = 10 if args.quick else 112
    print(f"\n9. Controllers (issue 28): {end} s of the paper's mission, flights interleaved in one process")
    import twinlift as tl
    from twinlift.control.interface import Controller
    from twinlift.flight import fly
    sys.path.insert(0, str(ROOT / "examples"))
    import custom_law
    sys.path.insert(0, str(ROOT / "tests"))
    import paper_law
    m = tl.Mission.from_yaml(MISSION, shortened(end))
    setups = {"the paper's (kind paper)": m.prepare(),
              "the paper's law written as a custom law (tests/paper_law.py)":
                  m.with_controller(Controller(paper_law.build)).prepare(),
              "custom (examples/custom_law.py)": m.with_controller(Controller(custom_law.build)).prepare(),
              "lqr": m.with_controller("lqr").prepare()}
    times = {k: [] for k in setups}
    for _ in range(args.repeat):
        for k, setup in setups.items():
            times[k].append(fly.fly(setup).wall_seconds)
    base = best(times[next(iter(setups))])
    n = setups[next(iter(setups))].n_steps
    for k, v in times.items():
        line(f"flight, {k}", s(best(v)), f"{best(v) / base:.2f} x the paper's, {1e6 * best(v) / n:.0f} us/step")
    R["controllers"] = {k: best(v) for k, v in times.items()}
    # kind python (twinlift.control.python_law) against the same law compiled, at the same rate
    from twinlift.control import PythonController
    import python_paper_law
    py = {}
    for hz in (20, 80):   # 20 Hz: the slowest rate at which the paper's law flies the 112 s (10 Hz: heading lost at 43.7 s)
        mh = m.with_overrides({"mission.controller.rate_hz": hz})
        py[f"the paper's law compiled (custom, tests/paper_law.py) at {hz} Hz"] = \
            mh.with_controller(Controller(paper_law.build)).prepare()
        py[f"the paper's law as a Python function (kind python, tests/python_paper_law.py) at {hz} Hz"] = \
            mh.with_controller(PythonController(python_paper_law.control)).prepare()
    ptimes = {k: [] for k in py}
    for _ in range(args.repeat):
        for k, setup in py.items():
            ptimes[k].append(fly.fly(setup).wall_seconds)
    keys = list(py)
    for i in range(0, len(keys), 2):
        c, p = best(ptimes[keys[i]]), best(ptimes[keys[i + 1]])
        line(f"flight, {keys[i]}", s(c), f"{c / base:.2f} x the paper's, {1e6 * c / n:.0f} us/step")
        line(f"flight, {keys[i + 1]}", s(p), f"{p / c:.2f} x compiled at that rate, {1e6 * p / n:.0f} us/step")
    R["controllers"].update({k: best(v) for k, v in ptimes.items()})


def section_optimize(args, R):
    print("\n10. The optimizer (examples/optimize_move.yaml; docs/optimize.md)")
    import numpy as np

    from twinlift.flight.mission import Mission
    from twinlift import signals
    from twinlift.optimal import optimize, solve
    from twinlift.optimal.closed_loop import ClosedLoop
    from twinlift.optimal.profile import Profile
    from twinlift.optimal.spec import Spec
    spec_path = ROOT / "examples" / "optimize_move.yaml"
    spec = Spec.from_yaml(spec_path)
    t0 = time.perf_counter()
    base = Mission.from_yaml(spec.mission_path())
    targets = spec.config.move.channels()
    cl = ClosedLoop(base, tuple(targets))
    t_build = time.perf_counter() - t0
    line("closed loop: trim and its CasADi function (with the Jacobian)", s(t_build))
    K = 400
    z0 = cl.trim_state()
    X = np.repeat(z0[None, :signals.NX], K, 0)
    args_j = (X, np.zeros((K, cl.ni)), np.repeat(cl.op.u0[None], K, 0), np.zeros((K, cl.nc)))
    cl.jacobians(*args_j)  # the map's first call builds it
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        cl.jacobians(*args_j)
        times.append(time.perf_counter() - t0)
    line(f"exact Jacobians of the closed loop, {K} points", s(best(times)), f"{1e3 * best(times) / K:.2f} ms a point")
    N = 10 if args.quick else spec.config.grid.intervals
    sp = Spec.from_dict({**spec.to_dict(), "grid": {**spec.to_dict()["grid"], "intervals": N},
                         "mission": str(spec.mission_path())}, str(spec_path))
    lim = solve.limits(base, sp, cl, targets)
    guess = Profile.quintic(targets, sp.config.initial_guess.duration_s, N)
    prof, st = solve.stage1(sp, cl, lim, targets, guess, lambda _: None)
    line(f"stage 1: minimum time on the trim's linear model, {N} intervals", s(st.wall_s),
         f"IPOPT {st.status}, {st.iterations} iterations, T = {st.T:.2f} s")
    R["optimize"] = {"closed_loop_build_s": t_build, "jacobian_s_per_point": best(times) / K,
                     "stage1": {"intervals": N, "wall_s": st.wall_s, "iterations": st.iterations, "T_s": st.T}}
    if args.quick:
        return
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        res = optimize(spec, out=Path(d) / "out")
        wall = time.perf_counter() - t0
    w = res.summary["wall_time_s"]
    line("twinlift-optimize examples/optimize_move.yaml, whole", s(wall),
         f"move {res.move_time_s:.2f} s; " + ", ".join(f"{k} {v:.0f} s" for k, v in w.items() if k != "total"))
    R["optimize"]["whole"] = {"wall_s": wall, "move_time_s": res.move_time_s, "stages_s": w}


def section_sample_map(args, R):
    """Issue 29: several samples in one compiled call (the fused chunk mapped over samples,
    CasADi Function.map) against one sample per call (Stepper.run_fused, the campaigns' path).
    The flights only (no monitor, no series): N paper missions with new load masses."""
    import numpy as np
    import twinlift as tl
    from twinlift import signals
    from twinlift.flight import simulate
    end = 10 if args.quick else 112
    N = 4
    print(f"\n10. Samples in one compiled call: {N} paper missions ({end} s, m4 varied), flights only")
    base = tl.Mission.from_yaml(MISSION, shortened(end))
    setups = [base.with_overrides({"m4": 808.0 * (0.9 + 0.05 * k)}).prepare() for k in range(N)]
    st = setups[0].stepper
    inputs = []
    for setup in setups:
        t = np.arange(setup.n_steps) * setup.dt
        yc, ycd, ycdd = setup.command_generator()(t)
        s0 = simulate.carried_state(st.structure, setup.trim.x, setup.trim.u, setup.plant_aero, setup.rho,
                                    setup.air(np.zeros(1))[signals.AIR.slice("plant"), 0])
        inputs.append((s0, np.vstack([yc, ycd, ycdd]), setup.air(t), setup.constants()))
    if len(st.fused.name_in()) != 4:
        line("mapped over samples", "not measured: the step has extra inputs")
        return

    def one_per_call():
        t0 = time.perf_counter()
        finals = [setup.stepper.run_fused(*inp)[0][:, -1] for setup, inp in zip(setups, inputs)]
        return time.perf_counter() - t0, finals

    def mapped(mode, threads=None):
        G = st.fused.map(N, mode, threads) if threads else st.fused.map(N, mode)
        K, C = st.chunk, inputs[0][1].shape[1]
        s_in = np.column_stack([inp[0] for inp in inputs])
        const = np.column_stack([simulate.pack_constants(inp[3], st.run_constants) for inp in inputs])
        t0 = time.perf_counter()
        for j0 in range(0, C, K):
            n = min(K, C - j0)
            cols = [np.pad(inp[1][:, j0:j0 + n], ((0, 0), (0, K - n)), mode="edge") for inp in inputs]
            airs = [np.pad(inp[2][:, j0:j0 + n], ((0, 0), (0, K - n)), mode="edge") for inp in inputs]
            S, _ = G(s_in, np.hstack(cols), np.hstack(airs), const)
            S = np.asarray(S)
            s_in = np.column_stack([S[:, i * K + n - 1] for i in range(N)])
        return time.perf_counter() - t0, [s_in[:, i] for i in range(N)]

    seq, ser, thr = [], [], []
    for _ in range(args.repeat):
        a, fa = one_per_call()
        b, fb = mapped("serial")
        c, fc = mapped("thread", 2)
        seq.append(a), ser.append(b), thr.append(c)
    same = max(float(np.max(np.abs(x - y))) for x, y in zip(fa, fb))
    same_t = max(float(np.max(np.abs(x - y))) for x, y in zip(fa, fc))
    line(f"{N} samples, one per call (Stepper.run_fused)", s(best(seq)))
    line(f"{N} samples in one call per chunk, map serial", s(best(ser)), f"{best(seq) / best(ser):.2f} x; "
         f"final states equal within {same:.1e}")
    line(f"{N} samples in one call per chunk, map thread (2)", s(best(thr)), f"{best(seq) / best(thr):.2f} x; "
         f"within {same_t:.1e}")
    R["sample_map"] = {"samples": N, "end_time_s": end, "one_per_call_s": best(seq), "map_serial_s": best(ser),
                       "map_thread2_s": best(thr), "max_state_difference": max(same, same_t)}


SECTIONS = {"paper": section_paper, "e2e": section_e2e, "cold": section_cold, "numbers": section_numbers,
            "recipe": section_recipe, "campaign": section_campaign, "plants": section_plants,
            "turbulence": section_turbulence, "controllers": section_controllers,
            "optimize": section_optimize, "sample_map": section_sample_map}
QUICK_SKIP = {"cold", "recipe", "campaign"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="10-s flights, 2 repeats, skip cold, recipe, campaign")
    ap.add_argument("--repeat", type=int, default=None, help="best of N (default 5, quick 2)")
    ap.add_argument("--only", nargs="*", choices=sorted(SECTIONS), help="sections to run")
    ap.add_argument("--json", help="write the figures to this file")
    ap.add_argument("--samples", type=int, default=24, help="campaign: samples per measurement (default 24)")
    ap.add_argument("--against", metavar="DIR", help="e2e: also time DIR's checkout (its .venv), interleaved")
    ap.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:  # its environment is the section's
        mode, *rest = args.worker
        print(json.dumps({"prepare": worker_prepare}[mode](*rest)))
        return 0
    # every figure but the cold start's is of the -O1 library: no tiered compile (its -O0
    # first tier) unless a section asks for it (twinlift.compiled)
    os.environ["TWINLIFT_TIERED"] = "0"
    if args.repeat is None:
        args.repeat = 2 if args.quick else 5
    import casadi
    print(f"twinlift benchmark: {os.cpu_count()} CPUs, Python {sys.version.split()[0]}, CasADi {casadi.__version__}, "
          f"{shutil.which('cc') or 'no C compiler'}; best of {args.repeat}" + (" (quick)" if args.quick else ""))
    R = {"quick": args.quick, "repeat": args.repeat, "date": time.strftime("%Y-%m-%d"),
         "machine": {"cpus": os.cpu_count(), "python": sys.version.split()[0], "casadi": casadi.__version__,
                     "load_avg_start": os.getloadavg()}}
    for name, fn in SECTIONS.items():
        if args.only and name not in args.only:
            continue
        if args.quick and name in QUICK_SKIP and not args.only:
            continue
        fn(args, R)
    R["machine"]["load_avg_end"] = os.getloadavg()
    if args.json:
        Path(args.json).write_text(json.dumps(R, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
