"""Dryden turbulence as a frozen 3-D field that each body samples at its own position.

Pure numpy/scipy (and ``twinlift.air.atmosphere``); no other part of the package is imported.
Formulas, sources, verification and cost are in ``docs/atmosphere.md`` section 7.

The model
---------
Each turbulence component c (u_g along the mean wind, v_g 90 deg to its right, w_g down:
MIL-F-8785C's low-altitude axes, ``atmosphere._turbulence_axes``) is the c-th component of
an isotropic field with the Dryden correlation functions at its own intensity sigma_c and
8785C scale length L_c (the "component-wise isotropic" reading of the anisotropic
low-altitude model: each component on its own is the isotropic Dryden field that has its
8785C one-dimensional spectrum):

* longitudinal correlation (separation along the component) ``f(r) = exp(-r/L)``;
* lateral correlation (separation across it) ``g(r) = (1 - r/(2L)) exp(-r/L)``;

so that a body moving along the wind axis sees exactly the 8785C spectra
(``atmosphere.psd_longitudinal`` for u_g, ``psd_transverse`` for v_g and w_g) at its speed
through the air, and two bodies apart across the wind decorrelate as f and g say. The
components are independent of one another, as in the 1-D model.

Synthesis: turning bands (Matheron 1973; Mantoglou and Wilson 1982). For a 3-D field with
spectral density Phi(k), ``Phi(k) d^3k = (1/2) kappa^2 Phi(kappa u) dkappa du`` over lines
of direction u (unit sphere) and kappa on the whole real line. The Dryden field's
component c has ``Phi_cc(k) = E(k) / (4 pi k^2) (1 - k_c^2 / k^2)`` with the Dryden energy
spectrum ``E(k) = sigma^2 (8 L / pi) (k L)^4 / (1 + (k L)^2)^3``, so

    u_c(x) = sigma_c sum_i sqrt(w_ci) z_ci(x . u_i),    w_ci proportional to 1 - (u_i . e_c)^2,

where the z_ci are independent unit-variance stationary processes along the lines with the
two-sided spectrum ``line_psd`` = ``(8 L / (3 pi)) (kappa L)^4 / (1 + (kappa L)^2)^3`` and
the correlation ``line_correlation`` = ``(1 - 5x/3 + x^2/3) exp(-x)``, x = |xi|/L (it is
``d/dr [r (f + 2 g) / 3]``, the 3-D turning-bands relation for the trace). The spectrum is
rational: z is white noise through ``4 sqrt(L/3) (L p)^2 / (1 + L p)^3`` (a cascade of
three first-order lags), sampled exactly on a grid of spacing ds in s (``line_filter``, as
``atmosphere.discrete_filter``) and interpolated linearly. The line directions are a
Fibonacci lattice on the half sphere with its pole along the wind axis (stratified in
mu = u . e_u, golden-angle azimuth), offset and turned about the pole at random from the
seed, so the field is exact in the ensemble for any number of lines and the quadrature of
the angular integral is best for motion along the wind (hover in a wind).

Why turning bands (and not the other two usual methods): a periodic 3-D/2-D FFT grid
covering a mission's path through the air mass (50,000 ft for a 3,000-s hover in a 10-kt
wind) at the ~1-ft spacing a 2-Hz gust at 17 ft/s needs, and several scale lengths across
(L_u = 650 ft at the rotors), holds 10^7-10^8 cells per component; a sum of random Fourier
modes needs ~10^3 modes per component for a smooth spectrum at one body and costs a cosine
per mode, point and step (~10^10 for a 3,000-s mission). Turning bands cost per point and
step one projection and two reads per line (64 lines by default) and store one 1-D record per
line: memory grows with the length of the path, time with the points times the steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import atmosphere as atm
from .atmosphere import _array, _scalar

__all__ = [
    "DEFAULT_LINES",
    "MAX_FIELD_BYTES",
    "RESOLUTION_FACTOR",
    "MIN_CELLS_PER_SCALE",
    "RESOLVED_HZ",
    "GRID_SPEED_PERCENTILE",
    "line_psd",
    "line_correlation",
    "LineFilter",
    "line_filter",
    "line_directions",
    "DrydenField",
    "FieldSpec",
    "PointGroup",
    "FormationTurbulence",
]

#: lines of the turning-bands synthesis. ENGINEERING CHOICE: with 64 lines the angular
#: quadrature of the correlation functions is within 0.013 of f and g (r <= 0.6 L) for any
#: seed, and that of the one-sided spectrum along the wind within 2.5 % (8 % across it);
#: docs/atmosphere.md section 7.3.
DEFAULT_LINES = 64

#: the most memory a mission's field records may take (bytes; 16 per grid point of a line:
#: three float32 components and a pad). ENGINEERING CHOICE, of the order of a 3,000-s
#: mission's own series (155 columns x 240,000 rows of float64: 300 MB); beyond it every
#: group's grid doubles until the records fit (a pre-flight warning says so, with the
#: frequency the coarser grid still resolves).
MAX_FIELD_BYTES = 512 * 2**20

#: the records' grid is at most min(L)/MIN_CELLS_PER_SCALE: linear interpolation
#: between grid points keeps 2/3 + rho(ds)/3 of the variance (rho the line correlation), at
#: least 98.2 % with 50 cells per scale length. ENGINEERING CHOICE.
MIN_CELLS_PER_SCALE = 50.0

#: the frequency (Hz) below which linear interpolation on the lines' grid (spacing ds, ft)
#: loses less than 10 % of the spectrum a body crossing the field along the wind at V (ft/s)
#: meets is RESOLUTION_FACTOR V/ds. Line i is crossed at V mu_i, so a frequency f reads it at
#: the wavenumber 2 pi f/(V mu_i), where the interpolation passes sinc^4(pi f ds/(V mu_i)); in
#: the spectrum's tail (f >> V/(2 pi L)) the lines weigh mu (1 - mu^2) for u_g (the most
#: affected component; (1 + mu^2)/2 for v_g, w_g), which gives 10 % at pi f ds/V = 0.139
#: (5 % at 0.089, 20 % at 0.226; docs/atmosphere.md section 7.3).
RESOLUTION_FACTOR = 0.1394 / math.pi

#: each group's grid resolves this frequency (Hz), 10 % loss, at its speed through the field
#: (GRID_SPEED_PERCENTILE): ds <= RESOLUTION_FACTOR V / RESOLVED_HZ (0.47 ft at the rotors in a
#: 10-kt wind, 0.15 ft at the 10-ft/s floor, 1.8 ft at 70 kt). ENGINEERING CHOICE: the rotors' spectra
#: are checked up to 2 Hz, where the loss is then 5 %; above a few hertz a point-sampled gust
#: overstates what a 54-ft rotor disc averages anyway.
RESOLVED_HZ = 3.0

#: the grid is made for the speed through the field a group exceeds 95 % of the mission's
#: time, not for its slowest (ENGINEERING CHOICE: in hover_turbulence.yaml the load crosses its
#: field at the 10-ft/s floor for its first 2 s, on the ground, and at 18.5 ft/s after; a grid
#: for 10 ft/s would double its records for those seconds' resolution).
GRID_SPEED_PERCENTILE = 5.0

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
_SEED_TAG = 0x7E1D  # keeps the field's streams apart from the 1-D record's


# --------------------------------------------------------------------------- the line process


def line_psd(kappa, L):
    """Two-sided spectrum (per rad/ft) of the unit-variance turning-bands line process of a
    Dryden field of scale L (ft): ``(8 L / (3 pi)) (kappa L)^4 / (1 + (kappa L)^2)^3``
    (= E(|kappa|) / (3 sigma^2), E the Dryden energy spectrum)."""
    k = _array("kappa", kappa)
    length = _scalar("L", L, lo=0.0, lo_strict=True)
    x2 = (k * length) ** 2
    return atm._float_out((8.0 * length / (3.0 * math.pi)) * x2**2 / (1.0 + x2) ** 3)


def line_correlation(xi, L):
    """Correlation of the line process at lag xi (ft): ``(1 - 5x/3 + x^2/3) exp(-x)``,
    x = |xi| / L; it is d/dr[r (f + 2g)/3] with the Dryden f, g (turning bands in 3-D)."""
    x = np.abs(_array("xi", xi)) / _scalar("L", L, lo=0.0, lo_strict=True)
    return atm._float_out((1.0 - 5.0 * x / 3.0 + x * x / 3.0) * np.exp(-x))


@dataclass(frozen=True, eq=False)
class LineFilter:
    """Exact discretisation of the line process on a grid of spacing ds, in a basis where
    the states' stationary covariance is the identity and the transition is triangular.

    Forward: ``x[k+1] = Phi x[k] + G eta``; backward (the same process in reverse):
    ``x[k-1] = Phi^T x[k] + Gb eta``; ``eta ~ N(0, I)``, ``G G^T = I - Phi Phi^T``,
    ``Gb Gb^T = I - Phi^T Phi``; output ``y = C x`` (unit variance). ``A, B, C0`` are the
    continuous filter in the cascade coordinates (``dx/ds = A x + B n``, ``y = C0 x``, n
    unit-intensity white noise), ``T`` the Cholesky factor of its stationary covariance.
    """

    L: float
    ds: float
    Phi: np.ndarray
    G: np.ndarray
    Gb: np.ndarray
    C: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C0: np.ndarray
    T: np.ndarray


def _psd_factor(Q: np.ndarray) -> np.ndarray:
    """A square root F (F F^T = Q) of a symmetric positive semi-definite 3x3 matrix whose
    smallest eigenvalues may be lost in rounding (I - Phi Phi^T for ds << L): eigenvalues
    below zero are set to zero."""
    lam, V = np.linalg.eigh(0.5 * (Q + Q.T))
    return V * np.sqrt(np.clip(lam, 0.0, None))


def line_filter(L, ds=atm.DEFAULT_DS_FT) -> LineFilter:
    """``LineFilter`` of the line process of scale L (ft) on a grid of spacing ds (ft).

    Continuous form: three first-order lags ``x1' = (n - x1)/L``, ``x2' = (x1 - x2)/L``,
    ``x3' = (x2 - x3)/L`` (x3 = n / (1 + L p)^3) and ``y = 4 sqrt(L/3) (x1 - 2 x2 + x3)``
    = ``4 sqrt(L/3) (L p)^2 x3``, so ``|H(j kappa)|^2 / (2 pi) = line_psd``. The
    transition is ``exp(A ds) = e^-h (I + h N + h^2 N^2 / 2)`` (N the lower shift,
    h = ds/L)."""
    length = _scalar("L", L, lo=0.0, lo_strict=True)
    h = _scalar("ds", ds, lo=0.0, lo_strict=True)
    N = np.diag([1.0, 1.0], -1)
    A = (N - np.eye(3)) / length
    B = np.array([[1.0 / length], [0.0], [0.0]])
    C0 = 4.0 * math.sqrt(length / 3.0) * np.array([1.0, -2.0, 1.0])
    from scipy.linalg import cholesky, solve_continuous_lyapunov, solve_triangular  # only with turbulence
    P = solve_continuous_lyapunov(A, -B @ B.T)
    T = cholesky(0.5 * (P + P.T), lower=True)
    r = h / length
    Phi0 = math.exp(-r) * (np.eye(3) + r * N + 0.5 * r * r * (N @ N))
    Phi = solve_triangular(T, Phi0 @ T, lower=True)
    Phi = np.tril(Phi)  # lower triangular by construction; drop rounding above the diagonal
    G = _psd_factor(np.eye(3) - Phi @ Phi.T)
    Gb = _psd_factor(np.eye(3) - Phi.T @ Phi)
    C = C0 @ T
    for a in (Phi, G, Gb, C, A, B, C0, T):
        a.setflags(write=False)
    return LineFilter(length, h, Phi, G, Gb, C, A, B, C0, T)


def _propagate(Phi: np.ndarray, G: np.ndarray, x0: np.ndarray, eta: np.ndarray, lower: bool) -> np.ndarray:
    """States (3, n, m+1) of ``x[k+1] = Phi x[k] + G eta[k]`` from x0 (n, 3), eta (3, n, m)
    (state, run, step), for n independent runs and a triangular Phi: one first-order
    ``lfilter`` pass per state over all runs, in the order the triangle allows (no Python
    loop over samples; each state's array contiguous)."""
    from scipy.signal import lfilter  # only with turbulence (about 1 s of imports)
    n, m = eta.shape[1:]
    y = np.empty((3, n, m + 1))
    drive = np.empty((n, m + 1))
    order = (0, 1, 2) if lower else (2, 1, 0)
    done = []
    for i in order:
        drive[:, 0] = x0[:, i]
        d = drive[:, 1:]  # G eta, written out: a BLAS call on a 3-long dimension costs more
        np.multiply(eta[0], G[i, 0], out=d)  # (and spawns threads on a busy machine)
        d += G[i, 1] * eta[1]
        d += G[i, 2] * eta[2]
        for j in done:
            d += Phi[i, j] * y[j, :, :-1]
        y[i] = lfilter([1.0], [1.0, -Phi[i, i]], drive, axis=1)
        done.append(i)
    return y


def _streams(ss: np.random.SeedSequence):
    """The two generators of a line: toward +k (its first draws are x[0]) and toward -k."""
    return (np.random.default_rng(np.random.SeedSequence(ss.entropy, spawn_key=(*ss.spawn_key, 0))),
            np.random.default_rng(np.random.SeedSequence(ss.entropy, spawn_key=(*ss.spawn_key, 1))))


def _lines(filt: LineFilter, k_lo: np.ndarray, k_hi: np.ndarray, seeds, out: np.ndarray, start: np.ndarray,
           col: int, gain: np.ndarray) -> None:
    """Generate n lines of the line process at once: ``out[start[i] + k - k_lo[i], col] =
    gain[i] y_i[k]`` for k = k_lo[i] .. k_hi[i] (k_lo <= 0 <= k_hi), y_i one stationary
    realisation anchored at k = 0 from seeds[i]: x[0] and the steps toward +k from one
    stream, the steps toward -k from another with the reversed-time model. A line's value
    at a grid point thus depends on its seed only, not on the span asked for. Generated in
    pieces of steps (a bounded work array), each line's noise drawn row by row."""
    k_lo, k_hi = np.asarray(k_lo, np.int64), np.asarray(k_hi, np.int64)
    if np.any(k_lo > 0) or np.any(k_hi < 0):
        raise ValueError("every line's span must include k = 0")
    streams = [_streams(ss) for ss in seeds]
    n = len(streams)
    C = filt.C
    x0 = np.stack([f.standard_normal(3) for f, _ in streams]) if n else np.empty((0, 3))
    base = start - k_lo  # row of k = 0
    out[base, col] = gain * (x0 @ C)
    piece = 2048  # steps of a piece: lines that end drop out of the next one
    for sign, Phi, G, lower, steps, which in ((1, filt.Phi, filt.G, True, k_hi, 0),
                                                (-1, filt.Phi.T, filt.Gb, False, -k_lo, 1)):
        x = x0.copy()
        k = 0
        while True:
            active = np.nonzero(steps > k)[0]
            if active.size == 0:
                break
            m = int(min(piece, steps[active].max() - k))
            cnt = np.minimum(steps[active] - k, m)
            eta = np.zeros((3, active.size, m))
            draw = np.empty((m, 3))
            for a, i in enumerate(active):  # row by row (step by step): a longer span draws more
                c = int(cnt[a])
                streams[i][which].standard_normal(out=draw[:c])
                eta[:, a, :c] = draw[:c].T
            y = _propagate(Phi, G, x[active], eta, lower)
            v = C[0] * y[0]  # (n, m + 1): y at steps k .. k + m
            v += C[1] * y[1]
            v += C[2] * y[2]
            v *= gain[active, None]
            for a, i in enumerate(active):
                c = int(cnt[a])
                r0 = int(base[i]) + sign * (k + 1)
                if sign > 0:
                    out[r0:r0 + c, col] = v[a, 1:c + 1]
                else:  # rows r0, r0 - 1, ..., r0 - c + 1
                    out[r0 - c + 1:r0 + 1, col] = v[a, c::-1][:c]
                x[i] = y[:, a, c]
            k += m


def _line_values(filt: LineFilter, k_lo: int, k_hi: int, ss: np.random.SeedSequence) -> np.ndarray:
    """y[k], k = k_lo..k_hi (k_lo <= 0 <= k_hi), of one line (see ``_lines``)."""
    out = np.empty((k_hi - k_lo + 1, 1))
    _lines(filt, np.array([k_lo]), np.array([k_hi]), [ss], out, np.array([0]), 0, np.ones(1))
    return out[:, 0]


def line_directions(n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, 3) unit vectors in the turbulence axes (u_g, v_g, w_g) on the half sphere
    mu = u . e_u >= 0: ``mu_i = (i + a)/n``, azimuth ``2 pi frac(i golden + b)`` about the
    wind axis, with a, b uniform from rng (each direction is then uniform on the half
    sphere: the field is exact in the ensemble)."""
    a, b = rng.random(2)
    i = np.arange(n)
    mu = (i + a) / n
    phi = 2.0 * math.pi * np.mod(i * _GOLDEN + b, 1.0)
    st = np.sqrt(1.0 - mu * mu)
    return np.stack([mu, st * np.cos(phi), st * np.sin(phi)], axis=1)


def _project(p: np.ndarray, Ut: np.ndarray) -> np.ndarray:
    """p (m, 3) @ Ut (3, n), written out (three products: no BLAS threads for a 3-long sum)."""
    q = p[:, 0:1] * Ut[0]
    q += p[:, 1:2] * Ut[1]
    q += p[:, 2:3] * Ut[2]
    return q


def _seed_root(seed) -> int:
    if not atm._is_seed_int(seed) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


# --------------------------------------------------------------------------- one field


class DrydenField:
    """A frozen Dryden field over 3-D space (turning bands; see the module's docstring).

    ``DrydenField(sigma_fps, L_ft, from_rad, seed, key=0, lines=64, ds_ft=0.5)``:
    intensities (sigma_u, sigma_v, sigma_w) (ft/s) and 8785C scale lengths (L_u, L_v, L_w)
    (ft); ``from_rad`` fixes the turbulence axes (u_g along the direction the mean wind
    blows toward); ``seed`` (int >= 0) and ``key`` (int >= 0, e.g. one per group of bodies)
    select the realisation: the same (seed, key, lines, ds, sigmas, lengths) give the same
    field everywhere, a larger region starts from the same values. The field is linear in
    the sigmas.

    ``cover(points)`` extends the region (positions (..., 3), ft, in the field's frame)
    the records must reach; ``build()`` generates them (``__call__`` builds on first use);
    ``field(points)`` is the gust velocity (..., 3) in the inertial axes (ft/s, NED) at the
    positions; a position outside the covered region raises ValueError.
    """

    def __init__(self, sigma_fps, L_ft, from_rad=0.0, seed=0, key=0, lines=DEFAULT_LINES,
                 ds_ft=atm.DEFAULT_DS_FT):
        sig = _array("sigma_fps", sigma_fps, ndim=1)
        L = _array("L_ft", L_ft, ndim=1)
        if sig.shape != (3,) or np.any(sig < 0):
            raise ValueError(f"sigma_fps must be three numbers >= 0, got {sigma_fps!r}")
        if L.shape != (3,) or np.any(L <= 0):
            raise ValueError(f"L_ft must be three numbers > 0, got {L_ft!r}")
        if not atm._is_seed_int(lines) or lines < 1:
            raise ValueError(f"lines must be a positive integer, got {lines!r}")
        if not atm._is_seed_int(key) or key < 0:
            raise ValueError(f"key must be a non-negative integer, got {key!r}")
        self.sigma = sig
        self.L = L
        self.from_rad = _scalar("from_rad", from_rad)
        self.seed = _seed_root(seed)
        self.key = int(key)
        self.lines = int(lines)
        self.ds = _scalar("ds_ft", ds_ft, lo=0.0, lo_strict=True)
        self.axes = atm._turbulence_axes(self.from_rad)  # rows: u_g, v_g, w_g in NED
        rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(_SEED_TAG, self.key, 1 << 30)))
        self.directions = line_directions(self.lines, rng)  # turbulence axes
        self.U = self.directions @ self.axes  # (lines, 3) NED
        w = 1.0 - self.directions**2  # (lines, 3): 1 - (u . e_c)^2
        self.weights = w / w.sum(axis=0)
        self._lo = np.full(self.lines, np.inf)
        self._hi = np.full(self.lines, -np.inf)
        self._records = None

    # ---- region
    def cover(self, points) -> None:
        """Extend the region the records reach to the positions (..., 3) (ft)."""
        if self._records is not None:
            raise ValueError("the field is built: cover() must come before build() or the first evaluation")
        p = _array("points", points, last=3).reshape(-1, 3)
        if p.size == 0:
            return
        Ut = self.U.T
        for j in range(0, p.shape[0], 2048):  # (bounded temporaries)
            s = _project(p[j:j + 2048], Ut)
            np.minimum(self._lo, s.min(axis=0), out=self._lo)
            np.maximum(self._hi, s.max(axis=0), out=self._hi)

    def grid_range(self, ds: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """First and last grid index (k_lo, k_hi) of each line's record at spacing ds (the
        field's by default): the covered projections, one cell beyond, and s = 0."""
        if not np.all(np.isfinite(self._lo)):
            raise ValueError("the field covers no region: call cover(points) first")
        ds = self.ds if ds is None else ds
        k_lo = np.minimum(np.floor(self._lo / ds).astype(np.int64) - 1, 0)
        k_hi = np.maximum(np.ceil(self._hi / ds).astype(np.int64) + 1, 0)
        return k_lo, k_hi

    def samples(self, ds: float | None = None) -> int:
        """Grid points the records take at spacing ds (all lines)."""
        k_lo, k_hi = self.grid_range(ds)
        return int(np.sum(k_hi - k_lo + 1))

    def set_spacing(self, ds_ft) -> None:
        """Change the grid spacing before the records are built (a coarser grid for a long
        mission; the realisation is then another one)."""
        if self._records is not None:
            raise ValueError("the field is built: its spacing cannot change")
        self.ds = _scalar("ds_ft", ds_ft, lo=0.0, lo_strict=True)

    @property
    def nbytes(self) -> int:
        """Memory of the records (bytes: 16 per grid point, three float32 components and a
        pad); exact once built."""
        if self._records is not None:
            return int(self._records.nbytes)
        return 16 * self.samples()

    # ---- records
    def build(self) -> None:
        """Generate every line's three records (float32) over the covered region."""
        if self._records is not None:
            return
        k_lo, k_hi = self.grid_range()
        filters = [line_filter(L, self.ds) for L in self.L]
        n = k_hi - k_lo + 1
        # Each line's records are stored scaled by its gains sigma_c sqrt(w_ci), so the field
        # is their sum over the lines: per grid point a row of four float32 (u, v, w, 0),
        # read as one complex128 (numpy's 1-D take of 16-byte items is ~30x faster than
        # fancy-indexing 12-byte rows).
        val = np.zeros((int(n.sum()), 4), np.float32)
        off = np.concatenate(([0], np.cumsum(n)[:-1]))
        gain = np.sqrt(self.weights) * self.sigma  # (lines, 3)
        for c in range(3):
            seeds = [np.random.SeedSequence(self.seed, spawn_key=(_SEED_TAG, self.key, i, c)) for i in range(self.lines)]
            _lines(filters[c], k_lo, k_hi, seeds, val, off, c, gain[:, c])
        self._records = val.view(np.complex128).ravel()
        self._records.setflags(write=False)
        self._off, self._k_lo, self._n = off, k_lo, n

    @property
    def records(self) -> np.ndarray:
        """(rows, 3) float32: the lines' records one after the other, each scaled by its
        gains sigma_c sqrt(w_ci) (built)."""
        self.build()
        return self._records.view(np.float32).reshape(-1, 4)[:, :3]

    def components(self, points, rows: int = 2048) -> np.ndarray:
        """(..., 3) turbulence components (u_g, v_g, w_g) (ft/s) at the positions (..., 3)."""
        self.build()
        p = _array("points", points, last=3)
        shape = p.shape[:-1]
        p = p.reshape(-1, 3)
        out = np.empty((p.shape[0], 3))
        Ud = self.U.T / self.ds  # (3, lines)
        base = (self._off - self._k_lo).astype(np.float64)  # record row of grid index 0
        bottom = self._off.astype(np.float64)
        top = (self._off + self._n - 2).astype(np.float64)  # the last row with a next one
        for j in range(0, p.shape[0], rows):
            x = p[j:j + rows]
            m = x.shape[0]
            q = _project(x, Ud)
            q += base  # (m, lines): the fractional record row of each point on each line
            # (cover() keeps a cell beyond the covered projections: a covered point is inside)
            if np.any(q.min(axis=0) < bottom) or np.any(q.max(axis=0) >= top + 1.0):
                raise ValueError("points lie outside the region the field was built for (cover them first)")
            i = q.astype(np.int64)
            q -= i
            # sum over the lines of (1 - f) rec[i] + f rec[i + 1], as matrix products (a
            # reduction over the middle axis costs ten times more)
            f = q.astype(np.float32)[:, None, :]
            a = np.take(self._records, i).view(np.float32).reshape(m, self.lines, 4)
            i += 1
            b = np.take(self._records, i).view(np.float32).reshape(m, self.lines, 4)
            v = np.matmul(f, b)
            f -= 1.0
            v -= np.matmul(f, a)
            out[j:j + m] = v[:, 0, :3]
        return out.reshape(*shape, 3)

    def __call__(self, points) -> np.ndarray:
        """(..., 3) gust velocity (ft/s, inertial NED axes) at the positions (..., 3) (ft)."""
        return self.components(points) @ self.axes


# --------------------------------------------------------------------------- a formation


@dataclass(frozen=True)
class FieldSpec:
    """Turbulence of a mission as a field (``FormationTurbulence``).

    ``W20_fps`` (>= 0): the intensities and lengths of each group come from
    ``atmosphere.dryden_parameters`` at the group's height (or at ``height_ft`` for every
    group when it is given); ``sigma_fps`` and/or ``L_ft`` (three numbers each: u, v, w;
    8785C lengths), if given, replace them for every group (with both, W20_fps is not
    needed). ``seed`` (int >= 0), ``lines``, ``ds_ft`` (None, or the largest grid spacing, ft),
    ``max_bytes`` (the records' memory limit; beyond it ds doubles until they fit),
    ``min_convection_fps`` (V_min, as ``atmosphere.AtmosphereSpec``).
    """

    W20_fps: float | None = None
    height_ft: float | None = None
    sigma_fps: tuple | None = None
    L_ft: tuple | None = None
    seed: int = 0
    lines: int = DEFAULT_LINES
    ds_ft: float | None = None
    max_bytes: int = MAX_FIELD_BYTES
    min_convection_fps: float = atm.DEFAULT_MIN_CONVECTION_FPS

    def __post_init__(self):
        if self.sigma_fps is not None:
            sig = _array("sigma_fps", self.sigma_fps, ndim=1)
            if sig.shape != (3,) or np.any(sig < 0):
                raise ValueError(f"sigma_fps must be three numbers >= 0, got {self.sigma_fps!r}")
            object.__setattr__(self, "sigma_fps", tuple(float(v) for v in sig))
        if self.L_ft is not None:
            L = _array("L_ft", self.L_ft, ndim=1)
            if L.shape != (3,) or np.any(L <= 0):
                raise ValueError(f"L_ft must be three numbers > 0, got {self.L_ft!r}")
            object.__setattr__(self, "L_ft", tuple(float(v) for v in L))
        if self.W20_fps is None and (self.sigma_fps is None or self.L_ft is None):
            raise ValueError("turbulence needs W20_fps, or sigma_fps and L_ft")
        object.__setattr__(self, "W20_fps", _scalar("W20_fps", self.W20_fps, lo=0.0, allow_none=True))
        object.__setattr__(self, "height_ft", _scalar("height_ft", self.height_ft, allow_none=True))
        _seed_root(self.seed)
        if not atm._is_seed_int(self.lines) or self.lines < 1:
            raise ValueError(f"lines must be a positive integer, got {self.lines!r}")
        object.__setattr__(self, "ds_ft", _scalar("ds_ft", self.ds_ft, lo=0.0, lo_strict=True, allow_none=True))
        object.__setattr__(self, "max_bytes", int(_scalar("max_bytes", self.max_bytes, lo=0.0, lo_strict=True)))
        object.__setattr__(self, "min_convection_fps", _scalar(
            "min_convection_fps", self.min_convection_fps, lo=0.0, lo_strict=True))

    def parameters(self, height_ft: float) -> atm.DrydenParameters:
        """(sigma_u, sigma_v, sigma_w, L_u, L_v, L_w) of a group at height_ft (ft, up)."""
        if self.sigma_fps is not None and self.L_ft is not None:
            return atm.DrydenParameters(*self.sigma_fps, *self.L_ft)
        h = self.height_ft if self.height_ft is not None else height_ft
        base = atm.dryden_parameters(h, self.W20_fps)
        sig = self.sigma_fps if self.sigma_fps is not None else base[:3]
        L = self.L_ft if self.L_ft is not None else base[3:]
        return atm.DrydenParameters(*(float(v) for v in (*sig, *L)))


class PointGroup(NamedTuple):
    """Points that sample one field: ``name``; ``key`` (int >= 0: with the seed, the
    field's realisation); ``points`` (indices into the points axis); ``reference``
    (indices among them whose mean gives the group's height and velocity)."""

    name: str
    key: int
    points: tuple
    reference: tuple


@dataclass(eq=False)
class _Group:
    spec: PointGroup
    height_ft: float
    parameters: atm.DrydenParameters
    drift: np.ndarray  # (N, 3) displacement of the air mass since t[0] (ft)
    slowest_fps: float  # the group's smallest speed through the field (ft/s)
    grid_speed_fps: float  # the speed its grid is made for (GRID_SPEED_PERCENTILE)
    field: DrydenField = field(repr=False)


class FormationTurbulence:
    """The turbulence a formation meets over a mission: each group of points samples its own
    frozen ``DrydenField`` at the points' positions, convected with the mean wind at the
    group's height (Taylor's hypothesis).

    ``FormationTurbulence(t, positions, groups, spec, atmosphere)``: ``t`` (N,) the
    mission's times (s); ``positions(t_k)`` the (N_k, P, 3) positions of all points (ft,
    NED) at any of those times (the nominal ones: known before the flight); ``groups``
    a sequence of ``PointGroup``; ``spec`` a ``FieldSpec``; ``atmosphere`` the
    ``atmosphere.AtmosphereSpec`` (its mean wind, shear and ``wind_from_rad``).

    For each group: its height (the median over the mission of its reference points' mean
    height, clamped to 10-1000 ft by ``dryden_parameters``) gives sigma and L; the air mass
    moves with the mean wind W at the reference points, except that while the reference's
    horizontal speed through it, |V_ref - W|, is below V_min it moves so that the group
    passes through it at V_min toward ``(cos from, sin from, 0)`` (the frozen-field floor of
    the 1-D model, ``atmosphere.air_velocity``: a hover in calm air sees the field as in a
    wind of V_min). A point at r at time t samples the field at ``r - D(t)``, D the air
    mass's displacement since t[0]. Groups' fields are independent (their keys differ).

    Each group's grid spacing is ``min(min(L)/MIN_CELLS_PER_SCALE, RESOLUTION_FACTOR
    V/RESOLVED_HZ, ds_ft)``, V the speed through the field that the group exceeds 95 % of
    the time (GRID_SPEED_PERCENTILE; a fast mover's grid is coarser for the same frequency); if the records would take more than ``max_bytes``,
    every group's spacing doubles until they fit (a warning says so, with the frequency the
    coarser grid resolves).

    ``at(t_k, points)`` is the turbulence (N_k, P, 3) (ft/s, NED; zero at points in no
    group). ``groups`` lists per group the height, parameters, speeds, grid spacing
    and memory; ``warnings`` the pre-flight notes (a grid coarsened to fit ``max_bytes``);
    ``scale`` the factor of that coarsening (1: none).
    """

    def __init__(self, t, positions, groups, spec: FieldSpec, atmosphere: atm.AtmosphereSpec, chunk: int = 20000):
        if not isinstance(spec, FieldSpec):
            raise ValueError(f"spec must be a FieldSpec, got {type(spec).__name__}")
        if not isinstance(atmosphere, atm.AtmosphereSpec):
            raise ValueError(f"atmosphere must be an AtmosphereSpec, got {type(atmosphere).__name__}")
        t = _array("t", t, ndim=1)
        if t.size < 2 or np.any(np.diff(t) <= 0):
            raise ValueError("t must be strictly increasing with at least 2 samples")
        self.t, self.spec, self.atmosphere = t, spec, atmosphere
        self.warnings: list[str] = []
        groups = [g if isinstance(g, PointGroup) else PointGroup(*g) for g in groups]
        if len({g.key for g in groups}) != len(groups):
            raise ValueError("the groups' keys must differ (each group its own field)")
        spans = [(j, min(j + chunk, t.size)) for j in range(0, t.size, chunk)]
        # the reference tracks
        refs = [np.empty((t.size, 3)) for _ in groups]
        for a, b in spans:
            p = _array("positions(t)", positions(t[a:b]), ndim=3, last=3)
            for g, r in zip(groups, refs):
                r[a:b] = p[:, list(g.reference), :].mean(axis=1)
        fallback = np.array([math.cos(atmosphere.wind_from_rad), math.sin(atmosphere.wind_from_rad), 0.0])
        vmin = spec.min_convection_fps
        built = []
        for g, r in zip(groups, refs):
            height = float(np.median(-r[:, 2]))
            par = spec.parameters(height)
            W = atm.steady_wind(r, atmosphere.wind_speed_fps, atmosphere.wind_from_rad, atmosphere.shear,
                                atmosphere.z0_ft)
            V = np.gradient(r, t, axis=0)
            rel = V - W
            h_speed = np.hypot(rel[:, 0], rel[:, 1])
            slow = h_speed < vmin
            drift_v = np.where(slow[:, None], np.c_[V[:, :2] - vmin * fallback[:2], np.zeros(t.size)], W)
            from scipy.integrate import cumulative_trapezoid
            drift = cumulative_trapezoid(drift_v, t, axis=0, initial=0.0)
            speed = np.linalg.norm(V - drift_v, axis=1)
            slowest = float(speed.min())
            grid_speed = float(np.percentile(speed, GRID_SPEED_PERCENTILE))
            ds = min(min(par[3:]) / MIN_CELLS_PER_SCALE, RESOLUTION_FACTOR * grid_speed / RESOLVED_HZ,
                     math.inf if spec.ds_ft is None else spec.ds_ft)
            f = DrydenField(par[:3], par[3:], atmosphere.wind_from_rad, spec.seed, g.key, spec.lines, ds)
            built.append(_Group(g, height, par, drift, slowest, grid_speed, f))
        for a, b in spans:
            p = positions(t[a:b])
            for G in built:
                G.field.cover(p[:, list(G.spec.points), :] - G.drift[a:b, None, :])
        scale = 1.0
        while sum(16 * G.field.samples(scale * G.field.ds) for G in built) > spec.max_bytes:
            scale *= 2.0
        if scale != 1.0:
            was = min(RESOLUTION_FACTOR * G.grid_speed_fps / G.field.ds for G in built)
            for G in built:
                G.field.set_spacing(scale * G.field.ds)
            res = min(RESOLUTION_FACTOR * G.grid_speed_fps / G.field.ds for G in built)
            self.warnings.append(
                f"the turbulence field's records would take more than {spec.max_bytes / 2**20:.0f} MiB: their "
                f"grid is {scale:g} times coarser ({', '.join(f'{G.field.ds:.2g}' for G in built)} ft), which "
                f"resolves the gusts to {res:.1f} Hz at the slowest group (10 % loss; {was:.1f} Hz on the finer grid)")
        for G in built:
            G.field.build()
        self._groups = built
        self.scale = scale

    @property
    def groups(self) -> list[dict]:
        """Per group: name, height_ft, parameters, slowest_fps, grid_speed_fps, ds_ft,
        resolved_hz (10 % loss at the grid speed), nbytes."""
        return [dict(name=G.spec.name, height_ft=G.height_ft, parameters=G.parameters,
                     slowest_fps=G.slowest_fps, grid_speed_fps=G.grid_speed_fps, ds_ft=G.field.ds,
                     resolved_hz=RESOLUTION_FACTOR * G.grid_speed_fps / G.field.ds, nbytes=G.field.nbytes)
                for G in self._groups]

    @property
    def nbytes(self) -> int:
        return sum(G.field.nbytes for G in self._groups)

    def field_positions(self, t, points) -> list[np.ndarray]:
        """Per group, the positions (N_k, P_g, 3) in its field's frame at which its points
        sample it (``points - D(t)``)."""
        t = _array("t", t, ndim=1)
        pts = _array("points", points, ndim=3, last=3)
        out = []
        for G in self._groups:
            D = np.stack([np.interp(t, self.t, G.drift[:, i]) for i in range(3)], axis=-1)
            out.append(pts[:, list(G.spec.points), :] - D[:, None, :])
        return out

    def at(self, t, points) -> np.ndarray:
        """(N_k, P, 3) turbulence (ft/s, NED) at the points (N_k, P, 3) (ft) at times t_k (s)."""
        t = _array("t", t, ndim=1)
        pts = _array("points", points, ndim=3, last=3)
        if pts.shape[0] != t.size:
            raise ValueError(f"points must have shape (N={t.size}, P, 3), got {pts.shape}")
        if t.size and (t.min() < self.t[0] - 1e-9 or t.max() > self.t[-1] + 1e-9):
            raise ValueError(f"t must lie in the prepared times [{self.t[0]:g}, {self.t[-1]:g}] s")
        out = np.zeros_like(pts)
        for G, xi in zip(self._groups, self.field_positions(t, pts)):
            out[:, list(G.spec.points), :] = G.field(xi)
        return out
