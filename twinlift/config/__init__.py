"""Mission files: read (yamlio), override (overrides), validate (schema), explain (messages).

    cfg = config.load("examples/paper_mission.yaml", ["m4=850"])   # a validated MissionFile
    cfg = config.parse({"mission": {"end_time_s": 10}}, "<dict>")

Any problem raises ConfigError with one line: "<file>: <key path>: expected <what>, got
<value>", with "(--set NAME=VALUE)" after the file when an override caused it (or the
Python call that gave it, config.Given).
"""

from __future__ import annotations

from typing import Any

from ..errors import ConfigError
from . import overrides as _ov
from .overrides import CLI, Given
from .messages import validate
from .schema import (TOP_KEYS, Atmosphere, FlightPlan, Gust, MissionFile, Output, Segment, System, Trim,
                     Turbulence, Wind, merged_parameters)
from .yamlio import read_yaml, yaml_value

__all__ = ["ConfigError", "MissionFile", "FlightPlan", "System", "Trim", "Atmosphere", "Wind", "Gust",
           "Turbulence", "Segment", "Output", "TOP_KEYS", "load", "parse", "document", "merged_parameters",
           "read_yaml", "yaml_value", "override_path", "apply_overrides", "apply_values", "Given", "CLI"]


def parse(data: Any, source: str, touched=()) -> MissionFile:
    """Validate a mapping (the YAML document) into a MissionFile, or raise ConfigError.

    touched: (key path, the override as messages name it) pairs, named in the message of
    an error they touch (config.apply_overrides, config.apply_values)."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a mapping at the top level ({', '.join(TOP_KEYS)}), "
                          f"got {type(data).__name__}")
    return validate(MissionFile, data, source, touched)


def document(path) -> dict:
    """The raw YAML document of a mission file (a mapping), or ConfigError."""
    data = read_yaml(path)
    if data is not None and not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level ({', '.join(TOP_KEYS)}), "
                          f"got {type(data).__name__}")
    return data or {}


def override_path(item: str, source: str = "--set"):
    """`name=value` -> (key path, value) (see twinlift.config.overrides)."""
    return _ov.override_path(item, source, TOP_KEYS)


def apply_overrides(data: Any, items, source: str = "--set", given: Given = CLI):
    """(document with the `name=value` items applied, [(key path, the item as messages name
    it)]); given: how messages name them (the --set item, or a Python call: Given)."""
    return _ov.apply(data, items, source, TOP_KEYS, given)


def apply_values(data: Any, values: dict, source: str, given: Given = CLI):
    """(document with {name: value} applied, [(key path, the entry as messages name it)])."""
    return _ov.apply_values(data, values, source, TOP_KEYS, given)


def load(path, sets=()) -> MissionFile:
    """Read, override and validate a mission file (ConfigError on any problem)."""
    source = str(path)
    data = document(path)
    doc, touched = apply_overrides(data, list(sets or ()), source)
    return parse(doc, source, touched)
