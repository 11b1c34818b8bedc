"""`--set NAME=VALUE` overrides (and Mission.with_overrides) on the raw YAML document.

NAME is a multibody parameter (m1 ... g, meaning system.parameters.<name>), `rho`
(system.air_density_slug_ft3) or a dotted key path (mission.time_step_s,
mission.segments[1].target_ft); VALUE is read as YAML (numbers, lists, words).

A message names the override that caused it as it was given (:class:`Given`): as the
command line's item (``--set m4=800``) or as the Python call (``with_overrides({'m4':
800})``), so that a Python user is not told about an option they never typed.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np
import yaml

from .. import signals
from ..errors import ConfigError, suggest
from .messages import key_path, show_item
from .yamlio import show, yaml_value

_PART = re.compile(r"([^.\[\]]+)((?:\[\d+\])*)")
MAX_ITEM_CHARS = 100_000  # one --set item (a route given inline stays far below)

#: shorthand names of --set (beside the multibody parameters)
SHORTHANDS = {"rho": ["system", "air_density_slug_ft3"]}


@dataclass(frozen=True)
class Given:
    """How the messages name an override. call None: a command line's ``--set`` item; else
    the Python call that gave the overrides, with ``{}`` where they go
    ("with_overrides({})", "Mission.from_yaml(..., overrides={})")."""

    call: str | None = None

    def item(self, item: str) -> str:
        """An override given as the text ``name=value``."""
        return f"--set {show_item(item)}" if self.call is None else self.call.format(f"[{show_item(item)!r}]")

    def value(self, name: str, value) -> str:
        """An override given as ``{name: value}`` (a Python value)."""
        if self.call is None:
            return self.item(f"{name}={show(value)}")
        return self.call.format(f"{{{show_item(str(name))!r}: {_python(value)}}}")


#: the command line's wording (--set NAME=VALUE)
CLI = Given()


def _python(v, limit: int = 60) -> str:
    """A Python value as the user wrote it in Python, at most `limit` characters."""
    import reprlib
    r = reprlib.Repr()
    r.maxstring, r.maxother, r.maxlist, r.maxdict, r.maxlevel = limit, limit, 6, 6, 3
    try:
        s = r.repr(v)
    except Exception:  # noqa: BLE001 - a value that cannot show itself
        s = f"<{type(v).__name__}>"
    return show_item(s, limit)


def override_path(item: str, source: str, top_keys, label: str | None = None) -> tuple[list, Any]:
    """`name=value` -> (key path, value), or ConfigError; label: how messages name the
    override (default: as the --set item)."""
    head = f"{source}: {CLI.item(item) if label is None else label}"
    if len(item) > MAX_ITEM_CHARS:
        raise ConfigError(f"{head}: longer than {MAX_ITEM_CHARS:,} characters")
    name, eq, raw = item.partition("=")
    name = name.strip()
    if not eq or not name:
        raise ConfigError(f"{head}: expected NAME=VALUE (a parameter such as m4=800, rho=0.002, "
                          "or a key path such as mission.time_step_s=0.01)")
    try:
        value = yaml_value(raw, head) if raw.strip() else None
    except yaml.YAMLError:
        value = raw
    except RecursionError:
        raise ConfigError(f"{head}: expected a value, got one nested too deeply") from None
    params = list(signals.PARAMS)
    if name in params:
        return ["system", "parameters", name], value
    if name in SHORTHANDS:
        return list(SHORTHANDS[name]), value
    if name in top_keys:
        return [name], value
    if "." not in name:
        raise ConfigError(f"{head}: unknown name {show(name)}{suggest(name, params + list(SHORTHANDS))}; "
                          "expected a parameter (m1 ... g), rho, or a key path such as mission.time_step_s")
    path: list = []
    for part in name.split("."):
        m = _PART.fullmatch(part.strip())
        if not m:
            raise ConfigError(f"{head}: expected a key path like mission.segments[1].target_ft, "
                              f"got {show(name)}")
        key = m.group(1)
        path.append(int(key) if key.isdigit() and path else key)
        path += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    return path, value


#: the unit a mission-file key names by its suffix (the files' convention: speed_kt, z0_ft)
UNIT_SUFFIXES = (("_slug_ft3", "slug/ft^3"), ("_fps2", "ft/s^2"), ("_per_s2", "1/s^2"), ("_per_s", "1/s"),
                 ("_rad_s", "rad/s"), ("_dps", "deg/s"), ("_fps", "ft/s"), ("_ft", "ft"), ("_kt", "kt"),
                 ("_deg", "deg"), ("_lb", "lb"), ("_hp", "hp"), ("_in", "in"), ("_pct", "%"), ("_s", "s"))


def unit(name: str) -> str | None:
    """The unit of an override name (as --set takes it): a multibody parameter's
    (data/parameters.yaml), an aerodynamic table entry's (system.aero.uh60.<entry>:
    aero/data/uh60.yaml), else the one the key's suffix names (UNIT_SUFFIXES); None for
    words, counts and unknown names."""
    from ..io import tables
    from ..model import params
    path = SHORTHANDS.get(name, name.split("."))
    if len(path) == 1 and path[0] in signals.PARAMS:
        path = ["system", "parameters", path[0]]
    if path[:2] == ["system", "parameters"] and len(path) == 3 and path[2] in signals.PARAMS:
        return params.describe(path[2])["unit"]
    if path[:2] == ["system", "aero"] and len(path) == 4:
        try:
            return tables.read(f"twinlift.aero.data:{path[2]}.yaml")[path[3]]["unit"]
        except (FileNotFoundError, KeyError, TypeError):
            return None
    last = re.sub(r"\[\d+\]$", "", path[-1])
    return next((u for suffix, u in UNIT_SUFFIXES if last.endswith(suffix)), None)


def set_path(doc: dict, path: list, value, label: str, source: str) -> None:
    """doc[path] = value, creating mappings on the way (lists must exist); label: how the
    messages name the override (Given)."""
    cur: Any = doc
    for k, part in enumerate(path[:-1]):
        here = key_path(path[:k + 1])
        nxt = cur[part] if isinstance(cur, list) else cur.get(part)
        if nxt is None and not isinstance(path[k + 1], int):
            nxt = {}
        elif isinstance(path[k + 1], int):
            if not isinstance(nxt, list):
                raise ConfigError(f"{source}: {label}: expected a list at {here}, got {show(nxt)}")
            if path[k + 1] >= len(nxt):
                raise ConfigError(f"{source}: {label}: expected an index below {len(nxt)} "
                                  f"({here} has {len(nxt)} items), got {path[k + 1]}")
        elif not isinstance(nxt, dict):
            raise ConfigError(f"{source}: {label}: expected a mapping at {here}, got {show(nxt)}")
        cur[part] = nxt
        cur = nxt
    cur[path[-1]] = value


def apply(data: Any, items, source: str, top_keys, given: Given = CLI) -> tuple[dict, list]:
    """Apply `name=value` items (--set) to a copy of the raw document.

    Returns (document, [(key path, how messages name the item)]) for the messages of errors
    they cause."""
    doc = copy_document(data) if data is not None else {}
    if not isinstance(doc, dict):
        raise ConfigError(f"{source}: expected a mapping at the top level ({', '.join(top_keys)}), "
                          f"got {type(data).__name__}")
    touched = []
    for item in items:
        label = given.item(item)
        path, value = override_path(item, source, top_keys, label)
        set_path(doc, path, value, label, source)
        touched.append((path, label))
    return doc, touched


def apply_values(data: Any, values: dict, source: str, top_keys, given: Given = CLI) -> tuple[dict, list]:
    """Like apply, for {name: value} (Python values, not YAML text)."""
    doc = copy_document(data) if data is not None else {}
    touched = []
    for name, value in values.items():
        label = given.value(name, value)
        path, _ = override_path(f"{name}=", source, top_keys, label)
        set_path(doc, path, copy_document(value), label, source)
        touched.append((path, label))
    return doc, touched


def copy_document(v):
    """Copy the containers of a YAML document (not the scalars), keeping shared nodes shared."""
    memo: dict = {}

    def cp(x):
        if id(x) in memo:
            return memo[id(x)]
        if isinstance(x, dict):
            out = memo[id(x)] = {}
            out.update({k: cp(val) for k, val in x.items()})
            return out
        if isinstance(x, (list, tuple)):
            out = memo[id(x)] = []
            out.extend(cp(val) for val in x)
            return out
        if isinstance(x, np.ndarray):
            return [cp(val) for val in x.tolist()]
        if isinstance(x, np.generic):
            return x.item()
        return x
    return cp(v)
