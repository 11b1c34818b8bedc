"""``python -m twinlift``: the command-line tools, where their scripts are not on PATH.

    python -m twinlift                     the tools, and twinlift's version
    python -m twinlift sim MISSION.yaml    the same as twinlift-sim MISSION.yaml (any tool)
    python -m twinlift --version           the versions of twinlift, CasADi and Python

It lists and dispatches rather than only listing, as ``python -m pip`` does: a venv that is
not activated, or ``pip install --user`` without ~/.local/bin on PATH, leaves the console
scripts out of reach but ``python -m`` always works. A tool run this way is the same
function as its script (twinlift.cli.TOOLS), with the same options, messages and exit codes.
"""

from __future__ import annotations

import importlib
import sys


def _listing() -> str:
    from .cli import TOOLS
    from .version import __version__
    width = max(map(len, TOOLS))
    lines = [f"twinlift {__version__}: the twin-lift helicopter system",
             "usage: python -m twinlift TOOL [ARGS ...]   (the same as twinlift-TOOL [ARGS ...])", "tools:"]
    lines += [f"  {name:{width}s}  {what}" for name, (_, what) in TOOLS.items()]
    lines.append("python -m twinlift TOOL --help: the tool's options")
    return "\n".join(lines)


def main(argv=None) -> int:
    from .cli import TOOLS
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_listing())
        return 0
    if argv[0] == "--version":
        from .cli.common import version_text
        print(version_text("twinlift"))
        return 0
    tool = argv[0].removeprefix("twinlift-")
    if tool not in TOOLS:
        from .errors import suggest
        print(f"twinlift: no tool {argv[0]!r}{suggest(tool, TOOLS)}; tools: {', '.join(TOOLS)} "
              "(python -m twinlift lists them)", file=sys.stderr)
        return 2
    return importlib.import_module(TOOLS[tool][0]).main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
