"""Physical parameters of the multibody model: names, defaults with sources, packing.

The names (m1 ... g) are a user contract; their order in the parameter vector of the
generated functions is the one recorded in generated/manifest.json (twinlift.signals.PARAMS).
Defaults and their sources live in twinlift/data/parameters.yaml.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from .. import signals, vocabulary
from ..io import tables
from ..errors import UnknownNameError, suggest

RESOURCE = vocabulary.TABLES["parameters"]
ELASTIC_ONLY = signals.ELASTIC_ONLY


def defaults() -> dict[str, float]:
    """Default value of every parameter (paper Table 1, TM-85890, engineering choices)."""
    return tables.values(RESOURCE)


def describe(name: str) -> dict:
    """{'value', 'unit', 'source'} of one parameter."""
    return tables.read(RESOURCE)[name]


def names() -> list[str]:
    return list(signals.PARAMS)


#: where each parameter may lie, and the rule that picks a parameter's family: defined in
#: twinlift.vocabulary (light: the mission file's schema checks them without the model)
RANGES = vocabulary.PARAM_RANGES
rule = vocabulary.param_rule
range_text = vocabulary.param_range_text


def check(name: str, value) -> float:
    """value as a float, or ConfigError if it is not a finite real number in its range."""
    from ..errors import ConfigError
    if isinstance(value, (complex, np.complexfloating)) or isinstance(value, bool):
        raise ConfigError(f"parameter {name}: expected a real number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"parameter {name}: expected a number, got {value!r}") from None
    lo, hi, words = rule(name)
    if not (np.isfinite(v) and lo <= v <= hi):
        raise ConfigError(f"parameter {name}: {range_text(name)}, got {v:g}")
    return v


def vector(params: Mapping[str, float], cables: str = "inelastic") -> np.ndarray:
    """Pack a mapping of parameter names into the vector order of the generated functions.

    Every name is required, except k1..k4 and c1..c4 for inelastic cables (not used
    there and are set to NaN so that any accidental use would show). Each value is
    checked (check()): a real, finite number in its range.
    """
    order = signals.PARAMS
    if not isinstance(params, Mapping):
        from ..errors import ConfigError
        raise ConfigError(f"parameters: expected a mapping of names (twinlift.model.params.defaults()), "
                          f"got {type(params).__name__}")
    for k in params:
        if k not in order:
            raise UnknownNameError(f"unknown parameter {k!r}{suggest(k, order)}")
    out = np.empty(len(order))
    missing = []
    for i, k in enumerate(order):
        if k in params:
            out[i] = check(k, params[k])
        elif cables == "inelastic" and k in ELASTIC_ONLY:
            out[i] = np.nan
        else:
            missing.append(k)
    if missing:
        raise UnknownNameError(f"missing parameters: {', '.join(missing)} "
                               "(start from twinlift.model.params.defaults())")
    return out
