"""Where a figure script writes: the one rule of every script's --out / --quick (imported by
the scripts beside it; `python scripts/NAME.py` puts this folder on sys.path)."""

from __future__ import annotations

import tempfile
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def out_dir(out: Path | None, quick: bool, default: Path, prefix: str) -> Path:
    """--out if given, else `default` (a folder under docs/); with --quick a new temporary
    folder `prefix`-..., and never a folder in docs/ (its figures are not quotable)."""
    if out is None:
        return Path(tempfile.mkdtemp(prefix=prefix)) if quick else default
    if quick and (out.resolve() == DOCS or DOCS in out.resolve().parents):
        raise SystemExit(f"--quick writes nothing into docs/: choose another --out than {out}")
    return out
