"""Speed of the multibody model itself (README "Performance", docs/performance.md): figures,
not a test.

    .venv/bin/python scripts/benchmark_model.py [--no-generate] [--out DIR]     (about 35 s)
    .venv/bin/python scripts/benchmark_model.py --quick [--out DIR]

Prints
  - the wall time of `make generate` (python -m modeling.generate: SymPy derivation + CasADi
    serialization + LaTeX), run into --out DIR/generated (without --out: a temporary folder,
    removed afterwards);
  - the cost of one evaluation of the inelastic dynamics (x, w, p) -> (xdot, T):
    compiled C in a batch of 1000 (CasADi map), compiled C called once from Python,
    and CasADi's virtual machine called once from Python; the difference between a
    single call and a batched one is the Python-level call overhead.
The machine is shared: repeat and read ratios rather than absolute numbers. Model:
twinlift.model.dynamics_function("inelastic") at the hover state of twinlift.model.geometry
with the parameters of twinlift/data/parameters.yaml; compiled through twinlift.compiled
(its cache: TWINLIFT_CACHE).

--quick runs the same steps with fewer repetitions (best of 2 instead of 5-7, a tenth of
the calls each): the same code end to end, figures too noisy to quote. make generate stays
in (about 30 s of the quick run) unless --no-generate.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from twinlift import compiled, model  # noqa: E402
from twinlift.model import geometry, params  # noqa: E402


def best_of(fn, repeat=5, number=1):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return min(times)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--no-generate", action="store_true", help="skip timing make generate")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (a smoke run; figures not quotable)")
    ap.add_argument("--out", type=Path, metavar="DIR",
                    help="keep the output of make generate in DIR/generated (default: a temporary folder, removed)")
    args = ap.parse_args(argv)
    repeat, calls = (2, 0.1) if args.quick else (5, 1.0)

    if not args.no_generate:
        with tempfile.TemporaryDirectory() as tmp:
            gen = Path(tmp) if args.out is None else (args.out / "generated").resolve()
            if (ROOT / "generated").resolve() == gen:
                raise SystemExit(f"--out {args.out}: would overwrite the committed generated/")
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-m", "modeling.generate", "--out", str(gen)],
                               cwd=ROOT, capture_output=True, text=True)
            if r.returncode != 0:
                raise SystemExit(f"make generate failed (exit status {r.returncode}):\n{r.stderr[-3000:]}")
            print(f"make generate (into {'a temporary folder' if args.out is None else gen}): "
                  f"{time.perf_counter() - t0:6.1f} s")

    P = params.defaults()
    p = params.vector(P)
    x = geometry.hover_state(P)
    w = np.zeros(24)
    f_vm = model.dynamics_function("inelastic")
    n = 1000
    f_c = compiled.compile_function(f_vm)
    fmap_c = compiled.compile_function(f_vm.map(n))
    X = np.tile(x, (n, 1)).T
    Wm = np.tile(w, (n, 1)).T
    Pm = np.tile(p, (n, 1)).T
    t_map = best_of(lambda: fmap_c(X, Wm, Pm), repeat=repeat + 2) / n
    t_c = best_of(lambda: f_c(x, w, p), repeat, number=int(2000 * calls))
    t_vm = best_of(lambda: f_vm(x, w, p), repeat, number=int(500 * calls))
    a = ca.SX.sym("a")
    trivial = ca.Function("trivial", [a], [2 * a])
    t_triv = best_of(lambda: trivial(1.0), repeat, number=int(5000 * calls))
    print(f"inelastic dynamics, one evaluation ({f_vm.n_instructions()} VM instructions)"
          + (" (--quick: too few repetitions to quote):" if args.quick else ":"))
    print(f"  compiled C, batch of {n} (map):  {t_map * 1e6:8.2f} us per evaluation")
    print(f"  compiled C, single Python call:  {t_c * 1e6:8.2f} us")
    print(f"  CasADi VM,  single Python call:  {t_vm * 1e6:8.2f} us")
    print(f"  Python-level call overhead: {(t_c - t_map) * 1e6:.1f} us per call "
          f"(a trivial CasADi function costs {t_triv * 1e6:.1f} us to call)")
    print(f"  ratio single-call / batched: {t_c / t_map:.1f}x; VM / compiled batch: {t_vm / t_map:.1f}x")
    if compiled.LOG.fallbacks:
        print("  note: no C compiler; 'compiled' figures are the VM's:", compiled.LOG.fallbacks)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
