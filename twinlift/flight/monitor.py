"""The run-time checks of a flight, chunk by chunk, and the failure kinds they report.

A run stops at the first offending step and keeps what it flew; the command line exits
with status 4 (RunFailure.kind in brackets): non-finite state or control [non_finite];
cable-length residual above failure.max_length_error_ft (inelastic cables)
[length_error]; D's smallest singular value below failure.min_singular_value (rank loss)
[rank]; a cable tension at or below failure.min_tension_lb with elastic cables (the
paper's models assume taut cables) [slack]; a helicopter roll or pitch beyond
failure.max_attitude_deg [attitude]; a helicopter speed beyond failure.max_airspeed_kt
[airspeed] (both outside the envelope the quasi-steady model is used in); a heading
error beyond failure.max_heading_error_deg [heading]; rotor power beyond
failure.max_power_hp [power]; controls saturated for longer than failure.max_saturation_s
[saturation].
"""

from __future__ import annotations

import numpy as np

from .. import signals
from ..aero.frames import DEG, KT


def singular_values(D_flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(smallest singular value, numerical rank) of D at each step (NaN and 0 where D is not
    finite); the rank counts singular values above sigma_max max(14, 8) eps, numpy's rule."""
    D = D_flat.T.reshape(-1, signals.NU, signals.NY).transpose(0, 2, 1)  # column-major 14 x 8 per step
    smin = np.full(D.shape[0], np.nan)
    rank = np.zeros(D.shape[0])
    ok = np.all(np.isfinite(D), axis=(1, 2))
    if ok.any():
        sv = np.linalg.svd(D[ok], compute_uv=False)
        smin[ok] = sv.min(axis=1)
        tol = sv.max(axis=1, keepdims=True) * max(signals.NY, signals.NU) * np.finfo(float).eps
        rank[ok] = np.count_nonzero(sv > tol, axis=1)
    return smin, rank



class Monitor:
    """The run-time checks of a flight (the module docstring), over chunks: the state of a saturation
    run (how many steps, since when, which control first) carries from chunk to chunk."""

    def __init__(self, setup):
        self.setup = setup
        self.f = setup.cfg.mission.failure
        self.sat_steps = 0
        self.sat_since = None          # (time s, "theta0_1 at its upper limit")
        kp = setup.gains["K_P"][list(signals.HEADINGS)]
        self.heading_stiff = bool(np.all(kp > 0))
        self.psi_trim = setup.trim.x[[signals.STATE.index("psi1"), signals.STATE.index("psi2")]]

    def check(self, t, X, out, yc):
        """(first failing step or None, cause, kind) of a chunk; t: its times."""
        setup, f = self.setup, self.f
        checks = []  # (mask over steps, kind, cause(k) -> str)
        nx = signals.NX
        finite = np.isfinite(X[:nx])
        finite_u = np.isfinite(out["u"])
        finite_D = np.isfinite(out["sigma_min"])
        bad = ~np.all(finite, axis=0) | ~np.all(finite_u, axis=0) | ~finite_D

        def why_bad(k):
            names = [signals.STATE[i] for i in np.flatnonzero(~finite[:, k])]
            names += [signals.CONTROLS[i] for i in np.flatnonzero(~finite_u[:, k])]
            names += [] if finite_D[k] else ["D"]
            more = f" and {len(names) - 4} more" if len(names) > 4 else ""
            return f"non-finite state or control (the closed loop diverged): {', '.join(names[:4])}{more}"
        checks.append((bad, "non_finite", why_bad))
        if setup.plant.cables == "inelastic":
            le = np.abs(out["length_error"])
            checks.append((le.max(axis=0) > f.max_length_error_ft, "length_error", lambda k: (
                f"cable-length residual {le[:, k].max():.3g} ft (cable {int(np.argmax(le[:, k])) + 1}) above "
                f"failure.max_length_error_ft = {f.max_length_error_ft:g} ft")))
        sv = out["sigma_min"]
        checks.append((sv < f.min_singular_value, "rank", lambda k: (
            f"D lost rank: smallest singular value {sv[k]:.3g} below failure.min_singular_value = "
            f"{f.min_singular_value:g}")))
        if setup.plant.cables == "elastic":
            T = out["T"]
            checks.append((T.min(axis=0) <= f.min_tension_lb, "slack", lambda k: (
                f"cable {int(np.argmin(T[:, k])) + 1} went slack: tension {T[:, k].min():.4g} lb at or below "
                f"failure.min_tension_lb = {f.min_tension_lb:g} lb (the elastic model assumes taut cables)")))
        att = X[list(signals.ATTITUDES), :] / DEG

        def why_att(k):
            j = int(np.argmax(np.abs(att[:, k])))
            return (f"{signals.ATTITUDE_NAMES[j]} = {_past(att[j, k], f.max_attitude_deg)} deg beyond "
                    f"failure.max_attitude_deg = "
                    f"{f.max_attitude_deg:g} deg (outside the model's envelope)")
        checks.append((np.abs(att).max(axis=0) > f.max_attitude_deg, "attitude", why_att))
        V = np.vstack([np.linalg.norm(X[sl], axis=0) for sl in signals.HELI_VELOCITY]) / KT
        checks.append((V.max(axis=0) > f.max_airspeed_kt, "airspeed", lambda k: (
            f"helicopter {int(np.argmax(V[:, k])) + 1} speed {_past(V[:, k].max(), f.max_airspeed_kt)} kt beyond "
            f"failure.max_airspeed_kt = {f.max_airspeed_kt:g} kt (outside the model's envelope)")))
        psi = X[[signals.STATE.index("psi1"), signals.STATE.index("psi2")], :]
        if self.heading_stiff:
            ref, what = yc[list(signals.HEADINGS)], "from its command"
        else:
            ref, what = self.psi_trim[:, None], "from the trim heading (headings only damped: Table 3's K_P = 0)"
        herr = np.degrees(np.abs((psi - ref + np.pi) % (2 * np.pi) - np.pi))
        checks.append((herr.max(axis=0) > f.max_heading_error_deg, "heading", lambda k: (
            f"helicopter {int(np.argmax(herr[:, k])) + 1} heading {_past(herr[:, k].max(), f.max_heading_error_deg)} "
            f"deg {what}, beyond "
            f"failure.max_heading_error_deg = {f.max_heading_error_deg:g} deg")))
        if f.max_power_hp is not None:
            P = np.vstack([out["power"][0] + out["power"][1], out["power"][2] + out["power"][3]]) / 550.0
            checks.append((P.max(axis=0) > f.max_power_hp, "power", lambda k: (
                f"helicopter {int(np.argmax(P[:, k])) + 1} needs {P[:, k].max():,.0f} hp, beyond "
                f"failure.max_power_hp = {f.max_power_hp:g} hp")))
        # saturation held longer than allowed (a run across chunk boundaries)
        sat = out["saturated"]
        sat_any = np.any(np.abs(sat) > 0, axis=0)
        n = sat_any.size
        long_sat = np.zeros(n, bool)
        runs = np.zeros(n, int)
        since = [None] * n
        run, first = self.sat_steps, self.sat_since
        for k in range(n):
            if sat_any[k]:
                if run == 0:
                    i = int(np.flatnonzero(sat[:, k])[0])
                    first = (float(t[k]), f"{signals.CONTROLS[i]} at its {'upper' if sat[i, k] > 0 else 'lower'} limit")
                run += 1
            else:
                run, first = 0, None
            runs[k], since[k] = run, first
            long_sat[k] = run * setup.dt > f.max_saturation_s

        def why_sat(k):
            at = [f"{signals.CONTROLS[i]} at its {'upper' if sat[i, k] > 0 else 'lower'} limit"
                  for i in np.flatnonzero(sat[:, k])]
            return (f"controls saturated for {runs[k] * setup.dt:.3g} s, longer than failure.max_saturation_s = "
                    f"{f.max_saturation_s:g} s ({', '.join(at)})")
        checks.append((long_sat, "saturation", why_sat))
        self.sat_steps, self.sat_since = run, first
        hit, cause, kind = None, None, None
        for mask, what_kind, why in checks:
            idx = np.flatnonzero(mask)
            if idx.size and (hit is None or idx[0] < hit):
                hit, cause, kind = int(idx[0]), why(int(idx[0])), what_kind
        if hit is not None and kind != "saturation" and since[hit] is not None:
            t0, which = since[hit]
            cause += f"; the controls had been saturated since t = {t0:.2f} s ({which} first)"
        return hit, cause, kind



def _past(value: float, limit: float) -> str:
    """value with 3 significant digits, or as many more as it takes (up to 8) to read
    different from the limit it has passed ("6.0004", not "6", beyond 6)."""
    for digits in range(3, 9):
        text = f"{value:.{digits}g}"
        if float(text) != float(f"{abs(limit):.{digits}g}") * (1 if value >= 0 else -1):
            return text
    return text
