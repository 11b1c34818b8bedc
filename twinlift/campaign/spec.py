"""The campaign file: which mission is flown, and what varies from sample to sample.

    mission: paper_mission.yaml      # the base mission (a path relative to the campaign file)
    samples: 200                     # Monte Carlo: this many samples of `vary`
    seed: 7                          # the random draws' seed
    method: random                   # random | lhs (Latin hypercube)
    vary:                            # one entry per varied name (the `--set` names)
      - {name: m4, distribution: normal, mean: 808, std_pct: 10}
      - {name: atmosphere.wind.speed_kt, distribution: uniform, low: 0, high: 30}
      - {name: atmosphere.turbulence.seed, distribution: sequence}
    grid:                            # or a full-factorial sweep (the first name varies slowest)
      - {name: m4, values: [600, 700, 800, 900]}
    set: {mission.end_time_s: 60}    # fixed overrides of every sample
    metrics: [overshoot_ft, ...]     # the key metrics of the table and the figures

Distributions (every number in the unit of the name it varies):
  normal     mean, std or std_pct (% of the mean); optional low, high (truncation)
  lognormal  mean, std or std_pct of the quantity itself (mean > 0); optional low, high
  uniform    low, high
  choice     values (any YAML values), optional weights (relative, >= 0)
  sequence   start (default 0), step (default 1): start + step * sample (integers: seeds)
  constant   value
`decimals` rounds a drawn number to that many decimals (readable tables). With a grid,
`samples` is not given (the grid's size is the number of samples) and `vary` entries are
drawn for each grid point.

Every problem raises ConfigError with one line, as for mission files: "<file>: <key path>:
expected ..., got ..." (twinlift.config.messages).
"""

from __future__ import annotations

import math
from typing import Any, Literal, Optional

from pydantic import Field, field_validator, model_validator

from ..config.messages import At, validate
from ..config.schema import Int, Number, _Strict
from ..config.yamlio import read_yaml, show
from ..errors import ConfigError, suggest

MAX_SAMPLES = 100_000       # samples of one campaign (the journal holds one line each)
MAX_NAMES = 200             # varied names
MAX_VALUES = 10_000         # values of one grid axis or one choice

DISTRIBUTIONS = ("normal", "lognormal", "uniform", "choice", "sequence", "constant")
#: the keys each distribution takes (beside name, distribution and decimals) and those it needs
TAKES = {"normal": ({"mean", "std", "std_pct", "low", "high"}, ("mean",)),
         "lognormal": ({"mean", "std", "std_pct", "low", "high"}, ("mean",)),
         "uniform": ({"low", "high"}, ("low", "high")),
         "choice": ({"values", "weights"}, ("values",)),
         "sequence": ({"start", "step"}, ()),
         "constant": ({"value"}, ("value",))}
_OPTIONAL_KEYS = ("mean", "std", "std_pct", "low", "high", "values", "weights", "start", "step", "value")


def check_name(name: str) -> str:
    """An override name as `--set` takes it: a multibody parameter (m1 ... g), `rho`, a
    top-level section or a dotted key path (checked in full when the samples are validated)."""
    from .. import signals
    from ..config.overrides import SHORTHANDS
    from ..config.schema import TOP_KEYS
    name = name.strip()
    params = list(signals.PARAMS)
    if name in params or name in SHORTHANDS or name in TOP_KEYS or "." in name:
        return name
    raise ValueError(f"unknown name {show(name)}{suggest(name, params + list(SHORTHANDS))}; expected a "
                     "parameter (m1 ... g), rho, or a key path such as atmosphere.wind.speed_kt")


class Variable(_Strict):
    """One varied name and how its values are drawn (see the module docstring)."""

    name: str = Field(min_length=1, max_length=500)
    distribution: Literal["normal", "lognormal", "uniform", "choice", "sequence", "constant"]
    mean: Optional[Number] = None
    std: Optional[Number] = Field(None, ge=0)
    std_pct: Optional[Number] = Field(None, ge=0, le=1000)
    low: Optional[Number] = None
    high: Optional[Number] = None
    values: Optional[list[Any]] = Field(None, min_length=1, max_length=MAX_VALUES)
    weights: Optional[list[Number]] = None
    start: Optional[Int] = None
    step: Optional[Int] = None
    value: Any = None
    decimals: Optional[Int] = Field(None, ge=0, le=15)

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return check_name(v)

    @model_validator(mode="after")
    def _fits(self):
        d = self.distribution
        takes, needs = TAKES[d]
        given = {k for k in _OPTIONAL_KEYS if k in self.model_fields_set}
        for k in sorted(given - takes):
            raise At((k,), f"not used by distribution {d!r} (it takes {', '.join(sorted(takes)) or 'nothing'})")
        for k in needs:
            if k not in given or (k != "value" and getattr(self, k) is None):
                raise At((k,), f"missing (required by distribution {d!r})")
        if d in ("normal", "lognormal"):
            if (self.std is None) == (self.std_pct is None):
                raise At((), f"expected std or std_pct (one of them) with distribution {d!r}")
            if d == "lognormal" and self.mean <= 0:
                raise At(("mean",), f"expected a number > 0 (a lognormal quantity is positive), got {show(self.mean)}")
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise At(("high",), f"expected a number > low = {show(self.low)}, got {show(self.high)}")
        if d in ("normal", "lognormal") and self.std_dev() > 0:
            lo = -math.inf if self.low is None else self.low
            hi = math.inf if self.high is None else self.high
            if d == "lognormal" and hi <= 0:
                raise At(("high",), f"expected a number > 0 (a lognormal quantity is positive), got {show(hi)}")
            if not lo <= self.mean <= hi:
                raise At(("mean",), f"expected the mean within [low, high] = [{show(lo)}, {show(hi)}], "
                                    f"got {show(self.mean)}")
        if self.weights is not None:
            if len(self.weights) != len(self.values):
                raise At(("weights",), f"expected {len(self.values)} numbers (one per value), got {len(self.weights)}")
            if any(w < 0 for w in self.weights) or sum(self.weights) <= 0:
                raise At(("weights",), "expected numbers >= 0 with a positive sum")
        if self.decimals is not None and d in ("choice", "sequence", "constant"):
            raise At(("decimals",), f"not used by distribution {d!r} (its values are used as given)")
        return self

    def std_dev(self) -> float:
        """The standard deviation (the name's unit): std, or std_pct % of |mean|."""
        if self.std is not None:
            return float(self.std)
        return abs(float(self.mean)) * float(self.std_pct) / 100.0


class GridAxis(_Strict):
    """One axis of a full-factorial sweep: a name and its values."""

    name: str = Field(min_length=1, max_length=500)
    values: list[Any] = Field(min_length=1, max_length=MAX_VALUES)

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return check_name(v)


class CampaignFile(_Strict):
    """A campaign file (see the module docstring)."""

    mission: str = Field(min_length=1, max_length=4096)
    description: Optional[str] = Field(None, max_length=4096)
    samples: Optional[Int] = Field(None, ge=1, le=MAX_SAMPLES)
    seed: Int = Field(0, ge=0, le=2**63 - 1)
    method: Literal["random", "lhs"] = "random"
    vary: list[Variable] = Field(default_factory=list, max_length=MAX_NAMES)
    grid: list[GridAxis] = Field(default_factory=list, max_length=MAX_NAMES)
    set: dict[str, Any] = Field(default_factory=dict)
    metrics: Optional[list[str]] = Field(None, max_length=MAX_NAMES)

    @model_validator(mode="after")
    def _shape(self):
        if self.grid:
            if self.samples is not None:
                raise At(("samples",), "not used with grid (the number of samples is the product of the "
                                       "grid's value counts)")
            n = math.prod(len(a.values) for a in self.grid)
            if n > MAX_SAMPLES:
                raise At(("grid",), f"expected at most {MAX_SAMPLES:,} grid points, got {n:,}")
        elif self.samples is None:
            raise At(("samples",), "missing (required); expected the number of samples (an integer >= 1), "
                                   "or give a grid (a full sweep)")
        seen: dict[str, str] = {}
        where = [("grid", k, a.name) for k, a in enumerate(self.grid)]
        where += [("vary", k, v.name) for k, v in enumerate(self.vary)]
        where += [("set", name, None) for name in self.set]
        for sect, k, name in where:
            key = name if name is not None else k
            here = f"{sect}[{k}]" if isinstance(k, int) else f"set.{k}"
            if name is None:
                try:
                    check_name(str(k))
                except ValueError as exc:
                    raise At((sect, k), str(exc)) from None
            if key in seen:
                loc = (sect, k, "name") if isinstance(k, int) else (sect, k)
                raise At(loc, f"{show(key)} is given twice (also at {seen[key]}); each name may vary once")
            seen[key] = here
        return self

    def names(self) -> list[str]:
        """The names that vary from sample to sample: the grid's, then vary's."""
        return [a.name for a in self.grid] + [v.name for v in self.vary]

    def size(self) -> int:
        """The number of samples."""
        return math.prod(len(a.values) for a in self.grid) if self.grid else int(self.samples)



def parse(data: Any, source: str) -> CampaignFile:
    """Validate a campaign document (a mapping) into a CampaignFile, or raise ConfigError."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a mapping at the top level (mission, samples, vary, grid, ...), "
                          f"got {type(data).__name__ if data is not None else 'an empty file'}")
    return validate(CampaignFile, data, source)


def load(path) -> tuple[CampaignFile, dict]:
    """(the validated campaign, its raw document) of a campaign file, or ConfigError."""
    doc = read_yaml(path)
    return parse(doc, str(path)), doc
