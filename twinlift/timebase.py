"""Durations and rates as whole numbers of time steps (mission.controller.rate_hz, delay_s,
mission.sensors.delay_s; twinlift.control.timing): numbers only, no CasADi, so that
validating a mission file loads no physics."""

from __future__ import annotations


#: the lengths a line may have (steps): the smallest not below the delay is used, so a
#: change of the delay within it recompiles nothing; 256 steps = 3.2 s at the paper's 80 Hz
LENGTHS = (0, 4, 16, 64, 256)


def line_length(k: int) -> int:
    """The line length for a delay of k steps (LENGTHS)."""
    for n in LENGTHS:
        if n >= k:
            return n
    raise ValueError(f"expected a delay of at most {LENGTHS[-1]} time steps, got {k}")


def steps_of(value_s: float, dt: float, what: str) -> int:
    """A duration as a whole number of steps, or ValueError naming what (a one-line reason)."""
    k = value_s / dt
    if abs(k - round(k)) > 1e-9 * max(1.0, abs(k)):
        raise ValueError(f"{what}: expected a whole number of time steps ({dt:g} s), got {value_s:g} s "
                         f"({k:.4g} steps)")
    return int(round(k))


def every_of(rate_hz: float, dt: float, what: str) -> int:
    """The steps between samples at rate_hz, or ValueError if it does not divide the step rate."""
    n = 1.0 / (rate_hz * dt)
    if n < 1 - 1e-9 or abs(n - round(n)) > 1e-9 * max(1.0, n):
        raise ValueError(f"{what}: expected a rate that divides the step rate {1 / dt:g} Hz "
                         f"(e.g. {1 / dt:g}, {1 / (2 * dt):g}, {1 / (4 * dt):g}), got {rate_hz:g} Hz")
    return int(round(n))
