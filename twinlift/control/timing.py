"""When the controller computes and when its output and its measurements arrive
(mission.controller.rate_hz, mission.controller.delay_s, mission.sensors.delay_s): a delay
line, a component of the step (twinlift.flight.simulate._join) with carried state of its
own, not a branch of any law.

A delay line of length L carries the last values of a signal, ``[w_{j-1}, ..., w_{j-M}]``
(M = max(L, 1) entries). At step j it takes the new value

    w_j = flag_j * a_j + (1 - flag_j) * w_{j-1}         (sample and hold: flag_j = 1 at a sample)

and gives ``sum_i c_i w_{j-i}`` over i = 0 ... L, c a one-hot vector selecting the delay of
k steps (0 <= k <= L). flag and c are per-step inputs of the compiled step (a change of the
rate or of the delay within the line's length recompiles nothing); products by exact zeros
and ones keep the selected value bit for bit. L is structural (Structure.control_line,
Structure.sensor_line): the smallest of LENGTHS not below k.

- The control (mission.controller): a_j is the law's output u (clipped to the limits), the
  flag is 1 every ``step rate / rate_hz`` steps from step 0, the delay is ``delay_s / dt``
  steps; the plant gets the line's output (the series' u columns), the law's own outputs
  (u_in, u_out, sat) are recorded at the step they were computed.
- The measurement (mission.sensors.delay_s): a_j is the true state x_j, the flag always 1;
  the law sees the line's output x_{j-k} plus the measurement error of step j.
Before the first step the lines hold the trim (u_trim, x_trim): the run starts at rest.
"""

from __future__ import annotations

import numpy as np

from ..timebase import LENGTHS, every_of, line_length, steps_of  # noqa: F401 (re-exported)


def slots(length: int) -> int:
    """The number of values a line of this length carries: max(length, 1)."""
    return max(int(length), 1)


def line(a, carried, flag, select, length: int, n: int):
    """(output, carried_next) of a delay line (module docstring) of signal a (n entries):
    carried the n * slots(length) carried values (newest first), flag the sample flag,
    select the one-hot (length + 1) vector of the delay."""
    import casadi as ca  # here: validating a mission file (steps_of, every_of) loads no CasADi
    m = slots(length)
    past = [carried[i * n:(i + 1) * n] for i in range(m)]
    new = flag * a + (1 - flag) * past[0]
    cand = [new, *past][:length + 1]
    out = select[0] * cand[0]
    for i in range(1, length + 1):
        out = out + select[i] * cand[i]
    return out, ca.vertcat(*[new, *past][:m])


def one_hot(k: int, length: int) -> np.ndarray:
    c = np.zeros(length + 1)
    c[k] = 1.0
    return c


class Timing:
    """The per-step inputs of the lines of a mission: ``inputs(steps)`` -> {"hold": (1 + L + 1)
    x K: the flag then the one-hot delay of the control; "sensor_hold": (L + 1) x K}."""

    def __init__(self, every: int = 1, delay: int = 0, control_line: int | None = None,
                 sensor_delay: int = 0, sensor_line: int = 0):
        self.every, self.delay, self.control_line = int(every), int(delay), control_line
        self.sensor_delay, self.sensor_line = int(sensor_delay), int(sensor_line)

    def inputs(self, steps) -> dict:
        steps = np.asarray(steps, int).ravel()
        out = {}
        if self.control_line is not None:
            flag = (steps % self.every == 0).astype(float)
            sel = np.repeat(one_hot(self.delay, self.control_line)[:, None], steps.size, axis=1)
            out["hold"] = np.vstack([flag[None, :], sel])
        if self.sensor_line:
            out["sensor_hold"] = np.repeat(one_hot(self.sensor_delay, self.sensor_line)[:, None], steps.size, axis=1)
        return out
