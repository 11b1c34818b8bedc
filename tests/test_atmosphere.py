"""Tests of twinlift.air.atmosphere (steady wind and shear, Dryden turbulence, 1-cosine gusts).

Each test compares the module with something computed independently of it: closed forms written
out here, the tables of the reference note (/work/shared/reference/atmosphere-and-envelope.md,
tables 1.4 and 2.1), scipy quadrature, scipy's discrete Lyapunov solver, a brute-force loop of the
filter recurrence, Welch spectra of long records. The figures quoted in docs/atmosphere.md are printed by
``pytest -s`` (lines starting with "FIG").
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, quad_vec
from scipy.linalg import expm, solve_discrete_lyapunov
from scipy.signal import welch

from twinlift.air import atmosphere as at

KT = 1852.0 / 1097.28  # ft/s per knot: 1 kt = 1852 m/h, 1 ft = 0.3048 m, 0.3048 * 3600 = 1097.28


def fig(*args):
    print("FIG", *args)


# ----------------------------------------------------------------------------- parameters


def test_dryden_parameters_against_table():
    # Reference note table 1.4 (values computed by its author, 4 significant figures). Tolerance:
    # half a unit of the last printed digit (0.05 ft, 0.005), i.e. the table's own rounding.
    table_L_u = {20: 143.6, 50: 310.8, 100: 505.2, 200: 725.8, 500: 944.7}
    table_ratio = {20: 1.93, 50: 1.84, 100: 1.72, 200: 1.54, 500: 1.24}
    W20 = 30.0 * KT
    for h in table_L_u:
        p = at.dryden_parameters(h, W20)
        assert abs(p.L_u - table_L_u[h]) <= 0.05
        assert p.L_v == p.L_u
        assert p.L_w == h
        assert p.sigma_w == pytest.approx(0.1 * W20, rel=1e-15)
        assert p.sigma_v == p.sigma_u
        assert abs(p.sigma_u / p.sigma_w - table_ratio[h]) <= 0.005
    # hand evaluation at 20 ft: q = 0.177 + 0.01646 = 0.19346; written as exp/log so that it does
    # not repeat the module's expression (agreement to round-off, 1e-12)
    q = 0.19346
    L_hand = 20.0 * math.exp(-1.2 * math.log(q))
    assert at.dryden_parameters(20.0, W20).L_u == pytest.approx(L_hand, rel=1e-12)
    # continuity at 1000 ft: 0.177 + 0.823 = 1 exactly, so L_u = L_w = h and sigma_u = sigma_w
    p = at.dryden_parameters(1000.0, W20)
    assert p.L_u == pytest.approx(1000.0, rel=1e-12) and p.L_w == 1000.0
    assert p.sigma_u == pytest.approx(p.sigma_w, rel=1e-12)
    # the clamp to [10, 1000] ft
    assert at.dryden_parameters(2.0, W20) == at.dryden_parameters(10.0, W20)
    assert at.dryden_parameters(3000.0, W20) == at.dryden_parameters(1000.0, W20)
    # vectorised
    arr = at.dryden_parameters(np.array([20.0, 500.0]), W20)
    assert arr.L_u.shape == (2,) and abs(arr.L_u[1] - 944.7) <= 0.05


def test_intensity_levels():
    # exact knot definition; the note gives W20 = 25.3 / 50.6 / 76.0 ft/s and
    # sigma_w = 2.53 / 5.06 / 7.60 ft/s (rounded to 3 significant figures, hence 0.05 / 0.005)
    assert at.KT_TO_FPS == pytest.approx(1.6878098571011957, rel=1e-15)
    for level, w20, sw in (("light", 25.3, 2.53), ("moderate", 50.6, 5.06), ("severe", 76.0, 7.60)):
        W20 = at.INTENSITY_W20_KT[level] * at.KT_TO_FPS
        assert abs(W20 - w20) <= 0.05
        assert abs(at.dryden_parameters(50.0, W20).sigma_w - sw) <= 0.005
    with pytest.raises(TypeError):
        at.INTENSITY_W20_KT["light"] = 10.0  # read-only constant


# ----------------------------------------------------------------------------- shear, direction


def test_log_shear_table_and_direction():
    # Reference note table 2.1 (2 decimals, hence 0.005), and the equivalent closed form
    # u/W20 = 1 + ln(h/20)/ln(20/z0) (agreement to round-off, 1e-13).
    table = {0.15: (0.61, 0.86, 1.19, 1.33, 1.47), 2.0: (0.18, 0.70, 1.40, 1.70, 2.00)}
    heights = np.array([3.0, 10.0, 50.0, 100.0, 200.0])
    for z0, ratios in table.items():
        pts = np.stack([np.zeros(5), np.zeros(5), -heights], axis=1)
        W = at.steady_wind(pts, 10.0, 0.0, shear="log", z0_ft=z0)
        got = -W[:, 0] / 10.0  # wind from 0 rad blows toward -x
        assert np.all(np.abs(got - np.array(ratios)) <= 0.005)
        np.testing.assert_allclose(got, 1.0 + np.log(heights / 20.0) / np.log(20.0 / z0), rtol=1e-13)
        # W20 is the speed at 20 ft exactly
        assert at.shear_factor(20.0, "log", z0) == pytest.approx(1.0, abs=1e-15)
    # clamp to [3, 1000] ft (engineering choice): below 3 ft and at/below ground = 3 ft value
    f = at.shear_factor(np.array([-5.0, 0.0, 1.0, 3.0, 1000.0, 5000.0]), "log", 2.0)
    assert f[0] == f[1] == f[2] == f[3] and f[4] == f[5]
    # direction convention: from 0 -> toward -x (north wind blows south); from pi/2 -> toward -y
    p = np.array([0.0, 0.0, -100.0])
    np.testing.assert_allclose(at.steady_wind(p, 20.0, 0.0), [-20.0, 0.0, 0.0], atol=1e-14)
    np.testing.assert_allclose(at.steady_wind(p, 20.0, math.pi / 2), [0.0, -20.0, 0.0], atol=1e-14)
    # uniform profile and broadcasting over (..., 3)
    pts = np.zeros((4, 5, 3))
    pts[..., 2] = -np.linspace(1, 900, 5)
    W = at.steady_wind(pts, 7.0, 1.0)
    assert W.shape == (4, 5, 3)
    np.testing.assert_allclose(W[..., 0], -7.0 * math.cos(1.0), rtol=1e-15)


# ----------------------------------------------------------------------------- spectra, filters


@pytest.mark.parametrize("sigma,L", [(1.0, 20.0), (3.7, 143.6), (9.0, 1000.0)])
def test_psd_integrals(sigma, L):
    # quadrature in x = L Omega (tails on [0, inf) handled by quad's transformation); quad's error
    # estimate is ~1e-10, so 1e-8 relative is safe and far below any normalisation error (factor 2, pi)
    for psd in (at.psd_longitudinal, at.psd_transverse):
        val, err = quad(lambda x: psd(x / L, sigma, L) / L, 0.0, np.inf, epsabs=0, epsrel=1e-11, limit=200)
        assert val == pytest.approx(sigma**2, rel=1e-8)


def test_mil_hdbk_1797_form_gives_the_same_spectrum():
    # MIL-HDBK-1797 writes Phi_v,w = sigma^2 (2L'/pi)(1 + 12 (L' Omega)^2)/(1 + 4 (L' Omega)^2)^2 with
    # L' = L/2 (reference note 1.1): the same function as the 8785C form (algebra, round-off 1e-13)
    L, sigma = 310.8, 4.2
    Om = np.geomspace(1e-6, 10.0, 200)
    Lh = L / 2
    phi_1797 = sigma**2 * (2 * Lh / math.pi) * (1 + 12 * (Lh * Om) ** 2) / (1 + 4 * (Lh * Om) ** 2) ** 2
    np.testing.assert_allclose(at.psd_transverse(Om, sigma, L), phi_1797, rtol=1e-13)


@pytest.mark.parametrize("kind,psd", [("longitudinal", at.psd_longitudinal),
                                      ("transverse", at.psd_transverse)])
def test_forming_filter_response_is_the_spectrum(kind, psd):
    # |C (j Omega - A)^-1 B|^2 / pi (one-sided PSD of unit-intensity white noise is 1/pi per rad/ft)
    # against the analytic spectrum; linear algebra on 1x1/2x2 systems, round-off only (1e-12)
    L = 310.8
    A, B, C = at.continuous_filter(kind, L)
    n = A.shape[0]
    for Om in np.geomspace(1e-5, 10.0, 40):
        H = C @ np.linalg.solve(1j * Om * np.eye(n) - A, B[:, 0])
        assert abs(H) ** 2 / math.pi == pytest.approx(psd(Om, 1.0, L), rel=1e-12)
    # continuous Lyapunov: stationary covariance is the identity (the states are scaled so)
    np.testing.assert_allclose(A + A.T + B @ B.T, 0.0, atol=1e-15)


@pytest.mark.parametrize("L,ds", [(20.0, 0.5), (143.6, 0.5), (1000.0, 0.5), (50.0, 3.7)])
def test_exact_discretisation(L, ds):
    for kind in ("longitudinal", "transverse"):
        f = at.discrete_filter(kind, L, ds)
        A, B, C = at.continuous_filter(kind, L)
        n = A.shape[0]
        # Van Loan against brute-force quadrature of the covariance integral (quad_vec error 1e-13)
        Qq, _ = quad_vec(lambda r: expm(A * r) @ B @ B.T @ expm(A.T * r), 0.0, ds, epsabs=1e-15, epsrel=1e-12)
        np.testing.assert_allclose(f.Qd, Qq, rtol=1e-9, atol=1e-15)
        # unit stationary covariance => Qd = I - Phi Phi^T (independent identity; the subtraction
        # loses ~eps / (ds/L) relative, hence 1e-12 absolute)
        np.testing.assert_allclose(f.Qd, np.eye(n) - f.Phi @ f.Phi.T, atol=1e-12)
        np.testing.assert_allclose(f.G @ f.G.T, f.Qd, atol=1e-15)
        # discrete Lyapunov solution P = Phi P Phi^T + G G^T: var = C P C^T = 1 (sigma = 1) to 1e-10
        P = solve_discrete_lyapunov(f.Phi, f.G @ f.G.T, method="direct")
        assert C @ P @ C == pytest.approx(1.0, abs=1e-10)
        np.testing.assert_allclose(P, np.eye(n), atol=1e-10)
        # autocorrelation at lag m ds: C Phi^m P C^T against the continuous closed forms
        # R_u = exp(-xi/L), R_v,w = (1 - xi/2L) exp(-xi/L) (round-off, 1e-10)
        for m in (1, 7, 100, 2000):
            xi = m * ds
            R = C @ np.linalg.matrix_power(f.Phi, m) @ P @ C
            expected = math.exp(-xi / L) * (1.0 if kind == "longitudinal" else 1.0 - xi / (2 * L))
            assert R == pytest.approx(expected, abs=1e-10)
    # transverse transition matrix in closed form: expm(A h) = e^-h (I + h (A L + I)), h = ds/L
    f = at.discrete_filter("transverse", L, ds)
    h = ds / L
    N = np.array([[1.0, 1.0], [-1.0, -1.0]])
    np.testing.assert_allclose(f.Phi, math.exp(-h) * (np.eye(2) + h * N), rtol=1e-13, atol=1e-16)
    assert f.Phi[0, 0] == pytest.approx(math.exp(-h) * (1 + h), rel=1e-14)
    fu = at.discrete_filter("longitudinal", L, ds)
    assert fu.Phi[0, 0] == pytest.approx(math.exp(-h), rel=1e-14)
    assert fu.G[0, 0] == pytest.approx(math.sqrt(1.0 - math.exp(-2 * h)), rel=1e-12)


def test_record_matches_brute_force_recurrence():
    # the Schur-basis lfilter passes against plain Python loops with the same draws: forward
    # from s = 0, x[k+1] = Phi x[k] + G eta[k] (x0 first, then eta row by row), and backward
    # to negative s with the reversed-time model x[k-1] = Phi^T x[k] + G_b xi[k],
    # G_b G_b^T = I - Phi^T Phi, from the same x0; round-off only (1e-11 relative to sigma)
    sig = (2.0, 3.0, 1.5)
    Ls = (143.6, 143.6, 20.0)
    rec = at.TurbulenceRecord(*sig, *Ls, s_min=-10.0, s_max=990.0, seed=42)
    assert rec.n == 2001 and rec.s[0] == -10.0 and rec.s[-1] == 990.0
    seeds = np.random.SeedSequence(42).spawn(3)
    for c, kind in enumerate(("longitudinal", "transverse", "transverse")):
        f = at.discrete_filter(kind, Ls[c], 0.5)
        rng = np.random.default_rng(seeds[c])
        ss = seeds[c]
        back = np.random.default_rng(np.random.SeedSequence(ss.entropy, spawn_key=(*ss.spawn_key, 2**31)))
        nx = f.Phi.shape[0]
        x0 = rng.standard_normal(nx)
        eta = rng.standard_normal((1980, nx))
        xi = back.standard_normal((20, nx))
        Gb = np.linalg.cholesky(np.eye(nx) - f.Phi.T @ f.Phi)
        y = np.empty(rec.n)
        x = x0.copy()
        for k in range(1981):
            y[20 + k] = f.C @ x
            if k < 1980:
                x = f.Phi @ x + f.G @ eta[k]
        x = x0.copy()
        for k in range(1, 21):
            x = f.Phi.T @ x + Gb @ xi[k - 1]
            y[20 - k] = f.C @ x
        np.testing.assert_allclose(rec.values[:, c], sig[c] * y, rtol=0, atol=1e-11 * sig[c])
    # linear interpolation between grid points
    s = np.array([[-10.0, 0.25], [989.75, 990.0]])
    v = rec(s)
    assert v.shape == (2, 2, 3)
    np.testing.assert_allclose(v[0, 1], 0.5 * (rec.values[20] + rec.values[21]), rtol=1e-14)
    np.testing.assert_array_equal(v[1, 1], rec.values[-1])


def test_record_does_not_depend_on_its_span():
    # the realisation is anchored at s = 0: two records of one seed with different spans agree
    # bit for bit where they overlap, so a mission's turbulence at a given path coordinate
    # depends on its seed only (not on how far the mission reaches)
    a = at.TurbulenceRecord(2.0, 2.0, 1.0, 300.0, 300.0, 50.0, s_min=-500.0, s_max=2000.0, seed=7)
    b = at.TurbulenceRecord(2.0, 2.0, 1.0, 300.0, 300.0, 50.0, s_min=-100.0, s_max=9000.0, seed=7)
    s = np.arange(-100.0, 2000.0, 0.5)
    np.testing.assert_array_equal(a(s), b(s))


@pytest.mark.slow  # 9.5 s: long turbulence records; the fast tier keeps the spectra and the seeds
def test_reversed_time_part_is_the_same_process():
    # the backward half must have the forward half's statistics: variance sigma^2 and the
    # lag-one correlation across s = 0 (one forward and one backward step from x0) equal to the
    # exact autocorrelation exp(-ds/L) (u); estimated over 4000 seeds, standard error 1/sqrt(4000)
    # = 1.6 %, tolerance 5 %
    L, ds = 40.0, 0.5
    prod, var = [], []
    for seed in range(4000):
        rec = at.TurbulenceRecord(1.0, 1.0, 1.0, L, L, L, s_min=-ds, s_max=ds, seed=seed, ds=ds)
        u = rec.values[:, 0]
        prod.append(u[0] * u[2])
        var.append(u[0] ** 2)
    assert np.mean(var) == pytest.approx(1.0, rel=0.06)
    assert np.mean(prod) == pytest.approx(math.exp(-2 * ds / L), rel=0.06)


# ----------------------------------------------------------------------------- statistics


def test_long_record_variance():
    # h = 20 ft, moderate (W20 = 30 kt): L_u = L_v = 143.6 ft, L_w = 20 ft. Record length 4000 L_u
    # (574,000 ft, 1.15 M samples). Relative standard error of a sample variance ~ sqrt(2 tau_c / T),
    # tau_c = integral of rho^2 over (-inf, inf)/2: = L for u (2.2 % here), 0.625 L for v, w
    # (1.8 % for v, 0.7 % for w). The 10 % tolerance is > 4.5 standard errors for every component.
    p = at.dryden_parameters(20.0, 30.0 * KT)
    rec = at.TurbulenceRecord(*p, s_min=0.0, s_max=4000.0 * p.L_u, seed=2024)
    ratio = rec.values.var(axis=0) / np.array(p[:3]) ** 2
    fig("variance ratio u v w (h=20 ft, 4000 L_u):", np.round(ratio, 4))
    assert np.all(np.abs(ratio - 1.0) < 0.10)
    # the mean is ~0 too: standard error sigma sqrt(2 L / T) = 0.022 sigma for u; 0.1 sigma is > 4 s.e.
    assert np.all(np.abs(rec.values.mean(axis=0)) < 0.1 * np.array(p[:3]))


def _band_ratios(f, G_est, G_true, f_lo, f_hi, n_bands=12):
    m = (f >= f_lo) & (f <= f_hi)
    r = G_est[m] / G_true[m]
    edges = np.geomspace(f_lo, f_hi, n_bands + 1)
    edges[-1] *= 1.0 + 1e-12
    bands = np.array([r[(f[m] >= a) & (f[m] < b)].mean() for a, b in zip(edges[:-1], edges[1:])])
    return float(np.median(r)), bands


def test_record_welch_psd():
    # Note's recipe 1.8(4): Welch (Hann, nperseg 2**14 = 8192 ft = 205 L) of a 2**21-sample record
    # (about 26,000 L, 255 half-overlapping segments: per-bin standard error ~6.5 %), against the
    # analytic one-sided PSD in cycles/ft, G(f) = 2 pi Phi(2 pi f), over f = 0.1/(2 pi L) ...
    # Nyquist/5, split into 12 log-spaced bands (>= 2 bins each: band s.e. <= 5 %). The median ratio
    # must be within 5 % and every band mean within 25 % (>= 5 standard errors). Aliasing of the
    # f^-2 tail raises the sampled spectrum by ~3 % at Nyquist/5 (a property of exact sampling,
    # not an error).
    L, ds, n = 40.0, 0.5, 2**21
    sig = (3.0, 2.0, 1.0)
    rec = at.TurbulenceRecord(*sig, L, L, L, s_min=0.0, s_max=(n - 1) * ds, seed=11)
    assert rec.n == n
    f, G = welch(rec.values, fs=1.0 / ds, nperseg=2**14, axis=0)
    f_lo, f_hi = 0.1 / (2 * math.pi * L), 0.2 * (0.5 / ds)
    for c, psd in enumerate((at.psd_longitudinal, at.psd_transverse, at.psd_transverse)):
        Gt = 2 * math.pi * psd(2 * math.pi * f, sig[c], L)
        med, bands = _band_ratios(f, G[:, c], Gt, f_lo, f_hi)
        # the spectrum of the sampled process is the aliased one, sum over k of G(|f + k fs|)
        fs = 1.0 / ds
        Ga = Gt + sum(2 * math.pi * (psd(2 * math.pi * (k * fs + f), sig[c], L)
                                     + psd(2 * math.pi * (k * fs - f), sig[c], L)) for k in range(1, 2001))
        med_a, _ = _band_ratios(f, G[:, c], Ga, f_lo, f_hi)
        fig(f"spatial Welch/analytic comp {c}: median {med:.4f} (vs aliased {med_a:.4f}), "
            f"bands {bands.min():.3f}..{bands.max():.3f}")
        assert abs(med - 1.0) < 0.05
        assert np.all(np.abs(bands - 1.0) < 0.25)
        # sharper: against the aliased spectrum the median of ~1600 bins (s.e. ~0.3 %) is within 2 %
        assert abs(med_a - 1.0) < 0.02


def test_hover_in_wind_temporal_psd():
    # A reference point hovering at 50 ft in a steady wind W = 40 ft/s samples the frozen field at
    # s = W t, so the temporal PSD is Phi(omega/W)/W, i.e. G(f) = (2 pi / W) Phi(2 pi f / W) per Hz.
    # dt = 0.0125 s (the simulator's step) and W dt = 0.5 ft = ds, so samples fall on the grid.
    # 2**21 steps (26,200 s, 21,000 L_w/W); Welch nperseg 2**15 (409.6 s, 128 segments), band
    # 0.1 W/(2 pi L) ... Nyquist/5 = 8 Hz, 12 bands (>= 5 bins each). Same tolerances as above.
    W, dt, N = 40.0, 0.0125, 2**21
    t = np.arange(N) * dt
    ref = np.zeros((N, 3))
    ref[:, 2] = -50.0
    spec = at.AtmosphereSpec(wind_speed_fps=W, wind_from_rad=0.0,
                             turbulence=at.TurbulenceSpec(W20_fps=30.0 * KT, height_ft=50.0, seed=5))
    out = at.air_velocity(t, ref[:, None, :], ref, spec)
    p = spec.turbulence.parameters()
    # s_ref is a cumulative trapezoid sum of 2**21 terms: round-off grows to ~N eps s (2e-11 rel)
    np.testing.assert_allclose(out.s_ref_ft, W * t, rtol=1e-10)
    np.testing.assert_allclose(out.e_hat, np.tile([1.0, 0.0, 0.0], (N, 1)), atol=1e-15)
    # components: w_g = z component (down); u_g along the wind (toward -x here)
    series = {"w": out.turbulence[:, 0, 2], "u": -out.turbulence[:, 0, 0], "v": -out.turbulence[:, 0, 1]}
    f, G = welch(np.stack(list(series.values()), axis=1), fs=1.0 / dt, nperseg=2**15, axis=0)
    cases = {"w": (at.psd_transverse, p.sigma_w, p.L_w), "u": (at.psd_longitudinal, p.sigma_u, p.L_u),
             "v": (at.psd_transverse, p.sigma_v, p.L_v)}
    for c, (name, (psd, s, L)) in enumerate(cases.items()):
        Gt = (2 * math.pi / W) * psd(2 * math.pi * f / W, s, L)
        f_lo = 0.1 * W / (2 * math.pi * L)
        med, bands = _band_ratios(f, G[:, c], Gt, max(f_lo, 4 * f[1]), 0.2 * 0.5 / dt)
        fig(f"hover temporal Welch/analytic {name}_g: median {med:.4f}, "
            f"bands {bands.min():.3f}..{bands.max():.3f}")
        if name == "w":  # the brief's check; u and v share the same code path, checked loosely
            assert abs(med - 1.0) < 0.05
            assert np.all(np.abs(bands - 1.0) < 0.25)
        else:
            assert abs(med - 1.0) < 0.10


# ----------------------------------------------------------------------------- reproducibility


def test_seeds_and_streams():
    args = (2.0, 2.0, 1.0, 143.6, 143.6, 20.0, 0.0, 5000.0)
    a = at.TurbulenceRecord(*args, seed=7)
    b = at.TurbulenceRecord(*args, seed=7)
    assert np.array_equal(a.values, b.values)  # bit-identical
    c = at.TurbulenceRecord(*args, seed=8)
    assert not np.any(np.all(a.values == c.values, axis=0))  # every component differs
    # an int seed is SeedSequence(seed).spawn(3), one stream per component
    d = at.TurbulenceRecord(*args, seed=tuple(np.random.SeedSequence(7).spawn(3)))
    assert np.array_equal(a.values, d.values)
    # changing the w stream leaves u and v bit-identical
    e1 = at.TurbulenceRecord(*args, seed=(1, 2, 3))
    e2 = at.TurbulenceRecord(*args, seed=(1, 2, 4))
    assert np.array_equal(e1.values[:, :2], e2.values[:, :2])
    assert not np.array_equal(e1.values[:, 2], e2.values[:, 2])
    # a longer record starts with the same samples; sigma scales the record linearly
    f = at.TurbulenceRecord(*args[:7], 9000.0, seed=7)
    assert np.array_equal(f.values[: a.n], a.values)
    g = at.TurbulenceRecord(4.0, 2.0, 3.0, *args[3:], seed=7)
    np.testing.assert_allclose(g.values, a.values * np.array([2.0, 1.0, 3.0]), rtol=1e-15)


# ----------------------------------------------------------------------------- gusts


def test_gust_profile_shape():
    # 1-cosine written as A sin^2(pi x / 2d) (an identity, round-off only)
    A, d = 12.0, 80.0
    x = np.linspace(-50.0, 300.0, 701)
    g = at.gust_profile(x, A, d)
    expected = np.where(x < 0, 0.0, np.where(x > d, A, A * np.sin(np.pi * np.clip(x, 0, d) / (2 * d)) ** 2))
    np.testing.assert_allclose(g, expected, atol=1e-13)
    assert at.gust_profile(d / 2, A, d) == pytest.approx(A / 2, rel=1e-15)
    assert at.gust_profile(d, A, d) == pytest.approx(A, rel=1e-15)
    assert at.gust_profile(-1e-9, A, d) == 0.0 and at.gust_profile(1e6, A, d) == A
    # hold: A over [d, d + hold], mirror-image decay over d, then 0
    hold = 30.0
    xh = np.array([d, d + hold, d + hold + d / 2, 2 * d + hold, 2 * d + hold + 1])
    gh = at.gust_profile(xh, A, d, hold)
    np.testing.assert_allclose(gh, [A, A, A / 2, 0.0, 0.0], atol=1e-13)
    xs = np.linspace(0, d, 9)
    np.testing.assert_allclose(at.gust_profile(2 * d + hold - xs, A, d, hold), at.gust_profile(xs, A, d),
                               atol=1e-13)


def _still(N, P, positions):
    pts = np.broadcast_to(np.asarray(positions, float), (N, P, 3)).copy()
    return pts


def test_gust_arrival_delay_and_direction():
    dt, N = 0.0125, 4000
    t = np.arange(N) * dt
    chi = 0.7
    d_hat = -np.array([math.cos(chi), math.sin(chi), 0.0])
    c, D, A, d, t0 = 25.0, 50.0, 15.0, 60.0, 3.0
    ref = np.tile([100.0, -40.0, -80.0], (N, 1))
    pts = _still(N, 3, [ref[0], ref[0] + D * d_hat, ref[0] + 37.3 * d_hat])
    spec = at.AtmosphereSpec(gusts=[at.Gust(A, d, from_rad=chi, start_s=t0, front_speed_fps=c)])
    out = at.air_velocity(t, pts, ref, spec)
    g = out.gust
    # the point at the reference: profile c (t - start_s) along d_hat (closed form, round-off)
    prof = A * np.where(t < t0, 0.0, np.sin(np.pi * np.clip(c * (t - t0), 0, d) / (2 * d)) ** 2)
    np.testing.assert_allclose(g[:, 0], prof[:, None] * d_hat, atol=1e-12)
    assert np.all(g[t < t0, 0] == 0.0) and np.any(g[t > t0, 0] != 0.0)
    # D / c = 2 s = 160 steps exactly: the second history is the first delayed (round-off)
    k = 160
    np.testing.assert_allclose(g[k:, 1], g[:-k, 0], atol=1e-12)
    assert np.all(g[: k + int(t0 / dt), 1] == 0.0)
    # 37.3 ft: delay 1.492 s, not a multiple of dt; linear interpolation of the first history errs
    # at most max|f''| dt^2 / 8 = (A/2)(pi c/d)^2 dt^2/8 = 2e-4 ft/s
    delayed = np.interp(t - 37.3 / c, t, g[:, 0, 0], left=0.0)
    bound = 0.5 * A * (math.pi * c / d) ** 2 * dt**2 / 8
    assert np.max(np.abs(g[:, 2, 0] - delayed)) <= bound * 1.01
    # total = mean + gust + turbulence, no wind or turbulence here
    np.testing.assert_array_equal(out.total, g)
    assert out.record is None


def test_gust_vertical_hold_and_front_speed():
    dt, N = 0.01, 3000
    t = np.arange(N) * dt
    ref = np.tile([0.0, 0.0, -100.0], (N, 1))
    pts = ref[:, None, :].copy()
    # vertical gust: positive amplitude is an updraft (negative z), no horizontal part; hold
    A, d, hold, c = 10.0, 40.0, 20.0, 20.0
    spec = at.AtmosphereSpec(gusts=[at.Gust(A, d, from_rad=1.0, start_s=1.0, vertical=True, hold_ft=hold,
                                            front_speed_fps=c)])
    g = at.air_velocity(t, pts, ref, spec).gust[:, 0]
    assert np.all(g[:, :2] == 0.0) and g[:, 2].min() == pytest.approx(-A, abs=1e-12)
    x = c * (t - 1.0)
    np.testing.assert_allclose(-g[:, 2], at.gust_profile(x, A, d, hold), atol=1e-12)
    assert np.all(g[x > 2 * d + hold, 2] == 0.0)  # decayed back to zero
    # default front speed = max(W_mean . d_hat, V_min): a gust from the wind's direction moves with
    # the wind (30 ft/s), one from the opposite direction at V_min = 10 ft/s (engineering choice)
    for gust_from, c_expected in ((0.0, 30.0), (math.pi, 10.0)):
        spec = at.AtmosphereSpec(wind_speed_fps=30.0, wind_from_rad=0.0,
                                 gusts=[at.Gust(A, d, from_rad=gust_from, start_s=1.0)])
        gx = at.air_velocity(t, pts, ref, spec).gust[:, 0]
        mag = np.linalg.norm(gx, axis=1)
        np.testing.assert_allclose(mag, at.gust_profile(c_expected * (t - 1.0), A, d), atol=1e-12)
    # a reference flying into the front at V closes at c + V (x = (c + V)(t - start_s))
    V = 15.0
    d_hat = at.wind_direction(0.4)
    ref2 = ref - V * (t - 1.0)[:, None] * d_hat
    spec = at.AtmosphereSpec(gusts=[at.Gust(A, d, from_rad=0.4, start_s=1.0, front_speed_fps=c)])
    g2 = at.air_velocity(t, ref2[:, None, :], ref2, spec).gust[:, 0]
    np.testing.assert_allclose(g2 @ d_hat, at.gust_profile((c + V) * (t - 1.0), A, d), atol=1e-10)


# ----------------------------------------------------------------------------- mission field


def test_turbulence_across_and_along_the_wind():
    # hover in a wind from north (blowing south), log shear with W20 chosen so that the wind at the
    # reference height (150 ft) is 30 ft/s: the field passes toward -x at 30 ft/s,
    # e = +x. A point 60 ft across (+y) samples the same s (identical, the 1-D limitation); a point
    # 60 ft upwind (+x) is 60 ft ahead on the record: it sees the reference's turbulence 2 s
    # (= 160 steps) earlier; 124 ft lower (the load below the hooks) identical too (one field).
    # Equalities are exact up to the round-off in s (1e-9 ft/s).
    dt, N, W = 0.0125, 2000, 30.0
    t = np.arange(N) * dt
    ref = np.tile([0.0, 0.0, -150.0], (N, 1))
    offs = np.array([[0, 0, 0], [0, 60, 0], [60, 0, 0], [-60, 0, 0], [0, 0, 124]], float)
    pts = ref[:, None, :] + offs
    W20 = W / (math.log(150.0 / 2.0) / math.log(20.0 / 2.0))
    spec = at.AtmosphereSpec(wind_speed_fps=W20, wind_from_rad=0.0, shear="log", z0_ft=2.0,
                             turbulence=at.TurbulenceSpec(W20_fps=W20, height_ft=150.0, seed=3))
    out = at.air_velocity(t, pts, ref, spec)
    np.testing.assert_allclose(out.convection_fps, W, rtol=1e-13)
    T = out.turbulence
    np.testing.assert_array_equal(T[:, 1], T[:, 0])
    np.testing.assert_array_equal(T[:, 4], T[:, 0])
    k = 160
    np.testing.assert_allclose(T[:-k, 2], T[k:, 0], atol=1e-9)  # upwind point sees it first
    np.testing.assert_allclose(T[k:, 3], T[:-k, 0], atol=1e-9)  # downwind point sees it later
    # steady part: the log profile at each point's own height; the controller's mean wind
    h = -pts[..., 2]
    np.testing.assert_allclose(out.mean[..., 0], -W20 * np.log(h / 2.0) / math.log(10.0), rtol=1e-14)
    np.testing.assert_array_equal(out.mean[..., 1:], 0.0)
    np.testing.assert_array_equal(out.mean, at.mean_wind(pts, spec))
    assert -out.mean[0, 4, 0] < -out.mean[0, 0, 0]  # the low point (26 ft) sees less wind
    np.testing.assert_allclose(out.total, out.mean + out.gust + out.turbulence, rtol=0, atol=1e-13)
    # the record spans every point with margin
    assert out.record.s_min < out.s_ft.min() and out.record.s_min + (out.record.n - 1) * 0.5 > out.s_ft.max()


def test_calm_hover_and_forward_flight_convection():
    # calm hover: the field passes at V_min along e = (cos from, sin from, 0);
    # forward flight north at 60 ft/s into a 20 ft/s headwind (from north): 80 ft/s, e = +x
    N, dt = 400, 0.05
    t = np.arange(N) * dt
    ref = np.tile([0.0, 0.0, -100.0], (N, 1))
    spec = at.AtmosphereSpec(wind_from_rad=math.pi / 2, min_convection_fps=12.0,
                             turbulence=at.TurbulenceSpec(sigma_fps=(1, 1, 1), L_ft=(100, 100, 50)))
    out = at.air_velocity(t, ref[:, None, :], ref, spec)
    np.testing.assert_allclose(out.s_ref_ft, 12.0 * t, rtol=1e-12)
    np.testing.assert_allclose(out.e_hat, np.tile([0.0, 1.0, 0.0], (N, 1)), atol=1e-15)
    ref2 = ref.copy()
    ref2[:, 0] = 60.0 * t
    spec2 = at.AtmosphereSpec(wind_speed_fps=20.0, wind_from_rad=0.0,
                              turbulence=at.TurbulenceSpec(sigma_fps=(1, 1, 1), L_ft=(100, 100, 50)))
    out2 = at.air_velocity(t, ref2[:, None, :], ref2, spec2)
    np.testing.assert_allclose(out2.convection_fps, 80.0, rtol=1e-12)
    np.testing.assert_allclose(out2.e_hat[:, 0], 1.0, rtol=1e-15)


def test_turbulence_axes():
    # u_g along the direction the mean wind blows toward, v_g 90 deg to its right, w_g down:
    # for wind toward +x (from pi) these are +x, +y, +z; checked by rotating the record's components
    N = 50
    t = np.arange(N) * 0.1
    ref = np.tile([0.0, 0.0, -60.0], (N, 1))
    for chi in (math.pi, 0.3, 0.0):
        spec = at.AtmosphereSpec(wind_speed_fps=25.0, wind_from_rad=chi,
                                 turbulence=at.TurbulenceSpec(sigma_fps=(1, 2, 3), L_ft=(80, 80, 40), seed=1))
        out = at.air_velocity(t, ref[:, None, :], ref, spec)
        comp = out.record(out.s_ft)[:, 0]
        toward = -np.array([math.cos(chi), math.sin(chi), 0.0])
        right = np.array([-toward[1], toward[0], 0.0])  # toward rotated +90 deg (x -> y)
        expected = comp[:, :1] * toward + comp[:, 1:2] * right + comp[:, 2:3] * np.array([0, 0, 1.0])
        np.testing.assert_allclose(out.turbulence[:, 0], expected, atol=1e-13)
    np.testing.assert_allclose(right, [0.0, -1.0, 0.0], atol=1e-15)  # from 0: toward -x, right -y


# ----------------------------------------------------------------------------- bad arguments


def _raises(match, fn, *a, **k):
    with pytest.raises(ValueError, match=match) as info:
        fn(*a, **k)
    assert "\n" not in str(info.value)


def test_bad_arguments():
    ok_t = np.arange(5) * 0.1
    ok_ref = np.zeros((5, 3))
    ok_pts = np.zeros((5, 2, 3))
    spec = at.AtmosphereSpec()
    _raises("points", at.steady_wind, np.zeros((4, 2)), 10.0, 0.0)
    _raises("points", at.steady_wind, [[0, 0, np.nan]], 10.0, 0.0)
    _raises("speed_fps", at.steady_wind, [0, 0, -10], -1.0, 0.0)
    _raises("from_rad", at.steady_wind, [0, 0, -10], 1.0, np.inf)
    _raises("shear", at.steady_wind, [0, 0, -10], 1.0, 0.0, shear="power")
    _raises("z0_ft", at.steady_wind, [0, 0, -10], 1.0, 0.0, shear="log", z0_ft=-0.1)
    _raises("z0_ft", at.steady_wind, [0, 0, -10], 1.0, 0.0, shear="log", z0_ft=5.0)
    _raises("height_ft", at.dryden_parameters, np.nan, 10.0)
    _raises("W20_fps", at.dryden_parameters, 50.0, -1.0)
    _raises("L", at.psd_longitudinal, 1.0, 1.0, 0.0)
    _raises("sigma", at.psd_transverse, 1.0, -1.0, 10.0)
    _raises("Omega", at.psd_transverse, [1.0, np.nan], 1.0, 10.0)
    _raises("kind", at.continuous_filter, "vertical", 10.0)
    _raises("ds", at.discrete_filter, "transverse", 10.0, 0.0)
    _raises("length_ft", at.gust_profile, 1.0, 1.0, -5.0)
    _raises("hold_ft", at.gust_profile, 1.0, 1.0, 5.0, -1.0)
    _raises("length_ft", at.Gust, 5.0, -10.0)
    _raises("amplitude_fps", at.Gust, np.nan, 10.0)
    _raises("front_speed_fps", at.Gust, 5.0, 10.0, front_speed_fps=0.0)
    _raises("vertical", at.Gust, 5.0, 10.0, vertical="yes")
    _raises("L_u", at.TurbulenceRecord, 1, 1, 1, -1, 1, 1, 0, 10)
    _raises("sigma_w", at.TurbulenceRecord, 1, 1, np.nan, 1, 1, 1, 0, 10)
    _raises("s_max", at.TurbulenceRecord, 1, 1, 1, 1, 1, 1, 10, 0)
    _raises("seed", at.TurbulenceRecord, 1, 1, 1, 1, 1, 1, 0, 10, seed=-3)
    _raises("seed", at.TurbulenceRecord, 1, 1, 1, 1, 1, 1, 0, 10, seed=1.5)
    rec = at.TurbulenceRecord(1, 1, 1, 1, 1, 1, 0, 10)
    _raises("s must lie", rec, [11.0])
    _raises("W20_fps", at.TurbulenceSpec, W20_fps=-2.0, height_ft=10.0)
    _raises("height_ft", at.TurbulenceSpec, W20_fps=2.0)
    _raises("L_ft", at.TurbulenceSpec, sigma_fps=(1, 1, 1), L_ft=(1, 0, 1))
    _raises("sigma_fps", at.TurbulenceSpec, sigma_fps=(1, 1), L_ft=(1, 1, 1))
    _raises("min_convection_fps", at.AtmosphereSpec, min_convection_fps=0.0)
    _raises("wind_speed_fps", at.AtmosphereSpec, wind_speed_fps=np.nan)
    _raises("gusts", at.AtmosphereSpec, gusts=[1.0])
    _raises("turbulence", at.AtmosphereSpec, turbulence="moderate")
    _raises("t must be strictly increasing", at.air_velocity, ok_t[::-1], ok_pts, ok_ref, spec)
    _raises("t must have at least 2", at.air_velocity, ok_t[:1], ok_pts[:1], ok_ref[:1], spec)
    _raises("points", at.air_velocity, ok_t, np.zeros((4, 2, 3)), ok_ref, spec)
    _raises("points", at.air_velocity, ok_t, np.zeros((5, 3)), ok_ref, spec)
    _raises("ref", at.air_velocity, ok_t, ok_pts, np.zeros((5, 2)), spec)
    _raises("ref", at.air_velocity, ok_t, ok_pts, np.full((5, 3), np.inf), spec)
    _raises("spec", at.air_velocity, ok_t, ok_pts, ok_ref, {"wind_speed_fps": 3})


def test_cumulative_trapezoid_gives_scipys_floats():
    """atmosphere.cumulative_trapezoid (numpy, so that a mission without turbulence imports
    no scipy.integrate) is scipy.integrate.cumulative_trapezoid(y, x, initial=0) bit for bit."""
    import numpy as np
    from scipy.integrate import cumulative_trapezoid as ref

    from twinlift.air.atmosphere import cumulative_trapezoid
    rng = np.random.default_rng(11)
    t = np.cumsum(rng.uniform(0.005, 0.02, 5000))
    y = 40.0 * rng.normal(size=5000) + 10.0
    assert np.array_equal(cumulative_trapezoid(y, t), ref(y, t, initial=0.0))
