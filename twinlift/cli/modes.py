"""``twinlift-modes``: the twin-lift system's modes about a mission's trim.

    twinlift-modes examples/paper_mission.yaml                # three tables (markdown)
    twinlift-modes examples/paper_mission.yaml --json         # one JSON object
    twinlift-modes examples/paper_mission.yaml --figure modes.png --mat lin
    twinlift-modes examples/paper_mission.yaml --loops outer --set m4=600

Linearizes the system (twinlift.linear: minimal coordinates for inelastic cables, all 48
states for elastic ones) for the bare airframe, with the SAS and with the paper's outer
loop closed, and prints each loop's modes (twinlift.linear.modes: eigenvalue, name, damping,
frequency, period, time to half or double amplitude). ``--set`` takes the mission
overrides of twinlift-sim. ``--mat PREFIX`` writes PREFIX_<loop>.mat (A, B, C, D, names,
basis) for MATLAB; ``--figure FILE`` the eigenvalue map of the loops and the main mode
shapes.

Exit status: 0 done; 2 usage or mission error; 3 no trim; 5 an output cannot be written.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import ConfigError

from . import common

PROG = "twinlift-modes"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=PROG, description="Modes of the twin-lift system about a mission's trim: "
                                "bare airframe, with the SAS, with the paper's outer loop.")
    p.add_argument("mission", help="mission file (YAML)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    p.add_argument("--figure", metavar="FILE", help="write the eigenvalue map and mode shapes (png, pdf, svg)")
    p.add_argument("--mat", metavar="PREFIX", help="write PREFIX_<loop>.mat (scipy.io.savemat) for each loop")
    p.add_argument("--loops", default="bare,sas,outer", metavar="LIST",
                   help="comma-separated loops among bare, sas, outer (default all three)")
    p.add_argument("--basis", choices=("coordinates", "orthonormal"), default="coordinates",
                   help="tangent-space basis for inelastic cables (default coordinates: 40 of the 48 states)")
    p.add_argument("--inputs", choices=("blade", "stick"), default="blade",
                   help="inputs of the linear model: blade angles (rad) or cockpit sticks (in)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", dest="sets",
                   help="mission override as in twinlift-sim --set (repeatable)")
    common.standard_options(p, PROG)
    return p


def _loops(text: str) -> list[str]:
    from ..linear.twin import LOOPS
    out = [s.strip() for s in text.split(",") if s.strip()]
    bad = [s for s in out if s not in LOOPS]
    if bad or not out:
        raise ConfigError(f"--loops {text!r}: expected a comma-separated list of {', '.join(LOOPS)}")
    return list(dict.fromkeys(out))


def _body(args) -> int:
    from .. import artifacts
    from ..linear import modal as modes, twin
    from ..errors import OutputError
    from .. import config
    from ..flight.mission import Mission
    from ..io.results import json_text

    loops = _loops(args.loops)
    mission = Mission.from_yaml(args.mission, args.sets, given=config.CLI)
    targets = [(f"--mat {args.mat}", Path(f"{args.mat}_{lp}.mat")) for lp in loops] if args.mat else []
    targets += [(f"--figure {args.figure}", Path(args.figure))] if args.figure else []
    for opt, path in targets:   # twinlift never replaces a file it did not write: checked before the work
        if path.exists() or path.is_symlink():
            raise OutputError(f"{opt}: {path} exists; move it away or choose another name")
    artifacts.manifest()
    op = twin.operating_point(mission)
    lins = {lp: twin.linearize(mission, lp, args.inputs, args.basis, op=op) for lp in loops}
    tables = {lp: modes.modes(lin) for lp, lin in lins.items()}
    if args.mat:
        for lp, lin in lins.items():
            path = f"{args.mat}_{lp}.mat"
            try:
                lin.save_mat(path)
            except OSError as exc:
                raise OutputError(f"{path}: writing failed ({exc.strerror or exc})") from None
    if args.figure:
        try:
            modes.plot(lins, args.figure, tables)
        except OSError as exc:
            raise OutputError(f"{args.figure}: writing failed ({exc.strerror or exc})") from None
    if args.json:
        out = {"mission": args.mission, "cables": op.cables,
               "loops": {lp: {"n_states": lins[lp].n_states, "state_names": list(lins[lp].state_names),
                              "basis": lins[lp].basis.kind, "dependent": list(lins[lp].basis.dependent),
                              "modes": modes.to_json(tables[lp])} for lp in loops}}
        print(json_text(out, indent=None).strip())
        return 0
    titles = {"bare": "bare airframe", "sas": "with the SAS (Eq. 44)", "outer": "with the paper's outer loop (Eqs. 50-58)"}
    for lp in loops:
        lin = lins[lp]
        print(f"{titles[lp]}: {lin.n_states} states ({lin.basis.kind} basis"
              + (f", dependent {', '.join(lin.basis.dependent)}" if lin.basis.dependent else "") + ")")
        print(modes.table(tables[lp]))
        print()
    return 0


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return common.run(PROG, _body, args, debug=args.debug)


if __name__ == "__main__":
    sys.exit(main())
