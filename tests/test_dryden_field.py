"""Tests of twinlift.air.dryden_field (Dryden turbulence as a frozen 3-D field, turning bands).

The references are written out here, not taken from the module:

* the Dryden correlation functions (MIL-HDBK-1797 / Etkin, "Dynamics of Atmospheric
  Flight": the isotropic forms whose one-dimensional spectra are MIL-F-8785C's):
  longitudinal f(r) = exp(-r/L), lateral g(r) = (1 - r/(2L)) exp(-r/L); for a component
  along unit vector e at separation r: g + (f - g) (r.e / |r|)^2;
* the MIL-F-8785C one-sided spectra Phi_u = sigma^2 (2L/pi) / (1 + (L W)^2),
  Phi_v,w = sigma^2 (L/pi) (1 + 3 (L W)^2) / (1 + (L W)^2)^2 (W in rad/ft), and for a body
  crossing the frozen field at V the one-sided temporal PSD per Hz 2 pi Phi(2 pi f / V) / V;
* the Dryden energy spectrum E(k) = sigma^2 (8L/pi) (kL)^4 / (1 + (kL)^2)^3, checked here
  against the 1-D spectra through the isotropic relations E_11(k1) = int_k1^inf E/k (1 -
  k1^2/k^2) dk and E_22(k1) = (1/2) int_k1^inf E/k (1 + k1^2/k^2) dk (scipy quadrature);
* the turning-bands line process: its correlation d/dr[r (f + 2g)/3] by finite differences
  and by the Fourier transform of E/(3 sigma^2) (quadrature), the angular integral of the
  construction by Gauss-Legendre quadrature on the sphere;
* Van Loan's block exponential (scipy.linalg.expm) for the exact discretisation.

The statistical checks (correlation of realisations against f and g, Welch spectra against
the 8785C forms, variances against sigma^2) use fixed seeds; their tolerances are stated
with the standard errors they cover. Figures printed with ``pytest -s`` start with "FIG".
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import expm
from scipy.signal import welch

from twinlift.air import atmosphere as at
from twinlift.air import dryden_field as dfield

KT = 1852.0 / 1097.28


def fig(*args):
    print("FIG", *args)


# ------------------------------------------------ the references

def f_ref(r, L):
    return np.exp(-np.abs(r) / L)


def g_ref(r, L):
    x = np.abs(r) / L
    return (1.0 - 0.5 * x) * np.exp(-x)


def corr_ref(sep, e, L):
    """Correlation of the component along e at separation vector sep (isotropic Dryden)."""
    sep = np.atleast_2d(sep)
    r = np.linalg.norm(sep, axis=-1)
    c2 = np.where(r > 0, (sep @ e) ** 2 / np.where(r > 0, r, 1.0) ** 2, 0.0)
    return g_ref(r, L) + (f_ref(r, L) - g_ref(r, L)) * c2


def phi_u(W, s, L):
    return s**2 * (2 * L / math.pi) / (1 + (L * W) ** 2)


def phi_vw(W, s, L):
    x2 = (L * W) ** 2
    return s**2 * (L / math.pi) * (1 + 3 * x2) / (1 + x2) ** 2


def energy(k, s, L):
    x = k * L
    return s**2 * (8 * L / math.pi) * x**4 / (1 + x * x) ** 3


def band_ratios(f, G, Gt, lo, hi, n, segments):
    """Ratios of band means (estimate / reference) in n log bands, and each band's standard
    error: a Welch bin averaged over K segments (Hann, 50 % overlap: about 1.9 K independent
    ones for K = N/nperseg) scatters by 1/sqrt(1.9 K); adjacent Hann bins are correlated, so a
    band of n_b bins counts as n_b/1.5."""
    edges = np.geomspace(lo, hi, n + 1)
    edges[-1] *= 1 + 1e-9
    r, se = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        k = (f >= a) & (f < b)
        r.append(G[k].mean() / Gt[k].mean())
        se.append(1.0 / math.sqrt(1.9 * segments * max(k.sum() / 1.5, 1.0)))
    return np.array(r), np.array(se)


# ------------------------------------------------ the construction (no random numbers)

@pytest.mark.parametrize("L", [25.0, 158.0, 652.0])
def test_the_energy_spectrum_gives_the_8785c_one_dimensional_spectra(L):
    s = 2.0
    for k1 in np.array([0.01, 0.3, 1.0, 3.0, 30.0]) / L:
        e11 = quad(lambda k: energy(k, s, L) / k * (1 - k1**2 / k**2), k1, np.inf, limit=400)[0]
        e22 = 0.5 * quad(lambda k: energy(k, s, L) / k * (1 + k1**2 / k**2), k1, np.inf, limit=400)[0]
        assert e11 == pytest.approx(phi_u(k1, s, L), rel=1e-7)
        assert e22 == pytest.approx(phi_vw(k1, s, L), rel=1e-7)
    # the line process's spectrum is E / (3 sigma^2), two-sided, of unit variance
    k = np.geomspace(1e-3, 1e3, 25) / L
    np.testing.assert_allclose(dfield.line_psd(k, L), energy(k, s, L) / (3 * s**2), rtol=1e-13)
    assert 2 * quad(lambda q: dfield.line_psd(q, L), 0, np.inf, limit=400)[0] == pytest.approx(1.0, rel=1e-9)


@pytest.mark.parametrize("L", [25.0, 652.0])
def test_line_correlation_is_the_turning_bands_transform_of_f_and_g(L):
    xi = np.array([0.0, 0.05, 0.3, 1.0, 2.0, 4.0]) * L
    # d/dr [r (f + 2g)/3] by central differences
    h = 1e-5 * L
    fd = [((r + h) * (f_ref(r + h, L) + 2 * g_ref(r + h, L)) - (r - h) * (f_ref(r - h, L) + 2 * g_ref(r - h, L)))
          / (3 * 2 * h) if r > 0 else 1.0 for r in xi]
    np.testing.assert_allclose(dfield.line_correlation(xi, L), fd, atol=1e-8)
    # the Fourier transform of the line spectrum
    # (QUADPACK's Fourier integral on [0, inf) for r > 0)
    ft = [2 * (quad(lambda k: dfield.line_psd(k, L), 0, np.inf)[0] if r == 0 else
               quad(lambda k: dfield.line_psd(k, L), 0, np.inf, weight="cos", wvar=r, limlst=200)[0]) for r in xi]
    np.testing.assert_allclose(dfield.line_correlation(xi, L), ft, atol=1e-7)


def test_the_angular_integral_of_the_line_correlation_is_f_and_g():
    """The identity the synthesis rests on: component c's correlation at separation r is
    int p_c(u) rho_z(u . r) du over the sphere with p_c = 3 (1 - u_c^2) / (8 pi). Quadrature
    with the pole along r (so rho_z's kink at u . r = 0 is at the end of the interval): twice
    the half sphere mu = u . r/|r| in [0, 1], Gauss-Legendre (100 nodes) x uniform azimuth."""
    L = 100.0
    x, w = np.polynomial.legendre.leggauss(100)
    mu, w = 0.5 * (x + 1), 0.5 * w
    ph = np.linspace(0, 2 * np.pi, 256, endpoint=False)
    M, P = np.meshgrid(mu, ph, indexing="ij")
    st = np.sqrt(1 - M**2)
    for sep in ([0, 0, 1.0], [1.0, 0, 0], [0, 1.0, 0], [0.6, 0, 0.8]):
        n = np.array(sep) / np.linalg.norm(sep)
        a = np.cross(n, [0.3, 0.5, 0.7])
        a /= np.linalg.norm(a)
        b = np.cross(n, a)
        u = st[..., None] * (np.cos(P)[..., None] * a + np.sin(P)[..., None] * b) + M[..., None] * n
        for c in range(3):
            dens = 3 / (8 * np.pi) * (1 - u[..., c] ** 2)
            for r in (0.2 * L, 0.6 * L, 1.5 * L):
                val = 2 * np.sum(dfield.line_correlation(M * r, L) * dens * w[:, None]) * (2 * np.pi / ph.size)
                assert val == pytest.approx(corr_ref(r * n, np.eye(3)[c], L)[0], abs=1e-10), (c, sep, r)


@pytest.mark.parametrize("L, ds", [(25.0, 0.5), (652.0, 0.5), (158.0, 2.0)])
def test_exact_discretisation_of_the_line_process(L, ds):
    F = dfield.line_filter(L, ds)
    # the continuous filter's response is the line spectrum
    for k in np.array([0.01, 0.5, 1.4, 10.0]) / L:
        H = F.C0 @ np.linalg.solve(1j * k * np.eye(3) - F.A, F.B[:, 0])
        assert abs(H) ** 2 / (2 * math.pi) == pytest.approx(dfield.line_psd(k, L), rel=1e-11)
    # unit stationary covariance, forward and backward, and unit output variance
    np.testing.assert_allclose(F.Phi @ F.Phi.T + F.G @ F.G.T, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(F.Phi.T @ F.Phi + F.Gb @ F.Gb.T, np.eye(3), atol=1e-14)
    assert F.C @ F.C == pytest.approx(1.0, rel=1e-12)
    assert np.all(np.triu(F.Phi, 1) == 0)
    # Van Loan: Qd = int_0^ds e^(A r) B B^T e^(A^T r) dr in the cascade coordinates
    n = 3
    Mb = np.zeros((2 * n, 2 * n))
    Mb[:n, :n] = -F.A
    Mb[:n, n:] = F.B @ F.B.T
    Mb[n:, n:] = F.A.T
    E = expm(Mb * ds)
    Phi0 = E[n:, n:].T
    Qd = Phi0 @ E[:n, n:]
    Tinv = np.linalg.inv(F.T)
    np.testing.assert_allclose(F.Phi, Tinv @ Phi0 @ F.T, atol=1e-13)
    Qn = Tinv @ Qd @ Tinv.T
    np.testing.assert_allclose(F.G @ F.G.T, Qn, atol=1e-13 + 1e-9 * np.abs(Qn).max())
    # autocorrelation at lag m ds: C Phi^m C^T = the line correlation
    for m in (1, 7, int(L / ds), int(3 * L / ds)):
        assert F.C @ np.linalg.matrix_power(F.Phi, m) @ F.C == pytest.approx(
            float(dfield.line_correlation(m * ds, L)), abs=1e-10)


def test_line_directions_and_their_quadrature():
    """For the module's direction sets (20 seeds, 64 lines), the angular sums reproduce f and g
    (r <= 0.6 L, any direction of separation) and the along-wind spectra: the deterministic
    part of the field's error."""
    L, worst_c, worst_psd = 1.0, 0.0, 0.0
    W = np.geomspace(0.3, 1000.0, 30) / L
    for seed in range(20):
        fld = dfield.DrydenField((1, 1, 1), (L, L, L), seed=seed)
        u, w = fld.directions, fld.weights
        assert np.allclose(np.linalg.norm(u, axis=1), 1) and np.all(u[:, 0] >= 0)
        np.testing.assert_allclose(w.sum(axis=0), 1.0, rtol=1e-14)
        for c in range(3):
            e = np.eye(3)[c]
            for sep in np.eye(3):
                r = np.linspace(0, 0.6, 13)[:, None] * sep
                val = dfield.line_correlation(r @ u.T, L) @ w[:, c]
                worst_c = max(worst_c, np.abs(val - corr_ref(r, e, L)).max())
            # one-sided spectrum along the wind axis (u . e_u = mu): sum_i w 2 psd(W/mu)/mu
            mu = np.abs(u[:, 0])
            val = (2 * dfield.line_psd(W[:, None] / mu, L) / mu) @ w[:, c]
            ref = phi_u(W, 1, L) if c == 0 else phi_vw(W, 1, L)
            worst_psd = max(worst_psd, np.abs(val / ref - 1).max())
    fig(f"direction quadrature, 64 lines, 20 seeds: correlation within {worst_c:.4f}, along-wind spectrum "
        f"within {100 * worst_psd:.1f} %")
    assert worst_c < 0.015
    assert worst_psd < 0.035


# ------------------------------------------------ realisations

def _field_along_the_wind(seed, sig, L, length, offsets, ds=1.0, step=4.0):
    """Components (N, S, 3) of a field sampled along the wind axis (x, from_rad = pi: the wind
    blows toward +x), at offsets (S, 3) (ft) from the path."""
    fld = dfield.DrydenField(sig, L, from_rad=math.pi, seed=seed, ds_ft=ds)
    x = np.arange(0.0, length, step)
    P = np.zeros((x.size, len(offsets), 3))
    P[..., 0] = x[:, None]
    P += np.asarray(offsets)[None, :, :]
    fld.cover(P)
    return fld.components(P)


def test_spatial_correlation_across_and_along_the_wind():
    """Moderate turbulence at the rotors' height in the hover example (158 ft: sigma 8.12,
    8.12, 5.06 ft/s; L 652, 652, 158 ft), separations 0-300 ft across the wind (y) and along
    it (x), 6 seeds x 60 L_u of path: the mean correlation of each component against the
    Dryden f and g. A seed's estimate scatters by up to 0.07 (w at 107 ft, 250 L_w of path;
    u at 300 ft), so the 0.08 tolerance on the mean of six is about 3 standard errors."""
    p = at.dryden_parameters(158.0, 30 * KT)
    sig, L = p[:3], p[3:]
    seps = np.array([0, 25, 50, 107, 150, 200, 300.0])
    dirs = {"across": np.array([0, 1.0, 0]), "along": np.array([1.0, 0, 0])}
    offsets = np.concatenate([seps[:, None] * d for d in dirs.values()])
    C = []
    for seed in range(6):
        c = _field_along_the_wind(seed, sig, L, 60 * L[0], offsets, ds=2.0)
        C.append([[np.corrcoef(c[:, 0, k], c[:, j, k])[0, 1] for k in range(3)] for j in range(len(offsets))])
    C = np.mean(C, axis=0)
    ref = np.stack([corr_ref(offsets, np.eye(3)[k], L[k]) for k in range(3)], axis=1)
    for j, o in enumerate(offsets):
        name = "across" if j < seps.size else "along"
        fig(f"{name} {np.linalg.norm(o):5.0f} ft: field u {C[j, 0]:.3f} v {C[j, 1]:.3f} w {C[j, 2]:.3f}; "
            f"Dryden {ref[j, 0]:.3f} {ref[j, 1]:.3f} {ref[j, 2]:.3f}")
    assert np.abs(C - ref).max() < 0.08
    # the helicopters' case: the lateral gust 107 ft across the wind correlates as f(107 ft) = 0.85
    assert f_ref(107.0, L[1]) == pytest.approx(0.848, abs=0.001)


@pytest.mark.slow
def test_variance_is_sigma_squared():
    """Six paths 10 L apart (independent), 1,000 L long each, L = 20 ft on every axis: the sample
    variance's standard error is sqrt(2 tau / T) / sqrt(6), about 2 % (tau ~ L), 1 % for the
    mean of four seeds; 5 % is 5 of them. The reference is sigma^2 times what linear
    interpolation between the grid's points keeps of a unit process whose correlation at one
    spacing is rho: E[(1-q)^2 + q^2 + 2 q (1-q) rho] over q uniform = 2/3 + rho/3 (rho of the
    line process at ds, from f and g written here: 0.978 at ds/L = 0.025)."""
    sig, L = (3.0, 2.0, 1.0), (20.0, 20.0, 20.0)
    v = []
    for seed in range(4):
        offsets = np.outer(np.arange(6) * 10 * L[0], [0, 1.0, 0])
        c = _field_along_the_wind(seed, sig, L, 1000 * L[0], offsets, ds=0.5, step=2.0)
        v.append(c.reshape(-1, 3).var(axis=0))
    ratio = np.mean(v, axis=0) / np.square(sig)
    ds, h = 0.5, 1e-6
    rho = ((ds + h) * (f_ref(ds + h, 20.0) + 2 * g_ref(ds + h, 20.0))
           - (ds - h) * (f_ref(ds - h, 20.0) + 2 * g_ref(ds - h, 20.0))) / (6 * h)
    kept = 2 / 3 + rho / 3
    fig(f"variance / sigma^2: u {ratio[0]:.4f} v {ratio[1]:.4f} w {ratio[2]:.4f} (interpolation keeps {kept:.4f})")
    np.testing.assert_allclose(ratio, kept, atol=0.05)
    assert kept > 0.97


def _hover(W, from_deg, sig, L, N, dt, seed, point=(0.0, 0.0, -50.0), velocity=(0.0, 0.0, 0.0), ds=0.5):
    t = np.arange(N) * dt
    r0, v = np.array(point), np.array(velocity)

    def positions(tk):
        return (r0 + np.outer(tk, v))[:, None, :]

    atmo = at.AtmosphereSpec(wind_speed_fps=W, wind_from_rad=math.radians(from_deg))
    spec = dfield.FieldSpec(sigma_fps=sig, L_ft=L, seed=seed, ds_ft=ds)
    ft = dfield.FormationTurbulence(t, positions, [dfield.PointGroup("body", 0, (0,), (0,))], spec, atmo)
    return t, ft, ft.at(t, positions(t))[:, 0, :]


@functools.lru_cache(maxsize=None)
def _half_legendre(n):
    x, w = np.polynomial.legendre.leggauss(n)  # (O(n^3): cached)
    return 0.5 * (x + 1), 0.5 * w


def field_psd(f, s, L, V, ds, longitudinal, nodes=600):
    """One-sided PSD per Hz that a body crossing the field at V (ft/s) along a unit vector e
    meets, written from the construction's ensemble: lines of direction u weigh 1 - (u.e_c)^2
    (e_c the component's axis), a line crossed at V mu (mu = |u.e|) shows its spectrum
    E/(3 sigma^2) at 2 pi f/(V mu), linear interpolation on a grid of spacing ds passes
    sinc^4(pi f ds/(V mu)). Over the sphere, with mu the polar coordinate about e, the weight
    averages to 1 - mu^2 for the component along e (longitudinal) and (1 + mu^2)/2 across it.
    ds = 0 gives the 8785C spectrum exactly (checked below)."""
    mu, w = _half_legendre(nodes)
    q = 1.5 * (1 - mu**2) if longitudinal else 0.75 * (1 + mu**2)
    k = 2 * math.pi * np.asarray(f, float)[:, None] / V
    line = energy(k / mu, s, L) / (3 * s**2) * 2 / mu  # one-sided, along the body's path
    interp = np.sinc(k * ds / (2 * math.pi * mu)) ** 4  # numpy's sinc(x) = sin(pi x)/(pi x)
    return (2 * math.pi / V) * s**2 * (line * interp * q) @ w


def test_the_field_psd_reference_is_the_8785c_spectrum_without_interpolation():
    f = np.geomspace(0.005, 5.0, 30)
    for L in (40.0, 650.0):
        np.testing.assert_allclose(field_psd(f, 2.0, L, 30.0, 0.0, True),
                                   2 * math.pi * phi_u(2 * math.pi * f / 30, 2.0, L) / 30, rtol=1e-6)
        np.testing.assert_allclose(field_psd(f, 2.0, L, 30.0, 0.0, False),
                                   2 * math.pi * phi_vw(2 * math.pi * f / 30, 2.0, L) / 30, rtol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("case", ["hover in a wind", "flight across the wind axis"])
def test_temporal_psd_of_a_body_moving_through_the_field(case):
    """A body crossing the field at V = 30 ft/s: Welch PSD (nperseg 2**13, two seeds of 2**18
    steps at 0.02 s: 64 segments) against ``field_psd`` (the 8785C spectrum at V through the
    interpolation on the field's grid, ds = 0.44 ft here: 0.93 of it at 2.5 Hz for u) in 8 log
    bands from max(0.3 V/(2 pi L), 4 bins) to 2.5 Hz. L = 120, 120, 40 ft (scaled down so that
    a record crosses 1,300 L_u). Each band within the directions' quadrature error (3.5 %
    along the wind axis, 8 % across it: test_line_directions_and_their_quadrature) plus three
    standard errors of its estimate (6 % in the lowest band, under 1 % at the top).
    Hover in a wind: the body sits still, the air moves at W = 30 ft/s from 0 deg: u_g is
    longitudinal, v_g and w_g transverse (8785C). Flight across: calm air, the body flies at
    30 ft/s along +y, across the wind axis of from_deg = 0: the field's u_g is then seen
    across (the transverse form with L_u) and v_g along (the longitudinal form with L_v)."""
    sig, L = (4.0, 3.0, 2.0), (120.0, 120.0, 40.0)
    V, dt, N, nper = 30.0, 0.02, 2**18, 2**13
    G = 0.0
    for seed in (3, 4):
        if case == "hover in a wind":
            t, ft, turb = _hover(V, 0.0, sig, L, N, dt, seed=seed)
            along, quad_err = 0, 0.035
        else:
            t, ft, turb = _hover(0.0, 0.0, sig, L, N, dt, seed=seed, velocity=(0.0, V, 0.0))
            along, quad_err = 1, 0.08
        assert ft.groups[0]["slowest_fps"] == pytest.approx(V, rel=1e-9)
        f, Gs = welch(turb @ at._turbulence_axes(0.0).T, fs=1 / dt, nperseg=nper, axis=0)
        G = G + Gs / 2
    ds = ft.groups[0]["ds_ft"]  # min(L_w/50, 0.0444 V/3 Hz, 0.5 ft) = 0.44 ft
    assert ds <= 0.5
    for c in range(3):
        lo = max(0.3 * V / (2 * math.pi * L[c]), 4 * f[1])
        k = (f >= lo) & (f <= 2.5)
        Gt = np.zeros_like(f)
        Gt[k] = field_psd(f[k], sig[c], L[c], V, ds, c == along)
        r, se = band_ratios(f[k], G[k, c], Gt[k], lo, 2.5, 8, 2 * N // nper)
        fig(f"{case}: {'uvw'[c]}_g PSD / expected in 8 bands: {np.round(r, 3)} (standard errors "
            f"{100 * se.max():.0f}-{100 * se.min():.1f} %)")
        # the quadrature's bias plus three standard errors of the estimate
        assert np.all(np.abs(r - 1) < quad_err + 3 * se), (c, r)


# ------------------------------------------------ reproducibility and the formation

def test_same_seed_same_field_another_seed_another():
    sig, L = (5.0, 4.0, 3.0), (300.0, 300.0, 60.0)
    P = np.random.default_rng(0).uniform(-500, 500, (200, 3))
    a = dfield.DrydenField(sig, L, 0.3, seed=11)
    a.cover(P)
    b = dfield.DrydenField(sig, L, 0.3, seed=11)
    b.cover(P)
    b.cover(P * 3.0)  # a larger region: the same values where both reach
    c = dfield.DrydenField(sig, L, 0.3, seed=12)
    c.cover(P)
    k = dfield.DrydenField(sig, L, 0.3, seed=11, key=1)
    k.cover(P)
    va, vb, vc, vk = a(P), b(P), c(P), k(P)
    np.testing.assert_allclose(va, vb, atol=1e-5)  # float32 records
    assert np.abs(va - vc).max() > 1.0 and np.abs(va - vk).max() > 1.0
    e = dfield.DrydenField(sig, L, 0.3, seed=11)
    e.cover(P)
    assert np.array_equal(e(P), va)  # bit-identical from the same seed and region
    # linear in the sigmas, and components along the turbulence axes
    d = dfield.DrydenField(tuple(2 * s for s in sig), L, 0.3, seed=11)
    d.cover(P)
    np.testing.assert_allclose(d.components(P), 2 * a.components(P), rtol=1e-6, atol=1e-5)
    np.testing.assert_allclose(a(P), a.components(P) @ at._turbulence_axes(0.3), atol=1e-12)
    # outside the region: an error, not a silent value
    with pytest.raises(ValueError, match="outside the region"):
        a(P * 10.0)


def test_formation_groups_heights_scales_and_convection():
    """Three groups at 158, 99 and 25 ft in a 10-kt wind with log shear (z0 = 2 ft): each gets
    the 8785C parameters of its own height and is convected at its own mean wind
    (u(h) = W20 ln(h/z0)/ln(20/z0)); the helicopters' group has the lengths at 158 ft, the
    load L_w = 25 ft."""
    W20 = 10 * KT
    heights = {"helicopters": 158.0, "bar": 98.7, "load": 25.0}
    pts = np.array([[38.9, 37.6, -158.0], [-37.0, -38.3, -158.0], [0, 0, -98.7], [0, 0, -25.0]])
    t = np.arange(400) * 0.05

    def positions(tk):
        return np.broadcast_to(pts, (tk.size, 4, 3)).copy()

    groups = [dfield.PointGroup("helicopters", 0, (0, 1), (0, 1)), dfield.PointGroup("bar", 1, (2,), (2,)),
              dfield.PointGroup("load", 2, (3,), (3,))]
    atmo = at.AtmosphereSpec(wind_speed_fps=W20, wind_from_rad=math.radians(135.0), shear="log", z0_ft=2.0)
    ft = dfield.FormationTurbulence(t, positions, groups, dfield.FieldSpec(W20_fps=30 * KT, seed=1), atmo)
    for g in ft.groups:
        h = heights[g["name"]]
        q = 0.177 + 0.000823 * h
        p = g["parameters"]
        assert g["height_ft"] == pytest.approx(h)
        assert p.L_u == pytest.approx(h / q**1.2, rel=1e-12) and p.L_w == pytest.approx(h)
        assert p.sigma_w == pytest.approx(0.1 * 30 * KT) and p.sigma_u == pytest.approx(0.1 * 30 * KT / q**0.4)
        assert g["slowest_fps"] == pytest.approx(W20 * math.log(h / 2.0) / math.log(10.0), rel=1e-9)
        assert g["grid_speed_fps"] == pytest.approx(g["slowest_fps"], rel=1e-9)  # a steady hover
    # the air mass moves toward -45 deg (from 135): after t the field has moved u(h) t that way
    xi = ft.field_positions(t, positions(t))
    u_load = W20 * math.log(25.0 / 2.0) / math.log(10.0)
    np.testing.assert_allclose(xi[2][-1, 0] - xi[2][0, 0], -u_load * t[-1] * np.array([1, -1, 0]) / math.sqrt(2),
                               rtol=1e-9, atol=1e-9)
    turb = ft.at(t, positions(t))
    assert np.abs(turb[:, 0] - turb[:, 1]).max() > 0.5     # two helicopters, two gusts
    assert np.abs(turb[:, 2] - turb[:, 3]).max() > 0.5


def test_calm_hover_sees_the_field_pass_at_the_floor_speed():
    t, ft, turb = _hover(0.0, 30.0, (3, 3, 2), (100, 100, 50), 2000, 0.05, seed=2)
    xi = ft.field_positions(t, np.zeros((t.size, 1, 3)))[0][:, 0]
    # the body moves through the air mass at V_min = 10 ft/s toward where the wind would come from
    np.testing.assert_allclose(np.gradient(xi, t, axis=0)[5:-5],
                               np.tile(10 * np.array([math.cos(math.radians(30)), math.sin(math.radians(30)), 0]),
                                       (t.size - 10, 1)), atol=1e-9)
    assert np.std(turb[:, 2]) > 0.3  # the gusts do not freeze


def test_a_long_mission_coarsens_the_grid_with_a_warning():
    sig, L = (3.0, 3.0, 2.0), (300.0, 300.0, 100.0)
    t = np.arange(2000) * 0.5
    atmo = at.AtmosphereSpec(wind_speed_fps=30.0)

    def positions(tk):
        return np.zeros((tk.size, 1, 3))

    g = [dfield.PointGroup("body", 0, (0,), (0,))]
    fine = dfield.FormationTurbulence(t, positions, g, dfield.FieldSpec(sigma_fps=sig, L_ft=L), atmo)
    ds = fine.groups[0]["ds_ft"]
    assert not fine.warnings and fine.scale == 1
    small = fine.nbytes // 3
    coarse = dfield.FormationTurbulence(t, positions, g, dfield.FieldSpec(sigma_fps=sig, L_ft=L, max_bytes=small),
                                        atmo)
    assert coarse.scale == 4 and coarse.groups[0]["ds_ft"] == 4 * ds and coarse.nbytes <= small
    assert len(coarse.warnings) == 1 and f"4 times coarser ({4 * ds:.2g} ft)" in coarse.warnings[0]
    # the coarser grid resolves a quarter of the frequency (the warning's figure)
    assert coarse.groups[0]["resolved_hz"] == pytest.approx(fine.groups[0]["resolved_hz"] / 4)
    # a small scale length refines the grid: 50 cells per L
    short = dfield.FormationTurbulence(t[:200], positions, g, dfield.FieldSpec(sigma_fps=sig, L_ft=(300, 300, 10)),
                                       atmo)
    assert short.groups[0]["ds_ft"] == pytest.approx(0.2)
    assert np.std(coarse.at(t, positions(t))[:, 0, 0]) > 0.5


def test_bad_arguments():
    with pytest.raises(ValueError, match="sigma_fps"):
        dfield.DrydenField((1, 2), (1, 2, 3))
    with pytest.raises(ValueError, match="L_ft"):
        dfield.DrydenField((1, 2, 3), (1, 0, 3))
    with pytest.raises(ValueError, match="seed"):
        dfield.DrydenField((1, 2, 3), (1, 2, 3), seed=-1)
    with pytest.raises(ValueError, match="lines"):
        dfield.DrydenField((1, 2, 3), (1, 2, 3), lines=0)
    with pytest.raises(ValueError, match="covers no region"):
        dfield.DrydenField((1, 2, 3), (1, 2, 3))(np.zeros((1, 3)))
    with pytest.raises(ValueError, match="W20_fps"):
        dfield.FieldSpec()
    with pytest.raises(ValueError, match="L"):
        dfield.line_filter(-1.0)
