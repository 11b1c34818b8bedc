"""What the controller measures (mission.sensors): the true state plus a bias plus white
noise, reproducible by seed.

The measurement error of step k (signals.STATE order, internal units) is
``e_k = bias + sigma * n_k`` with ``n_k`` standard normal draws: those of steps
1024 b ... 1024 b + 1023 come from numpy's PCG64 seeded with (seed, b), so a step's error
depends on the seed and its index alone (not on how the flight is cut into chunks). The
compiled step takes e_k as one more per-step input ("sensor", simulate.step_inputs) when
the mission has sensors (Structure.sensors) and gives the law x + e_k in place of x; the
plant and the series' state columns keep the true state, and the series' y_ columns are
then the outputs of Eq. 50 the law computed from the measured state. The numbers (seed,
noise, bias) are inputs: changing them recompiles nothing.

The groups (every body's entries): position_ft (x, y, z), velocity_fps (xd, yd, zd),
attitude_deg (phi, theta, psi), rate_dps (p, q, r).
"""

from __future__ import annotations

import numpy as np

from .. import signals

DEG = np.pi / 180
BLOCK = 1024
#: group -> (the state fields, the factor to internal units)
GROUPS = {"position_ft": (("x", "y", "z"), 1.0), "velocity_fps": (("xd", "yd", "zd"), 1.0),
          "attitude_deg": (("phi", "theta", "psi"), DEG), "rate_dps": (("p", "q", "r"), DEG)}


def _field(name: str) -> str:
    return name.rstrip("1234")


def group_vector(values: dict) -> np.ndarray:
    """A 48-vector (signals.STATE) with each group's value (file units) in internal units."""
    out = np.zeros(signals.NX)
    for k, name in enumerate(signals.STATE):
        for g, (fields, factor) in GROUPS.items():
            if _field(name) in fields:
                out[k] = float(values.get(g, 0.0)) * factor
    return out


class Sensors:
    """The measurement errors of a mission's steps (module docstring)."""

    def __init__(self, seed: int = 0, noise: dict | None = None, bias: dict | None = None):
        self.seed = int(seed)
        self.sigma = group_vector(noise or {})
        self.bias = group_vector(bias or {})
        self._blocks: dict = {}

    @classmethod
    def of(cls, cfg) -> "Sensors | None":
        """From a mission file's mission.sensors (None: no sensors)."""
        s = cfg.mission.sensors
        if s is None:
            return None
        return cls(s.seed, s.noise.model_dump(), s.bias.model_dump())

    def _block(self, b: int) -> np.ndarray:
        if b not in self._blocks:
            if len(self._blocks) > 8:
                self._blocks.clear()
            rng = np.random.Generator(np.random.PCG64([self.seed, b]))
            self._blocks[b] = rng.standard_normal((BLOCK, signals.NX))
        return self._blocks[b]

    def measured(self, X, steps, carried=None, delay: int = 0) -> np.ndarray:
        """The state the law saw at each step (48 x K, internal units): the true state of
        ``delay`` steps before (X: the carried states at the steps' starts, whose
        ``sensor_line`` block of the layout ``carried`` holds the past states, newest first;
        twinlift.control.timing) plus the error of its step, the same sum as the step's."""
        X = np.asarray(X, float)
        if delay == 0:
            x = X[:signals.NX]
        else:
            line = X[carried.slice("sensor_line")]
            x = line[(delay - 1) * signals.NX:delay * signals.NX]
        return x + self.errors(steps)

    def errors(self, steps) -> np.ndarray:
        """e_k (48 x K) of the steps' indices k."""
        steps = np.asarray(steps, int).ravel()
        n = np.empty((steps.size, signals.NX))
        for b in np.unique(steps // BLOCK):
            sel = steps // BLOCK == b
            n[sel] = self._block(int(b))[steps[sel] % BLOCK]
        return (self.bias[:, None] + self.sigma[:, None] * n.T)
