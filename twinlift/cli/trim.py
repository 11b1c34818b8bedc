"""``twinlift-trim``: trim computations from the command line.

Single-helicopter mode (UH-60A in steady level flight, TM-85890 Table 4 conditions by default)::

    twinlift-trim --single --airspeed-kt 100
    twinlift-trim --single --airspeed-kt 1 --set weight=18000 --set rho=0.0020 --json

``--set NAME=VALUE`` overrides any entry of ``twinlift/aero/data/uh60.yaml`` in the unit that file
states (e.g. ``rho`` slug/ft^3, ``weight`` lb, ``tr_coning_option`` 0/1). ``--mode`` picks the
attitude unknowns (``auto``: roll below 60 kt, sideslip with wings level from 60 kt).

Twin-lift mode (the paper's Eq. 59 hover with the load, Table 2)::

    twinlift-trim examples/paper_mission.yaml [--set h1=0 --set h2=0] [--json]

reads the system part of a mission file; ``--set`` there takes the multibody parameter
names (m1 ... g), ``rho`` or a key path (system.cables=elastic). The table prints the paper's
Table 2 beside the result when h1 = h2 is 0 or 3.6 ft.

Exit status: 0 trimmed; 2 usage error (bad option, unknown parameter, non-numeric value);
3 trim failure: no convergence, or blade angles beyond the paper's limits (unless
``--ignore-limits``); the message lists each equation's residual and the controls at limits.
"""

from __future__ import annotations

import argparse
import math
import sys

from ..aero import uh60
from ..errors import ConfigError, suggest

from . import common

PROG = "twinlift-trim"
UsageError = ConfigError  # a command-line input that cannot be used: one line, exit status 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Trim computations for the twin-lift system. --single: one UH-60A in steady level flight.",
    )
    parser.add_argument("mission", nargs="?", help="mission file (YAML): trim the twin-lift system (Eq. 59)")
    parser.add_argument("--single", action="store_true",
                        help="trim one UH-60A helicopter (TM-84281/TM-85890 model) in level flight")
    parser.add_argument("--airspeed-kt", type=float, metavar="V",
                        help="airspeed, knots (with --single)")
    parser.add_argument("--mode", choices=("auto", "bank", "sideslip"), default="auto",
                        help="attitude unknowns: bank = pitch and roll at zero heading error; "
                             "sideslip = pitch and sideslip with wings level; auto = bank below 60 kt (default)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", dest="sets",
                        help="override a parameter of twinlift/aero/data/uh60.yaml (repeatable), "
                             "e.g. --set rho=0.0020 --set weight=18000")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    parser.add_argument("--ignore-limits", action="store_true",
                        help="report a trim whose blade angles lie beyond the limits (Table 2, or the mission's) "
                             "instead of exit 3")
    parser.add_argument("--wind-kt", type=float, default=0.0, metavar="W",
                        help="steady wind speed, knots (with --single)")
    parser.add_argument("--wind-from-deg", type=float, default=0.0, metavar="CHI",
                        help="where the wind comes from, deg from the flight direction toward the right "
                             "(0 = a headwind; with --single)")
    common.standard_options(parser, PROG)
    return parser


def parse_sets(items) -> dict:
    """``["name=value", ...]`` -> ``{name: float}``, checked against ``uh60.yaml``; raises UsageError."""
    table = uh60.describe_params()
    out = {}
    for item in items:
        name, sep, text = item.partition("=")
        name, text = name.strip(), text.strip()
        if not sep or not name:
            raise UsageError(f"--set {item!r}: expected NAME=VALUE")
        if name not in table:
            raise UsageError(f"--set {name}: unknown UH-60 parameter {name!r}{suggest(name, table)} "
                             "(the names of twinlift/aero/data/uh60.yaml)")
        try:
            value = float(text)
        except ValueError:
            raise UsageError(f"--set {name}={text}: expected a number in {table[name]['unit']}") from None
        if not math.isfinite(value):
            raise UsageError(f"--set {name}={text}: expected a finite number in {table[name]['unit']}")
        if name in uh60.MODEL_OPTIONS and value not in (0.0, 1.0):
            raise UsageError(f"--set {name}={text}: expected 0 or 1 (a model option: it chooses between equations; "
                             "twinlift/aero/data/uh60.yaml)")
        out[name] = value
    return out


_TABLE_ROWS = (
    ("attitude", None, None),
    ("phi_deg", "roll angle phi", "deg"),
    ("theta_deg", "pitch angle theta", "deg"),
    ("beta_deg", "sideslip beta", "deg"),
    ("blade angles", None, None),
    ("theta0_deg", "main-rotor collective theta0", "deg"),
    ("A1s_deg", "lateral cyclic A1s", "deg"),
    ("B1s_deg", "longitudinal cyclic B1s", "deg"),
    ("theta0TR_deg", "tail-rotor collective theta0TR", "deg"),
    ("sticks with PBA (TM senses)", None, None),
    ("delta_c_in", "collective, + up from full down", "in"),
    ("delta_e_in", "longitudinal, + aft", "in"),
    ("delta_a_in", "lateral, + right", "in"),
    ("delta_p_in", "pedal, + right", "in"),
    ("pba_in", "pitch bias actuator input, + fwd", "in"),
    ("sticks without PBA", None, None),
    ("delta_c_in_nopba", "collective", "in"),
    ("delta_e_in_nopba", "longitudinal", "in"),
    ("delta_a_in_nopba", "lateral", "in"),
    ("delta_p_in_nopba", "pedal", "in"),
    ("rotors", None, None),
    ("a0_deg", "coning a0", "deg"),
    ("a1_deg", "longitudinal flapping a1 (+ aft)", "deg"),
    ("b1_deg", "lateral flapping b1 (+ right)", "deg"),
    ("a1TR_deg", "tail-rotor flapping a1TR", "deg"),
    ("b1TR_deg", "tail-rotor flapping b1TR", "deg"),
    ("thrust_lb", "main-rotor thrust", "lb"),
    ("thrust_tr_lb", "tail-rotor thrust", "lb"),
    ("mu", "advance ratio mu", "-"),
    ("lambda_mr", "inflow ratio lambda (+ up)", "-"),
    ("vi_fps", "induced velocity v_i", "ft/s"),
    ("i_HS_deg", "stabilator incidence", "deg"),
    ("power", None, None),
    ("power_hp_mr", "main rotor", "hp"),
    ("power_hp_tr", "tail rotor", "hp"),
    ("power_hp_total", "total", "hp"),
    ("residual_max", "residual max-norm", "lb, ft lb"),
)


def format_table(d: dict) -> str:
    """Readable aligned table of a trim result (dict of :class:`TrimResult` fields)."""
    lines = [f"UH-60A trim at {d['airspeed_kt']:g} kt ({d['mode']} mode)"]
    for key, label, unit in _TABLE_ROWS:
        if label is None:
            lines.append(f"{key}:")
            continue
        val = d[key]
        text = f"{val:.3e}" if key == "residual_max" else f"{val:10.4f}"
        lines.append(f"  {label:38s} {text:>10s}  {unit}")
    if d["at_limits"]:
        lines.append("controls at limits: " + "; ".join(d["at_limits"]))
    return "\n".join(lines)


def run_single(args) -> int:
    """``--single``: trim one UH-60A at ``args.airspeed_kt``; print a table or JSON; exit status."""
    from ..io.results import json_text
    from ..flight.trim_single import trim_single

    if args.airspeed_kt is None:
        raise UsageError("--single needs --airspeed-kt V (knots)")
    if not (math.isfinite(args.airspeed_kt) and 0.0 <= args.airspeed_kt <= 200.0):
        raise UsageError(f"--airspeed-kt {args.airspeed_kt:g}: expected a number from 0 to 200 (knots)")
    if not (math.isfinite(args.wind_kt) and 0.0 <= args.wind_kt <= 60.0):
        raise UsageError(f"--wind-kt {args.wind_kt:g}: expected a number from 0 to 60 (knots)")
    if not math.isfinite(args.wind_from_deg):
        raise UsageError(f"--wind-from-deg {args.wind_from_deg:g}: expected a finite number (deg)")
    P = uh60.load_params(parse_sets(args.sets))
    result = trim_single(args.airspeed_kt, P, mode=args.mode, enforce_limits=not args.ignore_limits,
                         wind_kt=args.wind_kt, wind_from_deg=args.wind_from_deg)
    d = result.as_dict()
    print(json_text(d, indent=None).strip() if args.json else format_table(d))
    return 0


_TWIN_ROWS = (("phi_deg", "roll phi", "deg"), ("theta_deg", "pitch theta", "deg"),
              ("theta0_deg", "collective theta0", "deg"), ("B1s_deg", "longitudinal cyclic B1s", "deg"),
              ("A1s_deg", "lateral cyclic A1s", "deg"), ("theta0TR_deg", "tail-rotor collective theta0TR", "deg"),
              ("delta_c_in", "collective stick (+ up)", "in"), ("delta_e_pba_in", "longitudinal stick, PBA (+ aft)", "in"),
              ("delta_a_in", "lateral stick (+ right)", "in"), ("delta_p_in", "pedal (+ right)", "in"))
def _limits_text(lo, hi) -> dict:
    """The run's blade-angle limits (rad) as "[min, max]" deg, by the table's keys."""
    names = ("theta0", "A1s", "B1s", "theta0TR")
    return {f"{n}_deg": f"[{math.degrees(a):g}, {math.degrees(b):g}]" for n, a, b in zip(names, lo, hi)}


def format_twin_table(d: dict, source: str, P: dict, cables: str, limits) -> str:
    """Readable table of a twin-lift trim beside the paper's Table 2; limits: the run's
    (lo, hi) blade-angle limits, rad."""
    h = P["h1"] if P["h1"] == P["h2"] else None
    from ..analysis import references
    paper = references.table2().get(round(h, 6)) if h is not None else None
    limits = _limits_text(*limits)
    head = f"Twin-lift trim (Eq. 59) of {source}: h1 = {P['h1']:g} ft, h2 = {P['h2']:g} ft, {cables} cables"
    lines = [head, f"  {'':38s} {'heli 1':>9s} {'heli 2':>9s}  {'paper T2':>9s}  limits"]
    h1, h2 = d["helicopters"]
    for key, label, unit in _TWIN_ROWS:
        ref = f"{paper[key]:9.2f}" if paper and key in paper else " " * 9
        lines.append(f"  {label + ' (' + unit + ')':38s} {h1[key]:9.3f} {h2[key]:9.3f}  {ref}  {limits.get(key, '')}")
    T = d["tensions_lb"]
    lines.append(f"  {'tensions T1 T2 T3 T4 (lb)':38s} " + " ".join(f"{t:9.1f}" for t in T))
    lines.append(f"  {'residual max |dx/dt| (ft/s^2, rad/s^2)':38s} {d['residual']:.2e}")
    if paper is None:
        lines.append("  (the paper's Table 2 gives h = 0 and h = 3.6 ft)")
    return "\n".join(lines)


def run_mission(args) -> int:
    """MISSION.yaml: the twin-lift trim; prints a table beside Table 2, or JSON."""
    from .. import artifacts
    from .. import config
    from ..flight.mission import Mission
    from ..io.results import json_text

    mission = Mission.from_yaml(args.mission, args.sets, given=config.CLI)
    artifacts.manifest()
    result = mission.trim(enforce_limits=not args.ignore_limits)
    d = result.as_dict()
    print(json_text(d, indent=None).strip() if args.json else
          format_twin_table(d, args.mission, mission.parameters, mission.config.system.cables, mission.limits))
    return 0


def _dispatch(args) -> int:
    if args.single and args.mission:
        raise UsageError("give either --single or a mission file, not both")
    if args.single:
        return run_single(args)
    if args.mission:
        return run_mission(args)
    raise UsageError(f"nothing to trim: give a mission file or --single --airspeed-kt V (see {PROG} --help)")


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return common.run(PROG, _dispatch, args, debug=args.debug)


if __name__ == "__main__":
    sys.exit(main())
