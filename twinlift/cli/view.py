"""``twinlift-view``: see a run fly, as one self-contained HTML page or as a GIF/MP4.

    twinlift-view results/paper_mission                    # -> results/paper_mission/view.html
    twinlift-view results/paper_mission --out /tmp/pm.html
    twinlift-view results/paper_mission --gif fly.gif      # Pillow (matplotlib's writer)
    twinlift-view results/paper_mission --mp4 fly.mp4      # ffmpeg

The page works offline from disk (three.js is inside it): open it in a browser. What it
shows and how: docs/view.md.

Exit status: 0 written; 2 bad input (no such folder, no results in it, a bad option, the
GIF/MP4 encoder missing); 5 the output cannot be written.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import ConfigError, OutputError

from . import common

PROG = "twinlift-view"


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2 (as argparse), with the program's name
        raise ConfigError(message)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description="Replay a twinlift run: one self-contained HTML page (three.js "
                                       "inside, works offline), or a GIF/MP4 animation.")
    p.add_argument("results", help="a results folder of twinlift-sim (summary.json, timeseries.parquet or .csv)")
    p.add_argument("--out", metavar="FILE.html",
                   help="the page to write (default: view.html in the results folder)")
    p.add_argument("--gif", metavar="FILE.gif", help="write an animated GIF instead of the page (Pillow)")
    p.add_argument("--mp4", metavar="FILE.mp4", help="write an MP4 video instead of the page (ffmpeg)")
    p.add_argument("--fps", type=int, default=15, metavar="N",
                   help="frames per second of the GIF/MP4 (default 15)")
    p.add_argument("--speed", type=float, default=4.0, metavar="X",
                   help="seconds of flight per second of the GIF/MP4 (default 4)")
    p.add_argument("--dpi", type=int, default=100, metavar="DPI", help="resolution of the GIF/MP4 (default 100: 800 x 600)")
    common.standard_options(p, PROG)
    return p


def _body(args) -> int:
    from ..io import view
    if args.gif and args.mp4:
        raise ConfigError("give --gif or --mp4, not both (one animation per call)")
    anim = ("gif", args.gif) if args.gif else ("mp4", args.mp4) if args.mp4 else None
    if anim is not None and args.out:
        raise ConfigError(f"--out writes the HTML page; with --{anim[0]} the animation goes to {anim[1]}")
    if not 1 <= args.fps <= 120:
        raise ConfigError(f"--fps: expected 1 to 120 frames per second, got {args.fps}")
    if not 0.01 <= args.speed <= 1000 or args.speed != args.speed:
        raise ConfigError(f"--speed: expected 0.01 to 1000 s of flight per second, got {args.speed:g}")
    if not 30 <= args.dpi <= 600:
        raise ConfigError(f"--dpi: expected 30 to 600, got {args.dpi}")
    if anim is not None:
        kind, out = anim
        if Path(out).suffix.lower() != f".{kind}":
            raise ConfigError(f"--{kind} {out}: expected a file name ending in .{kind}")
        view.check_encoder(kind)                 # before the work: exit 2, one line
        if Path(out).exists():                   # twinlift never replaces a file it did not write
            raise OutputError(f"--{kind} {out}: exists; move it away or choose another name")
    data = view.from_folder(args.results)
    if anim is None:
        out = Path(args.out) if args.out else Path(args.results) / "view.html"
        view.write_page(data, out)
        size = out.stat().st_size / 1e6
        print(f"{PROG}: {out} ({size:.1f} MB, {data['frames']} frames, "
              f"t = {data['t_start']:.2f} to {data['t_end']:.2f} s){' [run stopped early]' if data['stopped'] else ''}")
        return 0
    kind, out = anim
    tty = sys.stderr.isatty()

    def progress(k, n):
        if tty and (k % 10 == 0 or k == n - 1):
            sys.stderr.write(f"\r{PROG}: frame {k + 1}/{n}")
            sys.stderr.flush()
    view.animate(data, out, kind, fps=args.fps, speed=args.speed, dpi=args.dpi, progress=progress)
    if tty:
        sys.stderr.write("\n")
    print(f"{PROG}: {out} ({Path(out).stat().st_size / 1e6:.1f} MB, {kind.upper()})")
    return 0


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    parser = build_parser()

    def body(a):
        return _body(parser.parse_args(a))
    try:
        return common.run(PROG, body, argv, debug=debug)
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)


if __name__ == "__main__":
    sys.exit(main())
