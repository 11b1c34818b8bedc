"""Atmosphere for the twin lift: steady wind with shear, discrete gusts, Dryden turbulence.

Pure numpy/scipy; no other part of the package is imported. Formulas, sources and tests are in
``docs/atmosphere.md``.

Conventions (the project's):

* units ft, s, ft/s; angles in radians (callers convert degrees);
* inertial axes x north, y east, z DOWN; heights are up, ``height = -z``, the ground is z = 0;
* a "from" angle is measured from the inertial x axis toward y (clockwise seen from above, the
  meteorological "from north" convention); a wind of speed W from angle chi has the inertial air
  velocity ``W_air = -W (cos chi, sin chi, 0)``.

What is modelled (MIL-F-8785C low-altitude forms, as reported in
``/work/shared/reference/atmosphere-and-envelope.md`` sections 1-2):

* steady wind, uniform or with the logarithmic low-altitude profile (``steady_wind``);
* Dryden scale lengths and intensities below 1000 ft (``dryden_parameters``), the one-sided
  spatial spectra (``psd_longitudinal``, ``psd_transverse``) and their forming filters, sampled
  exactly on a uniform grid of a path coordinate (``discrete_filter``, ``TurbulenceRecord``);
* the 1-cosine discrete gust (``gust_profile``, ``Gust``);
* the air velocity of a whole mission at several points (``air_velocity``, ``AtmosphereSpec``),
  with a frozen-field treatment of hover (the engineering choice ``min_convection_fps``).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

__all__ = [
    "KT_TO_FPS",
    "INTENSITY_W20_KT",
    "Z0_CATEGORY_C_FT",
    "Z0_OTHER_FT",
    "SHEAR_HEIGHT_RANGE_FT",
    "DRYDEN_HEIGHT_RANGE_FT",
    "DEFAULT_DS_FT",
    "DEFAULT_MIN_CONVECTION_FPS",
    "wind_direction",
    "shear_factor",
    "steady_wind",
    "DrydenParameters",
    "dryden_parameters",
    "psd_longitudinal",
    "psd_transverse",
    "continuous_filter",
    "DiscreteFilter",
    "discrete_filter",
    "TurbulenceRecord",
    "gust_profile",
    "Gust",
    "TurbulenceSpec",
    "AtmosphereSpec",
    "AirVelocity",
    "mean_wind",
    "air_velocity",
    "AirMass",
]

#: 1 knot in ft/s, exact (1 kt = 1852 m/h, 1 ft = 0.3048 m)
KT_TO_FPS = 1852.0 / (0.3048 * 3600.0)

#: MIL-F-8785C low-altitude turbulence levels as the wind at 20 ft, W20 (knots)
INTENSITY_W20_KT = MappingProxyType({"light": 15.0, "moderate": 30.0, "severe": 45.0})

#: surface roughness of the log profile: Category C (terminal flight phases), other phases (ft)
Z0_CATEGORY_C_FT = 0.15
Z0_OTHER_FT = 2.0

#: heights to which the log shear profile clamps h (ft). 3 and 1000 ft are the validity range the
#: standard gives; clamping instead of failing outside it is an engineering choice.
SHEAR_HEIGHT_RANGE_FT = (3.0, 1000.0)

#: heights to which the low-altitude Dryden parameters clamp h (ft)
DRYDEN_HEIGHT_RANGE_FT = (10.0, 1000.0)

#: default grid spacing of a turbulence record (ft)
DEFAULT_DS_FT = 0.5

#: default floor of the speed at which the frozen field passes the formation (ft/s). ENGINEERING
#: CHOICE, no source gives a value (see ``air_velocity``).
DEFAULT_MIN_CONVECTION_FPS = 10.0

_SHEARS = ("none", "log")
_KINDS = ("longitudinal", "transverse")


# --------------------------------------------------------------------------- validation helpers


def cumulative_trapezoid(y, x) -> np.ndarray:
    """The running trapezoid integral of y over x from 0 (1-D), the same operations in the
    same order as ``scipy.integrate.cumulative_trapezoid(y, x, initial=0)`` (so the same
    floats; tests/test_atmosphere.py compares them), without importing scipy.integrate
    (about 0.5 s) into every mission: scipy is imported only where turbulence needs it."""
    y = np.asarray(y, float)
    d = np.diff(np.asarray(x, float))
    return np.concatenate(([0.0], np.cumsum(d * (y[1:] + y[:-1]) / 2.0)))


def _scalar(name, value, *, lo=None, lo_strict=False, hi=None, hi_strict=False, allow_none=False):
    """A finite float, optionally bounded; ValueError naming ``name`` otherwise."""
    if value is None and allow_none:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.ndarray)):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    arr = np.asarray(value)
    if arr.shape != ():
        raise ValueError(f"{name} must be a scalar, got shape {arr.shape}")
    v = float(arr)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v!r}")
    if lo is not None and (v <= lo if lo_strict else v < lo):
        raise ValueError(f"{name} must be {'>' if lo_strict else '>='} {lo:g}, got {v!r}")
    if hi is not None and (v >= hi if hi_strict else v > hi):
        raise ValueError(f"{name} must be {'<' if hi_strict else '<='} {hi:g}, got {v!r}")
    return v


def _array(name, value, *, last=None, ndim=None):
    """A finite float array; ``last`` fixes the last dimension, ``ndim`` the number of axes."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of real numbers") from None
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{name} must have {ndim} dimension(s), got shape {arr.shape}")
    if last is not None and (arr.ndim == 0 or arr.shape[-1] != last):
        raise ValueError(f"{name} must have shape (..., {last}), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must contain only finite values")
    return arr


def _float_out(x):
    """Return a Python float for 0-d results, the array otherwise."""
    return float(x) if np.ndim(x) == 0 else x


# --------------------------------------------------------------------------- steady wind, shear


def wind_direction(from_rad):
    """Unit vector (3,) along which a wind from ``from_rad`` blows: ``-(cos, sin, 0)``."""
    chi = _scalar("from_rad", from_rad)
    return np.array([-math.cos(chi), -math.sin(chi), 0.0])


def shear_factor(height_ft, shear="none", z0_ft=Z0_OTHER_FT):
    """Ratio u(h)/W20 of the mean-wind profile at heights ``height_ft`` (ft, up).

    ``shear="none"``: 1 everywhere. ``shear="log"`` (MIL-F-8785C low altitude):
    ``ln(h/z0) / ln(20/z0)`` with h clamped to ``SHEAR_HEIGHT_RANGE_FT`` = [3, 1000] ft (the clamp
    is an engineering choice: the standard states the law for 3 < h < 1000 ft only).
    ``z0_ft`` = 0.15 ft (Category C, terminal phases) or 2.0 ft (other phases); 0 < z0 < 3 ft.
    """
    if shear not in _SHEARS:
        raise ValueError(f"shear must be one of {_SHEARS}, got {shear!r}")
    h = _array("height_ft", height_ft)
    if shear == "none":
        return _float_out(np.ones_like(h))
    z0 = _scalar("z0_ft", z0_ft, lo=0.0, lo_strict=True, hi=SHEAR_HEIGHT_RANGE_FT[0], hi_strict=True)
    hc = np.clip(h, *SHEAR_HEIGHT_RANGE_FT)
    return _float_out(np.log(hc / z0) / math.log(20.0 / z0))


def steady_wind(points, speed_fps, from_rad, shear="none", z0_ft=Z0_OTHER_FT):
    """Inertial air velocity (..., 3) of the steady wind at ``points`` (..., 3), NED ft.

    ``speed_fps`` >= 0 is the uniform speed (``shear="none"``) or W20, the wind at 20 ft
    (``shear="log"``, see ``shear_factor``; the height of a point is ``-z``). ``from_rad`` is the
    direction the wind comes from; the velocity is ``-u(h) (cos from, sin from, 0)``.
    """
    pts = _array("points", points, last=3)
    W = _scalar("speed_fps", speed_fps, lo=0.0)
    d = wind_direction(from_rad)
    f = np.asarray(shear_factor(-pts[..., 2], shear, z0_ft))
    return (W * f)[..., None] * d


# --------------------------------------------------------------------------- Dryden parameters, PSD


class DrydenParameters(NamedTuple):
    """MIL-F-8785C low-altitude Dryden intensities (ft/s) and scale lengths (ft)."""

    sigma_u: float
    sigma_v: float
    sigma_w: float
    L_u: float
    L_v: float
    L_w: float


def dryden_parameters(height_ft, W20_fps):
    """Low-altitude Dryden parameters (MIL-F-8785C forms, 8785C lengths, not MIL-HDBK-1797's).

    With h = height_ft clamped to [10, 1000] ft and W20 = W20_fps (mean wind at 20 ft, ft/s):
    ``L_u = L_v = h / (0.177 + 0.000823 h)**1.2``, ``L_w = h``, ``sigma_w = 0.1 W20``,
    ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)**0.4``. Returns a ``DrydenParameters``
    (a tuple ``(sigma_u, sigma_v, sigma_w, L_u, L_v, L_w)``); arrays in, arrays out.
    For the standard levels use ``INTENSITY_W20_KT[level] * KT_TO_FPS``.
    """
    h = np.clip(_array("height_ft", height_ft), *DRYDEN_HEIGHT_RANGE_FT)
    W20 = _array("W20_fps", W20_fps)
    if np.any(W20 < 0):
        raise ValueError("W20_fps must be >= 0")
    q = 0.177 + 0.000823 * h
    L_u = h / q**1.2
    sigma_w = 0.1 * W20 * np.ones_like(h)
    sigma_u = sigma_w / q**0.4
    out = (sigma_u, sigma_u.copy(), sigma_w, L_u, L_u.copy(), h * np.ones_like(W20))
    return DrydenParameters(*(_float_out(x) for x in out))


def _psd_args(Omega, sigma, L):
    Om = _array("Omega", Omega)
    s = _scalar("sigma", sigma, lo=0.0)
    length = _scalar("L", L, lo=0.0, lo_strict=True)
    return Om, s, length


def psd_longitudinal(Omega, sigma, L):
    """One-sided spatial PSD of u_g, ``sigma^2 (2L/pi) / (1 + (L Omega)^2)`` (ft^2/s^2 per rad/ft).

    Omega is the spatial frequency (rad/ft); the integral over [0, inf) is sigma^2.
    """
    Om, s, length = _psd_args(Omega, sigma, L)
    return _float_out(s**2 * (2.0 * length / math.pi) / (1.0 + (length * Om) ** 2))


def psd_transverse(Omega, sigma, L):
    """One-sided spatial PSD of v_g or w_g (MIL-F-8785C form, 8785C length L).

    ``sigma^2 (L/pi) (1 + 3 (L Omega)^2) / (1 + (L Omega)^2)^2``; integral over [0, inf) = sigma^2.
    """
    Om, s, length = _psd_args(Omega, sigma, L)
    x2 = (length * Om) ** 2
    return _float_out(s**2 * (length / math.pi) * (1.0 + 3.0 * x2) / (1.0 + x2) ** 2)


# --------------------------------------------------------------------------- forming filters

_SQ3 = math.sqrt(3.0)
_SQ2 = math.sqrt(2.0)


def continuous_filter(kind, L):
    """Spatial forming filter (A, B, C) of unit intensity, states scaled to unit covariance.

    ``dx/ds = A x + B n(s)``, ``y = C x``, n unit-intensity white noise in s
    (E[n(s) n(s')] = delta(s - s'), one-sided PSD 1/pi per rad/ft), so the one-sided PSD of y is
    ``|C (j Omega - A)^-1 B|^2 / pi`` = ``psd_*(Omega, 1, L)``, and the stationary covariance of x
    is the identity (var y = 1). Multiply y by sigma.

    * ``"longitudinal"``: ``A = -1/L``, ``B = sqrt(2/L)``, ``C = 1`` (H = sqrt(2L)/(1 + L p)).
    * ``"transverse"``: ``(1 + sqrt(3) L p)/(1 + L p)^2`` in controllable form with the states
      doubled: ``A = [[0, 1], [-1, -2]]/L``, ``B = [0, 2]/sqrt(L)``, ``C = [1/2, sqrt(3)/2]``.
    """
    if kind not in _KINDS:
        raise ValueError(f"kind must be one of {_KINDS}, got {kind!r}")
    length = _scalar("L", L, lo=0.0, lo_strict=True)
    if kind == "longitudinal":
        return (np.array([[-1.0 / length]]), np.array([[math.sqrt(2.0 / length)]]), np.array([1.0]))
    A = np.array([[0.0, 1.0], [-1.0, -2.0]]) / length
    B = np.array([[0.0], [2.0]]) / math.sqrt(length)
    return A, B, np.array([0.5, 0.5 * _SQ3])


# orthonormal bases that make the filter's A upper triangular (real Schur form). The transverse A
# has the double eigenvalue -1/L with eigenvector (1, -1)/sqrt(2); in the basis Z the exact
# transition matrix is exp(-h) [[1, 2h], [0, 1]] (h = ds/L).
_SCHUR_BASIS = {
    "longitudinal": np.array([[1.0]]),
    "transverse": np.array([[1.0, 1.0], [-1.0, 1.0]]) / _SQ2,
}


@dataclass(frozen=True, eq=False)
class DiscreteFilter:
    """Exact discretisation of a unit forming filter on a grid of spacing ds.

    ``x[k+1] = Phi x[k] + G eta[k]``, ``eta ~ N(0, I)``, ``y[k] = C x[k]`` (times sigma);
    ``Phi = expm(A ds)``, ``Qd = integral_0^ds expm(A r) B B^T expm(A^T r) dr`` (Van Loan),
    ``G = cholesky(Qd)`` (lower). ``Z`` is an orthonormal basis in which Phi is upper triangular
    (used by the recurrence). The stationary covariance of x is the identity.
    """

    kind: str
    L: float
    ds: float
    Phi: np.ndarray
    Qd: np.ndarray
    G: np.ndarray
    C: np.ndarray
    Z: np.ndarray


def _van_loan(A, B, h):
    """(Phi, Qd) of dx = A x dt + B dW over a step h (Van Loan 1978)."""
    from scipy.linalg import expm
    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -A
    M[:n, n:] = B @ B.T
    M[n:, n:] = A.T
    E = expm(M * h)
    Phi = E[n:, n:].T
    Qd = Phi @ E[:n, n:]
    return Phi, 0.5 * (Qd + Qd.T)


def discrete_filter(kind, L, ds=DEFAULT_DS_FT):
    """``DiscreteFilter`` of ``continuous_filter(kind, L)`` for grid spacing ``ds`` (ft), exact."""
    from scipy.linalg import cholesky
    A, B, C = continuous_filter(kind, L)
    h = _scalar("ds", ds, lo=0.0, lo_strict=True)
    Phi, Qd = _van_loan(A, B, h)
    G = cholesky(Qd, lower=True)
    for a in (Phi, Qd, G):
        a.setflags(write=False)
    return DiscreteFilter(kind, float(L), h, Phi, Qd, G, C, _SCHUR_BASIS[kind])


def _propagate(Phi: np.ndarray, G: np.ndarray, x0: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """States x[0..m] of x[k+1] = Phi x[k] + G eta[k] from x0 (eta: (m, nx)), vectorised: in
    an orthonormal basis Z where T = Z^T Phi Z is upper triangular (real Schur form; the
    filters' eigenvalues are real), one first-order ``lfilter`` pass per state, last first."""
    from scipy.linalg import schur
    from scipy.signal import lfilter
    nx = Phi.shape[0]
    T, Z = schur(Phi, output="real")
    wy = eta @ (Z.T @ G).T
    y0 = Z.T @ x0
    m = eta.shape[0]
    y = np.empty((m + 1, nx))
    for i in range(nx - 1, -1, -1):
        drive = wy[:, i].copy()
        for j in range(i + 1, nx):
            drive += T[i, j] * y[:-1, j]
        y[:, i] = lfilter([1.0], [1.0, -T[i, i]], np.concatenate(([y0[i]], drive)))
    return y @ Z.T


def _simulate(filt: DiscreteFilter, n: int, rng: np.random.Generator) -> np.ndarray:
    """n samples of y = C x of a stationary run of ``filt`` (unit sigma).

    Draw order: the initial state x[0] ~ N(0, I) (the stationary distribution), then eta[0..n-2],
    row by row, so a longer record starts with the same samples."""
    nx = filt.Phi.shape[0]
    x0 = rng.standard_normal(nx)
    eta = rng.standard_normal((n - 1, nx))
    return _propagate(filt.Phi, filt.G, x0, eta) @ filt.C


def _simulate_both_ways(filt: DiscreteFilter, k_lo: int, k_hi: int, fwd: np.random.Generator,
                        bwd: np.random.Generator) -> np.ndarray:
    """Samples y[k], k = k_lo .. k_hi (k_lo <= 0 <= k_hi), of one stationary realisation
    anchored at k = 0: x[0] and the forward steps from ``fwd`` (exactly as ``_simulate``),
    the steps toward negative k from ``bwd`` with the reversed-time model of the same
    process, x[k-1] = Phi^T x[k] + G_b xi, G_b G_b^T = I - Phi^T Phi (the stationary
    covariance is the identity). A record's values at a given s thus do not depend on the
    span asked for."""
    from scipy.linalg import cholesky
    nx = filt.Phi.shape[0]
    x0 = fwd.standard_normal(nx)
    ahead = _propagate(filt.Phi, filt.G, x0, fwd.standard_normal((k_hi, nx)))
    if k_lo == 0:
        return ahead @ filt.C
    Qb = np.eye(nx) - filt.Phi.T @ filt.Phi
    Gb = cholesky(0.5 * (Qb + Qb.T), lower=True)
    behind = _propagate(filt.Phi.T, Gb, x0, bwd.standard_normal((-k_lo, nx)))
    return np.concatenate([behind[:0:-1], ahead]) @ filt.C


def _is_seed_int(s):
    return isinstance(s, (numbers.Integral, np.integer)) and not isinstance(s, (bool, np.bool_))


def _component_seeds(seed):
    """Three SeedSequences (u, v, w) from an int seed (spawned) or a sequence of three."""
    if _is_seed_int(seed):
        if seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        return tuple(np.random.SeedSequence(int(seed)).spawn(3))
    if isinstance(seed, (tuple, list)) and len(seed) == 3:
        out = []
        for s in seed:
            if isinstance(s, np.random.SeedSequence):
                out.append(s)
            elif _is_seed_int(s) and s >= 0:
                out.append(np.random.SeedSequence(int(s)))
            else:
                raise ValueError(f"seed entries must be non-negative integers or SeedSequence, got {s!r}")
        return tuple(out)
    raise ValueError(f"seed must be a non-negative integer or a sequence of three, got {seed!r}")


@dataclass(frozen=True)
class TurbulenceRecord:
    """A frozen Dryden record (u_g, v_g, w_g) along a path coordinate s (ft).

    The three components are sampled exactly (``discrete_filter``) on the grid ``k ds`` anchored
    at s = 0 and reaching over [s_min, s_max] (after construction ``s_min`` is the grid's first
    point): one stationary realisation whose value at a given s depends only on the seed, not
    on the span asked for (forward from s = 0 with one stream, backward with another). ``seed``: an int (``SeedSequence(seed).spawn(3)`` gives u, v, w their
    own streams) or a sequence of three ints / SeedSequences (one per component), so changing one
    component's stream leaves the others bit-identical. The record is linear in the sigmas (the
    noise does not depend on them). ``record(s)`` interpolates linearly; s outside the grid raises.
    """

    sigma_u: float
    sigma_v: float
    sigma_w: float
    L_u: float
    L_v: float
    L_w: float
    s_min: float
    s_max: float
    seed: object = 0
    ds: float = DEFAULT_DS_FT
    values: np.ndarray = field(init=False, repr=False, compare=False)
    n: int = field(init=False)

    def __post_init__(self):
        for name in ("sigma_u", "sigma_v", "sigma_w"):
            object.__setattr__(self, name, _scalar(name, getattr(self, name), lo=0.0))
        for name in ("L_u", "L_v", "L_w", "ds"):
            object.__setattr__(self, name, _scalar(name, getattr(self, name), lo=0.0, lo_strict=True))
        s_min = _scalar("s_min", self.s_min)
        s_max = _scalar("s_max", self.s_max)
        if s_max <= s_min:
            raise ValueError(f"s_max must be > s_min, got s_min={s_min!r}, s_max={s_max!r}")
        object.__setattr__(self, "s_min", s_min)
        object.__setattr__(self, "s_max", s_max)
        k_lo = min(0, int(math.floor(s_min / self.ds + 1e-9)))
        k_hi = max(0, int(math.ceil(s_max / self.ds - 1e-9)))
        n = k_hi - k_lo + 1
        if n > 50_000_000:
            raise ValueError(f"the record needs {n} grid points at ds={self.ds} (from s = 0 to its span), "
                             "more than 5e7")
        seeds = _component_seeds(self.seed)
        out = np.empty((n, 3))
        specs = (("longitudinal", self.L_u, self.sigma_u), ("transverse", self.L_v, self.sigma_v),
                 ("transverse", self.L_w, self.sigma_w))
        for c, ((kind, L, sig), ss) in enumerate(zip(specs, seeds)):
            back = np.random.SeedSequence(ss.entropy, spawn_key=(*ss.spawn_key, 2**31))
            out[:, c] = sig * _simulate_both_ways(discrete_filter(kind, L, self.ds), k_lo, k_hi,
                                                  np.random.default_rng(ss), np.random.default_rng(back))
        object.__setattr__(self, "s_min", k_lo * self.ds)
        out.setflags(write=False)
        object.__setattr__(self, "values", out)
        object.__setattr__(self, "n", n)

    @property
    def s(self) -> np.ndarray:
        """The grid (n,), ft."""
        return self.s_min + self.ds * np.arange(self.n)

    def __call__(self, s) -> np.ndarray:
        """(..., 3) components (u_g, v_g, w_g) at path coordinates ``s`` (...), linear interpolation."""
        q = (_array("s", s) - self.s_min) / self.ds
        if q.size and (q.min() < -1e-9 or q.max() > self.n - 1 + 1e-9):
            raise ValueError(f"s must lie in the record's span [{self.s_min:g}, "
                             f"{self.s_min + (self.n - 1) * self.ds:g}] ft")
        q = np.clip(q, 0.0, self.n - 1)
        i = np.minimum(q.astype(np.intp), self.n - 2) if self.n > 1 else np.zeros(q.shape, np.intp)
        f = (q - i)[..., None]
        v = self.values
        if self.n == 1:
            return np.broadcast_to(v[0], q.shape + (3,)).copy()
        return v[i] * (1.0 - f) + v[i + 1] * f


# --------------------------------------------------------------------------- discrete gusts


def gust_profile(x_ft, amplitude_fps, length_ft, hold_ft=None):
    """MIL-F-8785C 1-cosine gust magnitude at distances ``x_ft`` travelled into the gust.

    0 for x < 0; ``(A/2)(1 - cos(pi x / d))`` for 0 <= x <= d; A for x > d (d = ``length_ft``, the
    length over which the gust builds up; A = ``amplitude_fps``). ``hold_ft`` (not in the standard,
    None = hold A forever): after holding A over hold_ft the gust decays with the mirror-image
    1-cosine over d, ``(A/2)(1 + cos(pi (x - d - hold) / d))``, and is 0 beyond ``2 d + hold``.
    """
    x = _array("x_ft", x_ft)
    A = _scalar("amplitude_fps", amplitude_fps)
    d = _scalar("length_ft", length_ft, lo=0.0, lo_strict=True)
    hold = _scalar("hold_ft", hold_ft, lo=0.0, allow_none=True)

    def ramp(xi):
        return 0.5 * (1.0 - np.cos(math.pi * np.clip(xi, 0.0, 1.0)))

    out = ramp(x / d)
    if hold is not None:
        out = out - ramp((x - d - hold) / d)
    return _float_out(A * out)


@dataclass(frozen=True)
class Gust:
    """A discrete 1-cosine gust front (see ``gust_profile`` and ``air_velocity``).

    ``from_rad``: the horizontal direction it comes from; the front travels along
    ``d_hat = -(cos from, sin from, 0)``. ``vertical=False``: the gust velocity is
    ``profile * d_hat``; True: vertical, positive amplitude = updraft (negative z).
    ``start_s``: time (s) at which the front passes the reference point's position at that time.
    ``front_speed_fps``: speed of the front along d_hat; None = ``max(W_mean . d_hat, V_min)``
    (engineering choice: a front frozen in the air mass moves with the mean wind).
    """

    amplitude_fps: float
    length_ft: float
    from_rad: float = 0.0
    start_s: float = 0.0
    vertical: bool = False
    hold_ft: float | None = None
    front_speed_fps: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "amplitude_fps", _scalar("amplitude_fps", self.amplitude_fps))
        object.__setattr__(self, "length_ft", _scalar("length_ft", self.length_ft, lo=0.0, lo_strict=True))
        object.__setattr__(self, "from_rad", _scalar("from_rad", self.from_rad))
        object.__setattr__(self, "start_s", _scalar("start_s", self.start_s))
        if not isinstance(self.vertical, (bool, np.bool_)):
            raise ValueError(f"vertical must be True or False, got {self.vertical!r}")
        object.__setattr__(self, "vertical", bool(self.vertical))
        object.__setattr__(self, "hold_ft", _scalar("hold_ft", self.hold_ft, lo=0.0, allow_none=True))
        object.__setattr__(self, "front_speed_fps", _scalar(
            "front_speed_fps", self.front_speed_fps, lo=0.0, lo_strict=True, allow_none=True))

    @property
    def d_hat(self) -> np.ndarray:
        """Unit vector (3,) along which the front travels."""
        return wind_direction(self.from_rad)


# --------------------------------------------------------------------------- mission specification


@dataclass(frozen=True)
class TurbulenceSpec:
    """Dryden turbulence of a mission: one frozen field, parameters at one reference height.

    Either ``W20_fps`` (>= 0) with ``height_ft`` (parameters from ``dryden_parameters``), or both
    ``sigma_fps = (sigma_u, sigma_v, sigma_w)`` and ``L_ft = (L_u, L_v, L_w)`` (8785C lengths).
    ``seed``: as ``TurbulenceRecord``. ``ds_ft``: grid spacing of the record.
    """

    W20_fps: float | None = None
    height_ft: float | None = None
    sigma_fps: tuple | None = None
    L_ft: tuple | None = None
    seed: object = 0
    ds_ft: float = DEFAULT_DS_FT

    def __post_init__(self):
        explicit = self.sigma_fps is not None or self.L_ft is not None
        if explicit:
            if self.sigma_fps is None or self.L_ft is None:
                raise ValueError("sigma_fps and L_ft must be given together")
            if self.W20_fps is not None:
                raise ValueError("W20_fps must be None when sigma_fps and L_ft are given")
            sig = _array("sigma_fps", self.sigma_fps, ndim=1)
            L = _array("L_ft", self.L_ft, ndim=1)
            if sig.shape != (3,) or np.any(sig < 0):
                raise ValueError(f"sigma_fps must be three numbers >= 0, got {self.sigma_fps!r}")
            if L.shape != (3,) or np.any(L <= 0):
                raise ValueError(f"L_ft must be three numbers > 0, got {self.L_ft!r}")
            object.__setattr__(self, "sigma_fps", tuple(float(v) for v in sig))
            object.__setattr__(self, "L_ft", tuple(float(v) for v in L))
            object.__setattr__(self, "height_ft", _scalar("height_ft", self.height_ft, allow_none=True))
        else:
            if self.W20_fps is None or self.height_ft is None:
                raise ValueError("turbulence needs W20_fps and height_ft, or sigma_fps and L_ft")
            object.__setattr__(self, "W20_fps", _scalar("W20_fps", self.W20_fps, lo=0.0))
            object.__setattr__(self, "height_ft", _scalar("height_ft", self.height_ft))
        object.__setattr__(self, "ds_ft", _scalar("ds_ft", self.ds_ft, lo=0.0, lo_strict=True))
        _component_seeds(self.seed)  # validate

    def parameters(self) -> DrydenParameters:
        """(sigma_u, sigma_v, sigma_w, L_u, L_v, L_w) used for the whole mission."""
        if self.sigma_fps is not None:
            return DrydenParameters(*self.sigma_fps, *self.L_ft)
        return dryden_parameters(self.height_ft, self.W20_fps)


@dataclass(frozen=True)
class AtmosphereSpec:
    """Air of a mission: steady wind (+ shear), discrete gusts, optional turbulence.

    ``wind_speed_fps``, ``wind_from_rad``, ``shear``, ``z0_ft``: as ``steady_wind``.
    ``gusts``: a sequence of ``Gust`` (stored as a tuple). ``turbulence``: a ``TurbulenceSpec`` or
    None. ``min_convection_fps`` (V_min > 0, ENGINEERING CHOICE, default 10 ft/s): floor of the
    speed at which the frozen turbulence field passes the formation and of the default gust front
    speed (see ``air_velocity``).
    """

    wind_speed_fps: float = 0.0
    wind_from_rad: float = 0.0
    shear: str = "none"
    z0_ft: float = Z0_OTHER_FT
    gusts: tuple = ()
    turbulence: TurbulenceSpec | None = None
    min_convection_fps: float = DEFAULT_MIN_CONVECTION_FPS

    def __post_init__(self):
        object.__setattr__(self, "wind_speed_fps", _scalar("wind_speed_fps", self.wind_speed_fps, lo=0.0))
        object.__setattr__(self, "wind_from_rad", _scalar("wind_from_rad", self.wind_from_rad))
        if self.shear not in _SHEARS:
            raise ValueError(f"shear must be one of {_SHEARS}, got {self.shear!r}")
        object.__setattr__(self, "z0_ft", _scalar(
            "z0_ft", self.z0_ft, lo=0.0, lo_strict=True, hi=SHEAR_HEIGHT_RANGE_FT[0], hi_strict=True))
        if isinstance(self.gusts, Gust):
            raise ValueError("gusts must be a sequence of Gust, got a single Gust")
        try:
            gusts = tuple(self.gusts)
        except TypeError:
            raise ValueError(f"gusts must be a sequence of Gust, got {self.gusts!r}") from None
        if not all(isinstance(g, Gust) for g in gusts):
            raise ValueError("gusts must contain only Gust instances")
        object.__setattr__(self, "gusts", gusts)
        if self.turbulence is not None and not isinstance(self.turbulence, TurbulenceSpec):
            raise ValueError(f"turbulence must be a TurbulenceSpec or None, got {self.turbulence!r}")
        object.__setattr__(self, "min_convection_fps", _scalar(
            "min_convection_fps", self.min_convection_fps, lo=0.0, lo_strict=True))


@dataclass(frozen=True, eq=False)
class AirVelocity:
    """Result of ``air_velocity``; inertial NED ft/s unless stated.

    ``total`` (N, P, 3) = ``mean + gust + turbulence``; ``mean`` is the steady wind with shear at
    each point (what the controller may be given); ``s_ft`` (N, P) the path coordinate at which each
    point samples the turbulence record, ``s_ref_ft`` (N,) that of the reference, ``e_hat`` (N, 3)
    the horizontal unit direction of the formation's motion through the air mass,
    ``convection_fps`` (N,) = max(|V_ref - W_mean|, V_min), ``record`` the ``TurbulenceRecord``
    (None without turbulence; then ``s_ft`` etc. are still filled in).
    """

    t: np.ndarray
    total: np.ndarray
    mean: np.ndarray
    gust: np.ndarray
    turbulence: np.ndarray
    s_ft: np.ndarray
    s_ref_ft: np.ndarray
    e_hat: np.ndarray
    convection_fps: np.ndarray
    record: TurbulenceRecord | None


def mean_wind(points, spec: AtmosphereSpec):
    """Steady wind (shear included) of ``spec`` at ``points`` (..., 3): no gusts, no turbulence."""
    if not isinstance(spec, AtmosphereSpec):
        raise ValueError(f"spec must be an AtmosphereSpec, got {type(spec).__name__}")
    return steady_wind(points, spec.wind_speed_fps, spec.wind_from_rad, spec.shear, spec.z0_ft)


def _turbulence_axes(from_rad):
    """Rows: inertial unit vectors of u_g (downwind), v_g (90 deg right of it), w_g (down)."""
    c, s = math.cos(from_rad), math.sin(from_rad)
    return np.array([[-c, -s, 0.0], [s, -c, 0.0], [0.0, 0.0, 1.0]])


def air_velocity(t, points, ref, spec: AtmosphereSpec) -> AirVelocity:
    """Inertial air velocity of a mission at P points and N times.

    Parameters
    ----------
    t : (N,) strictly increasing times (s), N >= 2.
    points : (N, P, 3) nominal NED positions (ft) of the points (e.g. rotor hubs, the load).
    ref : (N, 3) NED track (ft) of the formation's reference point (e.g. the load).
    spec : AtmosphereSpec.

    The result (``AirVelocity``) is the sum of

    * the steady wind (``steady_wind``) at each point's own height;
    * each gust: point k is ``x_k(t) = c (t - start_s) - (r_k(t) - r_ref(start_s)) . d_hat`` into
      it (``gust_profile``), with c = ``front_speed_fps`` or, by default, ``max(W_mean . d_hat,
      V_min)`` with W_mean the mean wind at r_ref(start_s). r_ref(start_s) is interpolated in the
      track (held at its end values if start_s lies outside t);
    * turbulence (if ``spec.turbulence``): ONE frozen 1-D Dryden field (``TurbulenceRecord``) with
      parameters at ``spec.turbulence.height_ft`` for every point. Its axes are MIL-F-8785C's
      low-altitude ones: u_g along the direction the mean wind blows toward (given by
      ``wind_from_rad`` even in calm air), v_g horizontal 90 deg to its right, w_g down. The
      reference samples it at ``s_ref(t) = integral max(|V_ref - W_mean|, V_min) dt`` (V_ref by
      ``numpy.gradient`` of ref, W_mean the mean wind at the reference), point k at
      ``s_k = s_ref + (r_k - r_ref) . e``, e the horizontal unit vector of V_ref - W_mean (the
      formation's motion through the air mass), or ``(cos from, sin from, 0)`` (its value when
      hovering in a wind) while that horizontal speed is below V_min.

    ``V_min = spec.min_convection_fps`` is an ENGINEERING CHOICE. Taylor's frozen-field hypothesis
    fails in hover in calm air (the field would never pass the vehicle and the turbulence would
    freeze); with the floor, a formation hovering in calm air sees the field as if it hovered in a
    wind of V_min. e jumps when the horizontal relative speed crosses V_min (a continuous choice is
    impossible), which shifts off-reference points along the record. Limitations of the 1-D field:
    points offset across e (or vertically) see identical turbulence; the intensity and scale do
    not vary with each point's height.
    """
    if not isinstance(spec, AtmosphereSpec):
        raise ValueError(f"spec must be an AtmosphereSpec, got {type(spec).__name__}")
    pts = _array("points", points, ndim=3, last=3)
    offsets = pts[..., :2] - _array("ref", ref, ndim=2, last=3)[:, None, :2] if pts.shape[0] == np.size(ref, 0) else None
    reach = float(np.abs(offsets).max()) * math.sqrt(2.0) + 1.0 if offsets is not None and offsets.size else 1.0
    return AirMass(t, ref, spec, reach_ft=reach).at(t, points)


class AirMass:
    """The air a formation flies through over a whole mission, prepared once and sampled
    by pieces (the closed loop asks for it chunk by chunk).

    ``AirMass(t, ref, spec, reach_ft)``: ``t`` (N,) all the mission's times, ``ref`` (N, 3)
    the reference track; the path coordinate s_ref(t), the direction e(t) and the turbulence
    record (spanning s_ref -+ reach_ft, the largest horizontal distance of a point from the
    reference) are computed here, so ``at(t_k, points_k)`` for any subset of the times gives
    exactly what ``air_velocity`` gives for the whole mission.
    """

    def __init__(self, t, ref, spec: AtmosphereSpec, reach_ft: float = 500.0):
        if not isinstance(spec, AtmosphereSpec):
            raise ValueError(f"spec must be an AtmosphereSpec, got {type(spec).__name__}")
        t = _array("t", t, ndim=1)
        if t.size < 2:
            raise ValueError(f"t must have at least 2 samples, got {t.size}")
        if np.any(np.diff(t) <= 0):
            raise ValueError("t must be strictly increasing")
        ref = _array("ref", ref, ndim=2, last=3)
        if ref.shape[0] != t.size:
            raise ValueError(f"ref must have shape (N={t.size}, 3), got {ref.shape}")
        self.spec, self.t, self.ref = spec, t, ref
        self.reach_ft = _scalar("reach_ft", reach_ft, lo=0.0)
        vmin = spec.min_convection_fps
        V_rel = np.gradient(ref, t, axis=0) - self.mean(ref)
        self.convection_fps = np.maximum(np.linalg.norm(V_rel, axis=1), vmin)
        self.s_ref_ft = cumulative_trapezoid(self.convection_fps, t)
        h_speed = np.hypot(V_rel[:, 0], V_rel[:, 1])
        fallback = np.array([math.cos(spec.wind_from_rad), math.sin(spec.wind_from_rad), 0.0])
        moving = h_speed >= vmin
        e_hat = np.where(moving[:, None], V_rel * (1.0 / np.where(moving, h_speed, 1.0))[:, None], fallback)
        e_hat[:, 2] = 0.0
        self.e_hat = e_hat
        self.record = None
        ts = spec.turbulence
        if ts is not None:
            margin = self.reach_ft + 10.0 * ts.ds_ft
            self.record = TurbulenceRecord(*ts.parameters(), s_min=float(self.s_ref_ft.min()) - margin,
                                           s_max=float(self.s_ref_ft.max()) + margin, seed=ts.seed, ds=ts.ds_ft)
        self._gust_origin = [np.array([np.interp(g.start_s, t, ref[:, i]) for i in range(3)]) for g in spec.gusts]

    def mean(self, p):
        """The steady wind (shear included) at points p (..., 3)."""
        sp = self.spec
        return steady_wind(p, sp.wind_speed_fps, sp.wind_from_rad, sp.shear, sp.z0_ft)

    def at(self, t, points) -> AirVelocity:
        """The air velocity at the points (N_k, P, 3) at times t (N_k,) among the prepared ones."""
        spec = self.spec
        t = _array("t", t, ndim=1)
        pts = _array("points", points, ndim=3, last=3)
        if pts.shape[0] != t.size:
            raise ValueError(f"points must have shape (N={t.size}, P, 3), got {pts.shape}")
        if t.size and (t.min() < self.t[0] - 1e-9 or t.max() > self.t[-1] + 1e-9):
            raise ValueError(f"t must lie in the prepared times [{self.t[0]:g}, {self.t[-1]:g}] s")
        idx = np.clip(np.searchsorted(self.t, t - 1e-9), 0, self.t.size - 1)
        ref = np.stack([np.interp(t, self.t, self.ref[:, i]) for i in range(3)], axis=-1)
        mean = self.mean(pts)
        gust = np.zeros_like(pts)
        for g, r0 in zip(spec.gusts, self._gust_origin):
            d_hat = g.d_hat
            c = g.front_speed_fps
            if c is None:
                c = max(float(self.mean(r0) @ d_hat), spec.min_convection_fps)
            x = c * (t - g.start_s)[:, None] - (pts - r0) @ d_hat
            mag = gust_profile(x, g.amplitude_fps, g.length_ft, g.hold_ft)
            direction = np.array([0.0, 0.0, -1.0]) if g.vertical else d_hat
            gust += np.asarray(mag)[..., None] * direction
        s_ref = np.interp(t, self.t, self.s_ref_ft)
        e_hat = self.e_hat[idx]
        conv = self.convection_fps[idx]
        off = pts[..., :2] - ref[:, None, :2]
        s_pts = s_ref[:, None] + off[..., 0] * e_hat[:, None, 0] + off[..., 1] * e_hat[:, None, 1]
        turb = np.zeros_like(pts)
        if self.record is not None:
            turb = self.record(s_pts) @ _turbulence_axes(spec.wind_from_rad)
        total = mean + gust + turb
        t = t.copy()
        for a in (t, total, mean, gust, turb, s_pts, s_ref, e_hat, conv):
            a.setflags(write=False)
        return AirVelocity(t, total, mean, gust, turb, s_pts, s_ref, e_hat, conv, self.record)
