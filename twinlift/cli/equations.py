"""`twinlift-equations`: print the derived equations (LaTeX) of one group.

    twinlift-equations                 list the groups
    twinlift-equations heli1-moment    print helicopter 1's moment balance
    twinlift-equations --all           print the whole document (generated/equations.tex)
    twinlift-equations --version       the versions of twinlift, CasADi and Python

The text comes from generated/equations.tex, written by `make generate`; compile it with
`make equations` (pdflatex) to read it typeset.
"""

from __future__ import annotations

import argparse
import difflib
import re
import sys

from .. import artifacts
from ..errors import ConfigError, InstallationError
from . import common

PROG = "twinlift-equations"
_GROUP = re.compile(r"^% twinlift-group: (\S+)\n(.*?)^% end-group$", re.S | re.M)


def groups(text: str) -> dict[str, str]:
    return {m.group(1): m.group(2) for m in _GROUP.finditer(text)}


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    ap.add_argument("group", nargs="?", help="name of the group to print (omit to list them)")
    ap.add_argument("--all", action="store_true", help="print the whole LaTeX document")
    common.standard_options(ap, PROG)
    return ap


def _body(args) -> int:
    artifacts.manifest()
    path = artifacts.generated_dir() / "equations.tex"
    try:
        text = path.read_text()
    except OSError as exc:   # equations.tex missing beside a valid manifest: an installation fault
        raise InstallationError(f"{path}: cannot read it ({exc.strerror or exc}); reinstall twinlift or run "
                                "`make generate`") from None
    if args.all:
        sys.stdout.write(text)
        return 0
    found = groups(text)
    if args.group is None:
        for name, body in found.items():
            title = re.search(r"\\subsection\*\{(.*)\}", body)
            print(f"{name:14s} {title.group(1) if title else ''}")
        return 0
    if args.group not in found:
        close = difflib.get_close_matches(args.group, list(found), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ConfigError(f"no group {args.group!r}{hint}; groups: {', '.join(found)}")
    sys.stdout.write(found[args.group])
    return 0


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    return common.run(PROG, _body, args, debug=args.debug)


if __name__ == "__main__":
    raise SystemExit(main())
