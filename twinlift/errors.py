"""The error family of twinlift: one base class, each kind with its exit code.

Every error twinlift raises on purpose is a :class:`TwinliftError`. ``str(err)`` is one
line (no line breaks, no traceback needed to understand it) and ``err.exit_code`` is the
exit status the command-line tools return for it, so the CLIs map errors to exit codes in
one place (``twinlift.cli.common``):

====  ======================  =====================================================
code  class                   meaning
====  ======================  =====================================================
1     (anything else)         an internal error: a bug in twinlift (``--debug``)
2     ConfigError             a mission file, override or argument is not valid
3     TrimError               no trim: no convergence, or controls beyond limits
3     InfeasibleError         an optimal-control problem without a solution (twinlift.optimize)
4     RunFailure              the run left the conditions it is valid for
5     OutputError             results cannot be written (disk full, read-only, locked)
6     InstallationError       generated/ or the compile cache cannot be used
130   Interrupted (SIGINT)    stopped by Ctrl-C
143   Interrupted (SIGTERM)   stopped by SIGTERM
====  ======================  =====================================================
"""

from __future__ import annotations

import enum

EXIT_OK = 0
EXIT_INTERNAL = 1

_LINE_BREAKS = {c: repr(chr(c))[1:-1] for c in (0x0A, 0x0B, 0x0C, 0x0D, 0x1C, 0x1D, 0x1E, 0x85,
                                                  0x2028, 0x2029)}


def one_line(text) -> str:
    """``text`` with line breaks and other control characters shown escaped (one line)."""
    s = str(text).translate(_LINE_BREAKS)
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in s):
        s = "".join(ch if 32 <= ord(ch) != 127 else repr(ch)[1:-1] for ch in s)
    return s


class TwinliftError(Exception):
    """Base of every error twinlift raises on purpose; str() is one line."""

    exit_code = EXIT_INTERNAL

    def __init__(self, message: str):
        super().__init__(one_line(message))

    @property
    def message(self) -> str:
        return str(self)


class ConfigError(TwinliftError, ValueError):
    """A mission file, an override or an argument is not valid (exit status 2).

    The message names the file (and the ``--set`` item, if one caused it), the key path,
    what was expected and what was given."""

    exit_code = 2


class UnknownNameError(ConfigError, KeyError):
    """A parameter, signal or table name that does not exist (with the closest name)."""

    def __str__(self) -> str:  # KeyError would quote the message
        return self.args[0] if self.args else ""


class TrimError(TwinliftError, RuntimeError):
    """The trim failed (exit status 3).

    residuals: {equation: value}; controls_deg: {control: deg}; at_limits: the controls at
    or beyond their limits, as text; report(source): the multi-line report the CLIs print."""

    exit_code = 3

    def __init__(self, message, residuals=None, controls_deg=None, at_limits=None, hints=()):
        super().__init__(message)
        self.residuals = dict(residuals or {})
        self.controls_deg = dict(controls_deg or {})
        self.at_limits = list(at_limits or [])
        self.hints = list(hints)

    source = ""  # the mission file, set by whoever knows it

    def report(self, source: str | None = None, prog: str = "twinlift") -> str:
        """The failure, each equation's residual, the controls, those at limits, what to try."""
        source = self.source if source is None else source
        where = f"{source}: " if source else ""
        lines = [f"{prog}: {where}the trim failed: {self}"]
        if self.residuals:
            res = ", ".join(f"{k} = {v:.3g}" for k, v in self.residuals.items())
            lines.append(f"  residual of each equation (ft/s^2, rad/s^2, lb, ft lb): {res}")
        if self.controls_deg:
            lines.append("  controls (deg): " + ", ".join(f"{k.removesuffix('_deg')} = {v:.2f}"
                                                          for k, v in self.controls_deg.items()))
        lines.append("  at or beyond their limits: " + ("; ".join(self.at_limits) if self.at_limits else "none"))
        if self.hints:
            lines.append("  try: " + "; ".join(self.hints))
        return "\n".join(one_line(s) for s in lines)


class FailureKind(str, enum.Enum):
    """Why the run-time checks stopped a flight (twinlift.flight.monitor, one check each),
    in the order the checks are made (the first failing step wins; on the same step, the
    earlier kind). A str: ``FailureKind.RANK == "rank"``, and JSON, CSV, Parquet and
    f-strings see the plain value (summary.json ``stopped.kind``, a campaign row's
    ``failure_kind``)."""

    NON_FINITE = "non_finite"        #: the state, the controls or D not finite (the loop diverged)
    LENGTH_ERROR = "length_error"    #: cable-length residual beyond failure.max_length_error_ft
    RANK = "rank"                    #: D's smallest singular value below failure.min_singular_value
    SLACK = "slack"                  #: an elastic cable's tension at or below failure.min_tension_lb
    ATTITUDE = "attitude"            #: roll or pitch beyond failure.max_attitude_deg
    AIRSPEED = "airspeed"            #: a helicopter's speed beyond failure.max_airspeed_kt
    HEADING = "heading"              #: a heading error beyond failure.max_heading_error_deg
    POWER = "power"                  #: rotor power beyond failure.max_power_hp
    ROTOR_SPEED = "rotor_speed"      #: a main rotor below failure.min_rotor_speed_fraction of nominal (system.engines)
    SATURATION = "saturation"        #: controls saturated longer than failure.max_saturation_s

    __str__ = str.__str__            # "rank", not "FailureKind.RANK" (Python 3.10 to 3.12 alike)
    __format__ = str.__format__


class InfeasibleError(TwinliftError, RuntimeError):
    """An optimal-control problem has no solution within its constraints (exit status 3,
    like a trim that fails): the message names IPOPT's status and the constraint that binds
    (twinlift.optimize)."""

    exit_code = 3


class RunFailure(TwinliftError, RuntimeError):
    """The closed loop left the conditions it is valid for (exit status 4).

    kind: a :class:`FailureKind`; time_s: the start of the offending step (the last row of
    the series); state: the last good state (48, internal units) at last_good_time_s;
    cause: the one-line reason."""

    exit_code = 4

    def __init__(self, cause: str, time_s: float, state=None, kind: FailureKind | str = "",
                 last_good_time_s: float | None = None):
        super().__init__(f"run stopped at t = {time_s:.4f} s: {cause}")
        self.cause = one_line(cause)
        self.kind = FailureKind(kind) if kind else kind
        self.time_s = float(time_s)
        self.state = state
        self.last_good_time_s = self.time_s if last_good_time_s is None else float(last_good_time_s)

    def to_dict(self) -> dict:
        return {"kind": self.kind, "cause": self.cause, "time_s": self.time_s,
                "last_good_time_s": self.last_good_time_s}


class OutputError(TwinliftError, OSError):
    """Results cannot be written: disk full, file-size limit, read-only folder, a folder in
    use by another run, a name taken by a folder (exit status 5)."""

    exit_code = 5


class InstallationError(TwinliftError, RuntimeError):
    """generated/ is missing, stale or from another CasADi, or compiled code cannot be
    built or loaded (exit status 6)."""

    exit_code = 6


class Interrupted(TwinliftError, KeyboardInterrupt):
    """Stopped by SIGINT (exit status 130) or SIGTERM (143).

    KIND: what summary.json ``stopped.kind`` and a campaign row's ``failure_kind`` say of a
    flight stopped by a signal (not a FailureKind: the flight did not fail)."""

    KIND = "interrupted"

    def __init__(self, message: str, signal_name: str = "SIGINT"):
        super().__init__(message)
        self.signal_name = signal_name
        self.exit_code = 143 if signal_name == "SIGTERM" else 130


def suggest(name, valid) -> str:
    """' (did you mean 'x'?)' for the closest valid name, or ''."""
    import difflib
    name = str(name)
    valid = [str(v) for v in valid]
    for v in valid:
        if v.lower() == name.lower():
            return f" (did you mean {v!r}?)"
    close = difflib.get_close_matches(name, valid, n=1, cutoff=0.5)
    return f" (did you mean {close[0]!r}?)" if close else ""
