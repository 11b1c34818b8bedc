"""The optimizer's command history: for each moving channel, its jerk is constant on each of
N equal intervals of the move's duration T, so the command is a C2 piecewise cubic that
starts at rest at the trim and, by the end conditions, ends at rest at the target.

Parameters in normalized time tau = t / T (so that T can change without moving the
breaks): w = d^3 X / d tau^3 on each interval (ft), and T (s). Physically X(t) = X(t / T),
X' = X_tau / T, X'' = X_tautau / T^2, X''' = w / T^3; after T the command holds the target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..control import commands


def integrate(w: np.ndarray):
    """(X, X_tau, X_tautau) at the N + 1 breaks tau_k = k / N of tau-jerks w (N,), from rest."""
    w = np.asarray(w, float)
    N = w.size
    h = 1.0 / N
    X, V, A = np.zeros(N + 1), np.zeros(N + 1), np.zeros(N + 1)
    for k in range(N):
        X[k + 1] = X[k] + V[k] * h + A[k] * h ** 2 / 2 + w[k] * h ** 3 / 6
        V[k + 1] = V[k] + A[k] * h + w[k] * h ** 2 / 2
        A[k + 1] = A[k] + w[k] * h
    return X, V, A


def end_map(N: int) -> np.ndarray:
    """M (3, N): (X, X_tau, X_tautau) at tau = 1 = M w (linear in w)."""
    return np.column_stack([np.array([v[-1] for v in integrate(e)]) for e in np.eye(N)])


@dataclass
class Profile:
    """T (s) and tau-jerks w {channel: (N,)} with targets {channel: displacement (ft)}."""

    T: float
    w: dict
    targets: dict

    @property
    def channels(self) -> tuple:
        return tuple(self.w)

    @property
    def N(self) -> int:
        return len(next(iter(self.w.values())))

    def vector(self) -> np.ndarray:
        """(w of each channel in order, T)."""
        return np.r_[np.concatenate([self.w[ch] for ch in self.channels]), self.T]

    def with_vector(self, p) -> "Profile":
        p = np.asarray(p, float)
        N = self.N
        return Profile(float(p[-1]), {ch: p[j * N:(j + 1) * N].copy() for j, ch in enumerate(self.channels)},
                       dict(self.targets))

    def at(self, t, channel: str):
        """(X, X', X'', X''') of a channel at times t (s; physical): the piecewise cubic, the
        target held after T."""
        t = np.asarray(t, float)
        T, w = self.T, self.w[channel]
        N = w.size
        X, V, A = integrate(w)
        tau = np.clip(t / T, 0.0, 1.0)
        k = np.minimum((tau * N).astype(int), N - 1)
        s = tau - k / N
        wk = w[k]
        x = X[k] + V[k] * s + A[k] * s ** 2 / 2 + wk * s ** 3 / 6
        v = V[k] + A[k] * s + wk * s ** 2 / 2
        a = A[k] + wk * s
        moving = t < T
        x = np.where(t >= T, X[-1], x)
        return x, np.where(moving, v / T, 0.0), np.where(moving, a / T ** 2, 0.0), np.where(moving, wk / T ** 3, 0.0)

    def end_error(self) -> float:
        """max |(X(T) - target, X'(T), X''(T))| over the channels (ft, ft/s, ft/s^2)."""
        err = 0.0
        for ch in self.channels:
            X, V, A = (v[-1] for v in integrate(self.w[ch]))
            err = max(err, abs(X - self.targets[ch]), abs(V) / self.T, abs(A) / self.T ** 2)
        return err

    def rows(self, per_interval: int, hold_s: float, end_s: float) -> np.ndarray:
        """Row times of its table: every break, per_interval rows per interval, then a row
        each second of the hold and one at end_s (>= T + hold; none more when end_s is T)."""
        t = np.linspace(0.0, self.T, self.N * per_interval + 1)
        tail = self.T + np.arange(1.0, max(hold_s, 0.0) + 1e-9, 1.0)
        tail = tail[tail < end_s - 1e-9]
        last = [end_s] if end_s > self.T + 1e-9 else []  # no second row at T when the table ends there
        return np.r_[t, tail, last]

    def table_columns(self, t) -> dict:
        """{column: values} of a commands file (twinlift.command_table keys) at times t: each
        channel's change with its two rates, so the file's quintic Hermite interpolant is this
        piecewise cubic exactly (its breaks are rows)."""
        from ..control.command_table import RATE_KEYS
        out = {}
        for ch in self.channels:
            key = {"xbar": "xbar_ft", "height": "height_ft"}[ch]
            x, v, a, _ = self.at(t, ch)
            r1, r2 = RATE_KEYS[key]
            out[key], out[r1], out[r2] = x, v, a
        return out

    @classmethod
    def quintic(cls, targets: dict, T: float, N: int) -> "Profile":
        """The paper's quintic (Eq. 62) of duration T for each channel, as the nearest
        piecewise-constant tau-jerk: the quintic's jerk at each interval's middle, moved by
        the least change that makes the end conditions exact."""
        tm = (np.arange(N) + 0.5) / N
        M = end_map(N)
        w = {}
        for ch, d in targets.items():
            wq = d * 60.0 * (1.0 - 6.0 * tm + 6.0 * tm ** 2)
            r = M @ wq - np.array([d, 0.0, 0.0])
            w[ch] = wq - np.linalg.pinv(M) @ r
        return cls(float(T), w, dict(targets))


def quintic_reference(t, T: float, d: float):
    """The exact quintic (X, X', X'') of duration T and change d at times t (for figures)."""
    s, sd, sdd, _ = commands.quintic(np.asarray(t, float), 0.0, T)
    return d * s, d * sd, d * sdd
