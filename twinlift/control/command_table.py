"""A mission's command history read from a file (``mission.commands``): any profile of the
formation's channels, flown through the same command generator as the quintic segments.

    mission:
      commands:
        file: commands.csv            # .csv or .parquet, relative to the mission file
        time_column: t_s              # s
        columns: {xbar_ft: null, height_ft: null}   # channel key: the file's column (null: same name)

Channels and units (the file's): ``xbar_ft``, ``ybar_ft`` (ft), ``height_ft`` (ft, up) and
``heading_deg`` (the formation's heading, deg), each a change from the trim like a segment's
target. Each may come with its rates: ``xbar_fps`` and ``xbar_fps2`` (ft/s, ft/s^2),
``height_fps``/``height_fps2``, ``heading_dps``/``heading_dps2`` (deg/s, deg/s^2), both or
neither.

**Interpolant.** A piecewise polynomial that is C2 everywhere (the controller's feed-forward
uses yc, yc' and yc'', Eq. 58, so all three are continuous) and, at each row, reproduces the
file's numbers exactly (to rounding):

* a channel given with its two rates: the quintic Hermite interpolant, on each interval the
  polynomial of degree 5 with the rows' value, rate and acceleration at both ends. A quintic
  move (Eq. 62) or any polynomial of degree 5 or less between rows is reproduced exactly,
  and at the rows the commands are the file's numbers (a table written at the step times
  flies the run of the segments it was sampled from, to rounding: tests/test_command_table.py);
* a channel given alone: the C2 cubic spline through the rows (scipy's CubicSpline) whose
  ends are at rest (``ends: rest``, zero rate at the first and last rows, as a command from
  a trim) or free (``ends: not-a-knot``). Its rates come from the spline: a C2 piecewise cubic
  with breaks at the rows (the optimizer's commands, twinlift.optimize) is reproduced exactly;
  other shapes to the spline's accuracy (a quintic sampled every 12.5 ms: accelerations within
  about 2e-7 ft/s^2 near its ends, where its jerk jumps).

Polynomials are stored in the power basis local to each row (scipy's PPoly), so the value
and rates at a row are the stored coefficients themselves, not differences of large numbers.

**Checks** (ConfigError, one line naming the mission file, the key and what was expected):
the file exists, is CSV or Parquet and parses; the columns exist and hold finite numbers;
time strictly increases, the first row is at or before 0 s and the last at or after the
mission's end (a history shorter than the mission is refused, not extrapolated).

Changing the file recompiles nothing: the commands are inputs of the compiled step.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ..vocabulary import COMMAND_CHANNEL_KEYS, COMMAND_COLUMN_KEYS as COLUMN_KEYS, COMMAND_RATE_KEYS as RATE_KEYS

#: the channel keys of a commands file (twinlift.vocabulary): (command channel, the scale of
#: the file's unit to the internal one: ft to ft, deg to rad)
CHANNEL_KEYS = {k: (ch, np.pi / 180.0 if unit == "deg" else 1.0) for k, (ch, unit) in COMMAND_CHANNEL_KEYS.items()}
ENDS = ("rest", "not-a-knot")
SUFFIXES = (".csv", ".parquet")
#: at most this many rows (a mission has at most 1,000,000 steps; config.schema.MAX_STEPS)
MAX_ROWS = 2_000_000
MAX_FILE_BYTES = 500_000_000
#: the last row may end this much before the mission's end (rounding of end times)
END_SLACK_S = 1e-9


def quintic_hermite(t, y, yd, ydd):
    """The quintic Hermite interpolant (scipy PPoly, C2) through values, rates and
    accelerations at the breaks t: on each interval, with s = t - t_i and h its length,
    y_i + y'_i s + y''_i s^2 / 2 + c3 s^3 + c4 s^4 + c5 s^5, the c's from the other end
    (and beyond the last row its Taylor polynomial of degree 2: never flown, the table covers
    the mission, but the last row is then evaluated at its own start too)."""
    from scipy.interpolate import PPoly
    t, y, yd, ydd = (np.asarray(v, float) for v in (t, y, yd, ydd))
    h = np.diff(t)
    a0, a1, a2 = y[:-1], yd[:-1], ydd[:-1] / 2.0
    # what the other end asks beyond the Taylor part of the start: value, rate, acceleration
    r0 = y[1:] - (a0 + a1 * h + a2 * h**2)
    r1 = yd[1:] - (a1 + 2 * a2 * h)
    r2 = ydd[1:] - 2 * a2
    # [h^3 h^4 h^5; 3h^2 4h^3 5h^4; 6h 12h^2 20h^3] c = r, solved in closed form
    c3 = (10 * r0 - 4 * r1 * h + r2 * h**2 / 2) / h**3
    c4 = (-15 * r0 + 7 * r1 * h - r2 * h**2) / h**4
    c5 = (6 * r0 - 3 * r1 * h + r2 * h**2 / 2) / h**5
    # one more piece after the last row, its Taylor polynomial (degree 2): at the last row
    # the value and rates are then the row's numbers too (PPoly takes the piece to the right)
    z = np.zeros(1)
    c = np.vstack([np.r_[c5, z], np.r_[c4, z], np.r_[c3, z], np.r_[a2, ydd[-1:] / 2.0], np.r_[a1, yd[-1:]],
                   np.r_[a0, y[-1:]]])
    return PPoly(c, np.r_[t, t[-1] + max(float(h[-1]), 1.0)])


@dataclass
class CommandTable:
    """Interpolated command channels: {channel: PPoly of the change from the trim (ft or rad)}
    on [t[0], t[-1]] (s); `source` names the file in messages."""

    t: np.ndarray
    curves: dict
    source: str = "<table>"

    @property
    def channels(self) -> tuple:
        return tuple(self.curves)

    def channel(self, t, channel: str):
        """(change, rate, acceleration, jerk) of a channel at times t (zeros if not given)."""
        t = np.asarray(t, float)
        if channel not in self.curves:
            return [np.zeros_like(t) for _ in range(4)]
        pp = self.curves[channel]
        return [pp(t, nu) for nu in range(4)]

    @classmethod
    def from_arrays(cls, t, values: dict, rates: dict | None = None, ends: str = "rest",
                    source: str = "<table>") -> "CommandTable":
        """A table from arrays in internal units: values {channel: change (ft, rad)}, rates
        {channel: (rate, acceleration)} for the channels given with them."""
        from scipy.interpolate import CubicSpline
        if ends not in ENDS:
            raise ValueError(f"ends must be one of {ENDS}, got {ends!r}")
        t = np.asarray(t, float)
        rates = rates or {}
        curves = {}
        for ch, y in values.items():
            y = np.asarray(y, float)
            if ch in rates:
                curves[ch] = quintic_hermite(t, y, *rates[ch])
            else:
                bc = ((1, 0.0), (1, 0.0)) if ends == "rest" else "not-a-knot"
                curves[ch] = CubicSpline(t, y, bc_type=bc)
        return cls(t, curves, source)

    @classmethod
    def read(cls, path, time_column: str, columns: dict, ends: str, end_time_s: float,
             mission: str, key: str = "mission.commands") -> "CommandTable":
        """Read and check a commands file (module docstring). columns: {channel or rate key:
        the file's column}; mission: the mission file's name for messages; key: the key
        path of the commands section."""
        path = Path(path)
        where = f"{mission}: {key}"
        if path.suffix.lower() not in SUFFIXES:
            raise ConfigError(f"{where}.file: expected a file ending in .csv or .parquet, got '{path}'")
        try:
            size = path.stat().st_size
        except FileNotFoundError:
            raise ConfigError(f"{where}.file: expected an existing file, got '{path}' (not found)") from None
        except OSError as exc:
            raise ConfigError(f"{where}.file: expected a readable file, got '{path}' "
                              f"({type(exc).__name__}: {exc.strerror or exc})") from None
        if size > MAX_FILE_BYTES:
            raise ConfigError(f"{where}.file: expected at most {MAX_FILE_BYTES:,} bytes, got {size:,} ('{path}')")
        frame = _read_frame(path, where)
        name = f"'{path}'"
        wanted = [time_column] + list(columns.values())
        missing = [c for c in wanted if c not in frame.columns]
        if missing:
            have = ", ".join(str(c) for c in list(frame.columns)[:8])
            raise ConfigError(f"{where}.columns: expected a column '{missing[0]}' in {name}, got the columns {have}")
        if len(frame) < 2:
            raise ConfigError(f"{where}.file: expected at least 2 rows in {name}, got {len(frame)}")
        if len(frame) > MAX_ROWS:
            raise ConfigError(f"{where}.file: expected at most {MAX_ROWS:,} rows in {name}, got {len(frame):,}")
        data = {}
        for col in wanted:
            data[col] = _numbers(frame[col], col, name, where)
        t = data[time_column]
        step = np.diff(t)
        if np.any(step <= 0):
            k = int(np.flatnonzero(step <= 0)[0]) + 1
            raise ConfigError(f"{where}.time_column: expected strictly increasing times in column '{time_column}' "
                              f"of {name}, got {t[k]:.9g} s after {t[k - 1]:.9g} s at row {k + 1}")
        if t[0] > 0.0:
            raise ConfigError(f"{where}.time_column: expected the first time at or before 0 s (the mission's start) "
                              f"in {name}, got {t[0]:.9g} s")
        if t[-1] < end_time_s - END_SLACK_S:
            raise ConfigError(f"{where}.file: expected times up to mission.end_time_s = {end_time_s:g} s in {name} "
                              f"(a history shorter than the mission), got the last at {t[-1]:.9g} s")
        values, rates = {}, {}
        for ck, (ch, scale) in CHANNEL_KEYS.items():
            if ck not in columns:
                continue
            values[ch] = data[columns[ck]] * scale
            r1, r2 = RATE_KEYS[ck]
            if r1 in columns:
                rates[ch] = (data[columns[r1]] * scale, data[columns[r2]] * scale)
        return cls.from_arrays(t, values, rates, ends, source=str(path))


def _read_frame(path: Path, where: str):
    import pandas as pd
    try:
        if path.suffix.lower() == ".csv":
            return pd.read_csv(path, comment="#")
        return pd.read_parquet(path)
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        what = "CSV" if path.suffix.lower() == ".csv" else "Parquet"
        why = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ConfigError(f"{where}.file: expected a {what} table, got '{path}' ({why[:200]})") from None
    except Exception as exc:  # pyarrow's and pandas' parser errors have no common base
        why = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ConfigError(f"{where}.file: expected a readable table, got '{path}' ({type(exc).__name__}: "
                          f"{why[:200]})") from None


def _numbers(series, col, name, where) -> np.ndarray:
    import pandas as pd
    vals = pd.to_numeric(series, errors="coerce").to_numpy(dtype=float)
    bad = ~np.isfinite(vals)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ConfigError(f"{where}.columns: expected finite numbers in column '{col}' of {name}, "
                          f"got {series.iloc[k]!r} at row {k + 1}")
    return vals


def write_csv(path, t, columns: dict, header: str | None = None) -> None:
    """Write a commands file (CSV): t_s then the given columns {name: values}, every number
    with 17 significant digits so that it reads back to the same double."""
    lines = []
    if header:
        lines += [f"# {line}" for line in header.splitlines()]
    names = ["t_s", *columns]
    lines.append(",".join(names))
    cols = [np.asarray(t, float)] + [np.asarray(v, float) for v in columns.values()]
    for row in zip(*cols):
        lines.append(",".join(repr(float(v)) for v in row))
    Path(path).write_text("\n".join(lines) + "\n")
