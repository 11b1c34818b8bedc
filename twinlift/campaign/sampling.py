"""The samples of a campaign: a full-factorial grid, random or Latin-hypercube draws.

Each varied name is drawn by inverting its distribution's CDF at numbers u in (0, 1):
independent uniform numbers (method random) or one per stratum of [0, 1) in random order
(method lhs, Latin hypercube: n samples cover each of n equal-probability intervals of
every name exactly once). Each name draws from its own random stream, seeded by (seed,
its position in `vary`): the draws of a name do not change when names are added after it.

The samples are a list of {name: value} (Python numbers, strings or the YAML values of a
choice), in sample order; sample k of a grid is the k-th point of the product of the
axes, the first axis varying slowest.
"""

from __future__ import annotations

import copy
import itertools
import math

import numpy as np

from .spec import CampaignFile, Variable

#: u is kept this far inside (0, 1): the normal's inverse CDF at 1e-12 is -7.0 std
U_MARGIN = 1e-12


def unit_numbers(method: str, n: int, seed: int, index: int) -> np.ndarray:
    """The numbers in (0, 1) a varied name's values are drawn at.

    Parameters
    ----------
    method : {"random", "lhs"}
        Independent uniform numbers, or one in each of n equal strata in random order.
    n : int
        How many.
    seed : int
        The campaign's seed.
    index : int
        The name's position in `vary` (its own random stream: (seed, index)).

    Returns
    -------
    numpy.ndarray
        n numbers, kept U_MARGIN inside (0, 1).
    """
    rng = np.random.default_rng([int(seed), int(index)])
    if method == "lhs":
        u = (rng.permutation(n) + rng.random(n)) / n
    else:
        u = rng.random(n)
    return np.clip(u, U_MARGIN, 1.0 - U_MARGIN)


def _truncated(u: np.ndarray, cdf_lo: float, cdf_hi: float) -> np.ndarray:
    """u mapped into [cdf_lo, cdf_hi] (a truncated distribution's CDF range)."""
    return np.clip(cdf_lo + u * (cdf_hi - cdf_lo), U_MARGIN, 1.0 - U_MARGIN)


def transform(v: Variable, u: np.ndarray) -> list:
    """A varied name's values: its distribution's inverse CDF at u.

    Parameters
    ----------
    v : Variable
        The name and its distribution (twinlift.campaign.spec).
    u : numpy.ndarray
        Numbers in (0, 1), one per sample (unit_numbers).

    Returns
    -------
    list
        Python floats (normal, lognormal, uniform; rounded with `decimals`), ints
        (sequence) or copies of the given values (choice, constant).
    """
    from scipy.special import ndtr, ndtri
    n = len(u)
    d = v.distribution
    if d == "sequence":
        start = 0 if v.start is None else v.start
        step = 1 if v.step is None else v.step
        return [start + step * k for k in range(n)]
    if d == "constant":
        return [copy.deepcopy(v.value) for _ in range(n)]
    if d == "choice":
        w = np.ones(len(v.values)) if v.weights is None else np.asarray(v.weights, float)
        edges = np.cumsum(w) / np.sum(w)
        idx = np.minimum(np.searchsorted(edges, u, side="right"), len(v.values) - 1)
        return [copy.deepcopy(v.values[int(k)]) for k in idx]
    if d == "uniform":
        x = v.low + u * (v.high - v.low)
    elif d == "normal":
        m, s = float(v.mean), v.std_dev()
        if s == 0:
            x = np.full(n, m)
        else:
            lo = 0.0 if v.low is None else float(ndtr((v.low - m) / s))
            hi = 1.0 if v.high is None else float(ndtr((v.high - m) / s))
            x = m + s * ndtri(_truncated(u, lo, hi))
    else:  # lognormal: mean and std of the quantity itself
        m, s = float(v.mean), v.std_dev()
        if s == 0:
            x = np.full(n, m)
        else:
            sig = math.sqrt(math.log1p((s / m) ** 2))
            mu = math.log(m) - 0.5 * sig * sig
            lo = 0.0 if v.low is None or v.low <= 0 else float(ndtr((math.log(v.low) - mu) / sig))
            hi = 1.0 if v.high is None else float(ndtr((math.log(v.high) - mu) / sig))
            x = np.exp(mu + sig * ndtri(_truncated(u, lo, hi)))
    if v.low is not None and d != "uniform":  # the ends of a truncation, exactly
        x = np.maximum(x, v.low)
    if v.high is not None and d != "uniform":
        x = np.minimum(x, v.high)
    out = [float(a) for a in x]
    if v.decimals is not None:
        out = [round(a, v.decimals) for a in out]
    return out


def draw(spec: CampaignFile) -> list[dict]:
    """The campaign's samples.

    Parameters
    ----------
    spec : CampaignFile
        The validated campaign.

    Returns
    -------
    list of dict
        [{name: value}] in sample order: the grid's point (the first axis slowest), then
        the drawn names.
    """
    n = spec.size()
    points = list(itertools.product(*[a.values for a in spec.grid])) if spec.grid else None
    columns = {v.name: transform(v, unit_numbers(spec.method, n, spec.seed, k)) for k, v in enumerate(spec.vary)}
    out = []
    for i in range(n):
        d: dict = {}
        if points is not None:
            d.update({a.name: copy.deepcopy(x) for a, x in zip(spec.grid, points[i])})
        d.update({name: col[i] for name, col in columns.items()})
        out.append(d)
    return out
