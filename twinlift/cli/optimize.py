"""`twinlift-optimize SPEC.yaml --out DIR`: the fastest move within the spec's limits, and a mission that flies it.

Writes into DIR, as a transaction (the old files stay until the new ones are complete;
files twinlift did not write are never touched; twinlift.outdir): commands.csv (the optimal
command), mission.yaml (the base mission flying it: `twinlift-sim DIR/mission.yaml`),
optimum.parquet and quintic.parquet (the flown optimum and the paper's quintic, the columns
and units of twinlift-sim's timeseries), optimum_vs_quintic.png and constraints.png,
summary.json (move_time_s, objective, constraint activity, the closed-loop figures, solver
status, iterations and wall time). docs/optimize.md: the formulation.
Exit status: 0 done; 2 bad spec, or too large for this machine; 3 infeasible (IPOPT's status
and the binding constraint in one line); 5 the results cannot be written; 6 installation;
130/143 interrupted (nothing written). No traceback unless --debug.
"""

from __future__ import annotations

import argparse
import sys
import time

from . import common


def _parser():
    ap = argparse.ArgumentParser(prog="twinlift-optimize", description=__doc__.splitlines()[0])
    ap.add_argument("spec", help="optimizer spec (YAML; examples/optimize_move.yaml)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--overwrite", action="store_true",
                    help="replace twinlift's files in an existing output folder (never other files)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines (the result is still printed)")
    common.standard_options(ap, "twinlift-optimize")
    return ap


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    return common.run("twinlift-optimize", _run, args, debug=args.debug)


def _run(args) -> int:
    from .. import artifacts
    from ..io import results
    from ..optimal import optimize
    from ..optimal.spec import Spec

    results.ignore_file_size_signal()
    t0 = time.perf_counter()
    with common.Signals():
        spec = Spec.from_yaml(args.spec)
        artifacts.manifest()
        res = optimize(spec, out=args.out, overwrite=args.overwrite,
                       log=None if args.quiet else common._say)
    print(res.text())
    common._say(f"twinlift-optimize: results in {args.out} ({time.perf_counter() - t0:.0f} s); fly them with "
                f"twinlift-sim {args.out}/mission.yaml")
    return 0


if __name__ == "__main__":
    sys.exit(main())
