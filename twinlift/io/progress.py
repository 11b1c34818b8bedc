"""A progress bar on stderr that can never stop a run.

A closed stderr (sys.stderr None, or a closed file), a full device (/dev/full) or a broken
pipe turns the bar off at the first failed write; the flight goes on.
"""

from __future__ import annotations

import sys
import time


class StderrLine:
    """A line (or, on a terminal, a bar redrawn in place) on stderr that turns itself off at
    the first failed write: the base of the flight's ProgressBar and a campaign's Progress."""

    def __init__(self, stream=None, label: str = ""):
        self.stream = stream
        self.label = label
        self.start = time.perf_counter()
        self.dead = False
        try:
            s = self._stream()
            self.tty = bool(s is not None and s.isatty())
        except (AttributeError, ValueError, OSError):
            self.tty = False

    def _stream(self):
        return self.stream if self.stream is not None else sys.stderr

    def write(self, text: str) -> None:
        """Write text; a closed, full or broken stderr turns this line off, nothing else."""
        if self.dead:
            return
        try:
            s = self._stream()
            s.write(text)
            s.flush()
        except (AttributeError, ValueError, OSError):
            self.dead = True  # no stderr to write to: the work goes on without a bar


class ProgressBar(StderrLine):
    """progress(t, t_end): a bar on a terminal, a line every 10 % otherwise. The seconds it
    shows run from begin(), which twinlift.flight.fly.fly calls when the flight starts (the
    clock of Flight.wall_seconds, the flight time the benchmark reports), not from the bar's
    creation."""

    def __init__(self, stream=None, label: str = "flying"):
        super().__init__(stream, label)
        self.last = -1

    def begin(self, start: float | None = None) -> None:
        """Count the seconds shown from start (time.perf_counter(); default: now)."""
        self.start = time.perf_counter() if start is None else start

    def __call__(self, t: float, t_end: float, extra: str = "") -> None:
        if self.dead:
            return
        frac = min(t / t_end, 1.0) if t_end > 0 else 1.0
        pct = int(frac * 100)
        if not self.tty and pct // 10 == self.last // 10 and pct < 100:
            return
        self.last = pct
        bar = "#" * int(frac * 30)
        end = "\n" if (not self.tty or frac >= 1.0) else ""
        self.write(f"\r  {self.label} [{bar:<30s}] {pct:3d}%  t = {t:7.1f} / {t_end:.1f} s"
                   f"  ({time.perf_counter() - self.start:.1f} s){extra}{end}")
