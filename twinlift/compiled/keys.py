"""The compile cache's keys and records.

**Keys.** An entry's key (sha256, 20 hex digits) is made of what determines the function:
its name and ``recipe_key`` (its options and the plant's structure, never numbers, which
are inputs), ``source_key()`` (the sources that build it and the layouts of its inputs),
the CasADi version and, for libraries, the compiler and its flags (twinlift.compiled.cache
puts them together). ``source_key()`` hashes

- the runtime's sources that build functions: ``twinlift/**/*.py`` less the modules and
  folders of NOT_IN_FUNCTIONS (files, the user, the trims, the checks: nothing a compiled
  function is built from), or every runtime module with ``everything=True``; never the
  data packages twinlift.generated and twinlift.examples, so that an installed wheel (which
  holds them inside twinlift/) has the keys of the source tree;
- ``generated/manifest.json`` (the generated functions, their names and hashes);
- ``layouts()``: the names and order of every vector the functions take or give, from
  their one owners: the Layouts of twinlift.signals, the parameter order, and the entry
  names of each aerodynamic table (twinlift/aero/data/*.yaml, whose key order is the data
  vector model.system.AERO). A reordered or added table entry gives another key; a changed
  number does not (it is an input).

**Records.** Each entry ``<entry>`` has a record ``<entry>.json`` (name, key, size, sha256,
and what the builder adds), written beside the finished file and moved in after it
(``install``); ``verified`` accepts an entry only if its record names the same function and
key and its size and sha256 match, so a truncated, garbled or swapped file is never loaded.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
from importlib import resources
from pathlib import Path

#: modules and folders (relative to twinlift/) that nothing cached through compile_cached
#: depends on (files, results, the user, the trims, the linear models, the checks), and the
#: data packages: editing them does not invalidate compiled code
NOT_IN_FUNCTIONS = {"cli", "config", "campaign", "data", "io", "analysis", "linear", "generated", "examples",
                    "__init__.py", "__main__.py", "_legacy.py", "version.py", "errors.py", "notices.py",
                    "model/params.py", "aero/ratings.py", "air/atmosphere.py", "air/points.py", "air/dryden_field.py",
                    "control/commands.py", "control/routes.py", "control/sas_gains.py", "control/gains.py",
                    "flight/trim.py", "flight/settle.py", "flight/trim_single.py", "flight/mission.py",
                    "flight/monitor.py", "flight/fly.py", "flight/run.py", "control/command_table.py", "optimal"}
#: never part of a key, even with everything=True: data shipped inside the package
DATA_PACKAGES = {"generated", "examples"}
#: the package whose tables' entry names and order are a layout (model.system.AERO)
AERO_TABLES = "twinlift.aero.data"

_PACKAGE = Path(__file__).resolve().parents[1]
_SOURCE_KEY: dict = {}
_CPU = None


def cache_dir() -> Path:
    """The cache folder: $TWINLIFT_CACHE, default ~/.cache/twinlift. InstallationError (one
    line, exit status 6) when it, or the nearest of its parents that exists, is not a
    folder (issue 27 item 15: a file named by TWINLIFT_CACHE ended in an internal error)."""
    d = os.environ.get("TWINLIFT_CACHE")
    p = Path(d) if d else Path.home() / ".cache" / "twinlift"
    for q in (p, *p.parents):
        try:
            if not q.exists():
                continue
            if q.is_dir():
                break
        except OSError:
            break                                        # e.g. a name too long: the build reports it
        from ..errors import InstallationError
        where = f"TWINLIFT_CACHE={d}" if d else f"the compile cache {p}"
        what = "names a file" if q == p else f"lies below {q}, a file"
        raise InstallationError(f"{where}: {what}, expected a folder for the compile cache "
                                f"({'set TWINLIFT_CACHE to a folder, or unset it for ~/.cache/twinlift' if d else 'move the file away, or set TWINLIFT_CACHE to a folder'})")
    return p


def sources(everything: bool = False, root: Path = _PACKAGE) -> list[Path]:
    """The runtime modules a key hashes (paths relative to the package folder `root`), sorted."""
    out = []
    for f in sorted(root.rglob("*.py")):
        rel = f.relative_to(root)
        if rel.parts[0] in DATA_PACKAGES:
            continue
        if not everything and (rel.parts[0] in NOT_IN_FUNCTIONS or rel.as_posix() in NOT_IN_FUNCTIONS):
            continue
        out.append(rel)
    return out


def layouts() -> dict:
    """{name: its entries in order} of every vector layout the compiled functions use: the
    Layouts of twinlift.signals (blocks with sizes, entry names), the parameter names in the
    generated functions' order, and the entry names of each aerodynamic table (its key
    order: model.system.AERO is their concatenation). Names only: no number."""
    from .. import signals
    from ..io import tables
    out = {name: {"blocks": [list(b) for b in v.blocks], "names": list(v.names)}
           for name, v in sorted(vars(signals).items()) if isinstance(v, signals.Layout)}
    out["PARAMS"] = list(signals.PARAMS)
    folder = resources.files(AERO_TABLES)
    for name in sorted(f.name for f in folder.iterdir() if f.name.endswith(".yaml")):
        out[f"{AERO_TABLES}/{name}"] = list(tables.read(f"{AERO_TABLES}:{name}"))
    return out


def source_key(everything: bool = False) -> str:
    """sha256 of everything a built function depends on besides its explicit options (the
    module docstring): the sources that build functions (all runtime modules with
    everything=True), the generated functions' manifest and the layouts of their vectors."""
    if everything not in _SOURCE_KEY:
        from .. import artifacts
        h = hashlib.sha256()
        for rel in sources(everything):
            h.update(str(rel).encode())
            h.update((_PACKAGE / rel).read_bytes())
        h.update((artifacts.generated_dir() / "manifest.json").read_bytes())
        h.update(json.dumps(layouts(), sort_keys=True).encode())
        _SOURCE_KEY[everything] = h.hexdigest()
    return _SOURCE_KEY[everything]


def cpu_id() -> str:
    """Identifies the CPU for flags such as -march=native (a cache may be shared)."""
    global _CPU
    if _CPU is None:
        text = ""
        try:
            with open("/proc/cpuinfo") as fh:
                for line in fh:
                    if line.startswith(("model name", "flags", "Features", "CPU part")):
                        text += line
                    if line.strip() == "":
                        break  # the first processor is enough
        except OSError:
            pass
        _CPU = platform.machine() + "|" + platform.processor() + "|" + text
    return _CPU


def digest(*parts: str, flags=()) -> str:
    """The key of an entry: sha256 of its parts (and of the CPU when a flag targets it)."""
    h = hashlib.sha256()
    for part in parts:
        h.update(part.encode())
        h.update(b"\0")
    if any(fl.startswith(("-march=native", "-mcpu=native", "-mtune=native")) for fl in flags):
        h.update(cpu_id().encode())
    return h.hexdigest()[:20]


# ---------------------------------------------------------------- records

def file_sha(path: Path) -> str:
    from ..io.outdir import file_sha256
    return file_sha256(path)


def record_path(entry: Path) -> Path:
    return entry.with_name(entry.name + ".json")


def usable_entry(entry: Path) -> Path:
    """entry, after checking that nothing but a cache file stands at its name: a folder (or a
    FIFO, a socket) there is not twinlift's and would make every run rebuild and fall back to
    CasADi's VM; InstallationError (one line) names it. Returns entry."""
    if entry.exists() and not entry.is_file():
        from ..errors import InstallationError
        what = "a folder" if entry.is_dir() else "not a regular file"
        raise InstallationError(f"{entry}: {what} stands where the compile cache keeps a compiled function; "
                                "twinlift did not make it and does not remove it: move it away, or set "
                                "TWINLIFT_CACHE to another folder")
    return entry


def verified(entry: Path, name: str, key: str) -> str | None:
    """None if entry is the file its record says (name, key, size, sha256), else why not
    ("missing" when there is no entry)."""
    if not entry.is_file():
        return "missing"
    try:
        rec = json.loads(record_path(entry).read_text())
    except (OSError, ValueError):
        return "its record is missing or unreadable"
    if rec.get("name") != name or rec.get("key") != key:
        return f"its record names another function ({rec.get('name')!r})"
    size = entry.stat().st_size
    if size != rec.get("size"):
        return f"size {size} bytes, recorded {rec.get('size')} (truncated or replaced)"
    if file_sha(entry) != rec.get("sha256"):
        return "its contents do not match the recorded sha256 (damaged or replaced)"
    return None


def install(out: Path, entry: Path, name: str, key: str, **extra) -> None:
    """Move a finished file (a linked library, a serialized function) into the cache as
    `entry`, with its record (name, key, size, sha256 and `extra`; written beside `out` as
    ``<out>.json``, moved in last: an entry without its record is never loaded)."""
    record = {"name": name, "key": key, "size": out.stat().st_size, "sha256": file_sha(out), **extra}
    rec_tmp = record_path(out)
    rec_tmp.write_text(json.dumps(record))
    os.replace(out, entry)
    os.replace(rec_tmp, record_path(entry))
