"""Physical parameters of the multibody model: names, defaults with sources, packing.

The names (m1 ... g) are a user contract; their order in the parameter vector of the
generated functions is the one recorded in generated/manifest.json (twinlift.signals.PARAMS).
Defaults and their sources live in twinlift/data/parameters.yaml.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from .. import signals
from ..io import tables
from ..errors import UnknownNameError, suggest

RESOURCE = "twinlift:data/parameters.yaml"
ELASTIC_ONLY = signals.ELASTIC_ONLY


def defaults() -> dict[str, float]:
    """Default value of every parameter (paper Table 1, TM-85890, engineering choices)."""
    return tables.values(RESOURCE)


def describe(name: str) -> dict:
    """{'value', 'unit', 'source'} of one parameter."""
    return tables.read(RESOURCE)[name]


def names() -> list[str]:
    return list(signals.PARAMS)


#: where each parameter may lie: outside these ranges the model has no meaning (a massless
#: load, a 1e300-ft attachment offset) and the trim or the flight would fail in ways that
#: do not name the input. Engineering choices, far wider than any real twin lift.
RANGES = {
    "m": (1.0, 1e5, "slug: a 32-lb to a 3.2-million-lb body"),
    "I": (1.0, 1e8, "slug ft^2"),
    "Ixz": (-1e7, 1e7, "slug ft^2"),
    "h": (0.0, 100.0, "ft"),
    "L": (1.0, 1000.0, "ft"),
    "l": (0.0, 200.0, "ft"),
    "lc": (1.0, 1000.0, "ft: a cable"),
    "k": (0.0, 1e10, "lb/ft"),
    "c": (0.0, 1e8, "lb s/ft"),
    "g": (0.0, 100.0, "ft/s^2: 0 for studies without gravity"),
}


def _range_of(name: str):
    if name.startswith("Ixz"):
        return RANGES["Ixz"]
    if name[:1] == "I":
        return RANGES["I"]
    if name in ("h1", "h2"):
        return RANGES["h"]
    if name in ("L", "l", "g"):
        return RANGES[name]
    if name[:1] == "l" and name[1:].isdigit():
        return RANGES["lc"]
    return RANGES[name[:1]]


def rule(name: str):
    """The range (lo, hi, words) a parameter must lie in (RANGES)."""
    return _range_of(name)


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


def range_text(name: str) -> str:
    lo, hi, words = rule(name)
    return f"expected a number from {lo:g} to {hi:g} ({words})"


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
