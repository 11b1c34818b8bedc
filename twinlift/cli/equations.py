"""`twinlift-equations`: print the derived equations (LaTeX) of one group.

    twinlift-equations                 list the groups
    twinlift-equations heli1-moment    print helicopter 1's moment balance
    twinlift-equations --all           print the whole document (generated/equations.tex)

The text comes from generated/equations.tex, written by `make generate`; compile it with
`make equations` (pdflatex) to read it typeset.
"""

from __future__ import annotations

import argparse
import difflib
import re
import sys

from .. import artifacts

_GROUP = re.compile(r"^% twinlift-group: (\S+)\n(.*?)^% end-group$", re.S | re.M)


def groups(text: str) -> dict[str, str]:
    return {m.group(1): m.group(2) for m in _GROUP.finditer(text)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="twinlift-equations", description=__doc__.splitlines()[0])
    ap.add_argument("group", nargs="?", help="name of the group to print (omit to list them)")
    ap.add_argument("--all", action="store_true", help="print the whole LaTeX document")
    args = ap.parse_args(argv)
    try:
        artifacts.manifest()
        text = (artifacts.generated_dir() / "equations.tex").read_text()
    except artifacts.ArtifactError as exc:
        print(f"twinlift-equations: {exc}", file=sys.stderr)
        return exc.exit_code
    except OSError as exc:   # equations.tex missing beside a valid manifest: an installation fault
        print(f"twinlift-equations: {artifacts.generated_dir() / 'equations.tex'}: cannot read it "
              f"({exc.strerror or exc}); reinstall twinlift or run `make generate`", file=sys.stderr)
        return 6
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
        print(f"twinlift-equations: no group {args.group!r}{hint}; "
              f"groups: {', '.join(found)}", file=sys.stderr)
        return 2
    sys.stdout.write(found[args.group])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
