"""Data tables shipped with twinlift: ``{name: {value, unit, source}}`` YAML files.

Every number of the model lives in one such table with its unit and source
(twinlift/data/parameters.yaml, sas.yaml, references.yaml, twinlift/aero/data/*.yaml).
``read(resource)`` returns the table (a copy), ``values(resource, overrides, what)`` the
numbers with overrides applied; an unknown override name raises UnknownNameError with the
closest known name.
"""

from __future__ import annotations

import functools
from importlib import resources

import yaml

from ..errors import UnknownNameError, suggest


#: libyaml's loader (C) when PyYAML has it: the same resolver and constructor as
#: yaml.SafeLoader (so the same values), about 10x faster on these tables (issue 29: the
#: pure-Python parser took 0.9 s of a warm twinlift-sim)
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


@functools.lru_cache(maxsize=None)
def _load(resource: str) -> dict:
    """A shipped table, parsed once per process."""
    package, _, rel = resource.partition(":")
    text = resources.files(package).joinpath(rel).read_text(encoding="utf-8")
    return yaml.load(text, Loader=_LOADER)  # noqa: S506 - a safe loader (SafeLoader's constructor)


def document(resource: str):
    """The parsed YAML file ``package:relative/path.yaml`` (shared: do not modify it)."""
    return _load(resource)


def read(resource: str, section: str | None = None) -> dict:
    """The table ``package:relative/path.yaml`` (or one section of it), as a copy:
    ``{name: {"value", "unit", "source"}}``."""
    table = _load(resource)
    if section is not None:
        table = table[section]
    return {k: dict(v) if isinstance(v, dict) else v for k, v in table.items()}


def values(resource: str, overrides=None, what: str = "parameter", section: str | None = None) -> dict:
    """``{name: float}`` of a table with ``overrides`` ({name: value}) applied; override
    values are kept as given (CasADi symbols pass). Unknown names raise UnknownNameError."""
    table = read(resource, section)
    out = {}
    for name, entry in table.items():
        if not isinstance(entry, dict) or "value" not in entry:
            raise ValueError(f"{resource}: entry {name!r} has no 'value'")
        out[name] = float(entry["value"])
    for name, value in (overrides or {}).items():
        if name not in out:
            raise UnknownNameError(f"unknown {what} {name!r}{suggest(name, out)} "
                                   f"(the names of {resource.split(':')[-1]})")
        out[name] = value
    return out
