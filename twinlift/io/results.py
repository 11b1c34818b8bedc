"""The series of a run: its columns and units, the rows of each chunk, and the files.

One row per step (the state at the start of the step, the control applied over it).
Columns (units in COLUMN_UNITS; the edge's units: degrees, z down as inside):
  t (s); the state x1 y1 z1 phi1 theta1 psi1 ... x4 y4 z4 phi4 theta4 psi4 (ft, z down;
  deg) then xd1 yd1 zd1 p1 q1 r1 ... (ft/s; deg/s); T1..T4 (lb); the controls theta0_1
  A1s_1 B1s_1 theta0TR_1 theta0_2 ... (deg); the commands xbar_c ybar_c z4_c (ft, z down);
  y_<output> and yc_<output> for the 14 outputs of Eq. 50 (ft, deg); flapping (deg); the
  SAS share sas_<control> and the outer loop's share out_<control> (deg); the load's
  aerodynamic force (lb, inertial axes) and specific force (ft/s^2); the smallest singular
  value of D and its numerical rank; cable-length residuals (ft) and the largest length
  error a step's integration made before the projection (len_drift, ft); saturation flags (-1 at the lower limit, +1 at the
  upper, 0 inside); the air velocity at each body wind_u_n wind_v_n wind_w_n (ft/s,
  inertial axes, n = 1..4; at a helicopter's fuselage reference point); rotor shaft power
  P_mr_i, P_tr_i (hp).

Files: timeseries.csv (full float precision, written by a child process while the flight
computes), timeseries.parquet (the same columns, units in the column metadata),
trim.json, summary.json (strict JSON: non-finite numbers are null).
"""

from __future__ import annotations

import functools
import json
import math
import os
import signal
from pathlib import Path

import numpy as np

from .. import signals
from ..errors import OutputError

RAD2DEG = 180.0 / math.pi  # rad -> deg, at the edge
HP = 550.0                 # ft lb/s per hp

STATE_COLS = list(signals.STATE)
CONTROL_COLS = list(signals.CONTROLS)
OUTPUT_NAMES = signals.OUTPUTS
FLAP_COLS = list(signals.FLAPPING)
WIND_COLS = [f"wind_{c}_{n}" for n in (1, 2, 3, 4) for c in "uvw"]
POWER_COLS = ["P_mr_1", "P_tr_1", "P_mr_2", "P_tr_2"]
#: the drive train's columns (system.engines other than none; signals.DRIVE_OUT): the
#: main-rotor speeds (rad/s) and the power available (hp)
DRIVE_COLS = list(signals.DRIVE_OUT)
#: the measured state (mission.sensors: what the law saw, twinlift.control.sensors), after
#: the others, only when the mission has sensors: ``measured_`` + each STATE name
MEASURED_COLS = [f"measured_{n}" for n in STATE_COLS]
#: the air point that stands for each body in the wind columns
WIND_POINTS = ("fus_1", "fus_2", "bar", "load")


@functools.lru_cache(maxsize=4)
def columns(drive: bool = False, measured: bool = False) -> tuple:
    """The series' column names, in order (timeseries.csv's header); drive: the plant has
    the rotor speed as a state (structure.Plant.drive), whose DRIVE_COLS come next;
    measured: the mission has sensors (structure.Structure.sensors), MEASURED_COLS last."""
    cols = ["t"] + STATE_COLS + ["T1", "T2", "T3", "T4"] + CONTROL_COLS + ["xbar_c", "ybar_c", "z4_c"]
    cols += [f"y_{n}" for n in OUTPUT_NAMES] + [f"yc_{n}" for n in OUTPUT_NAMES]
    cols += FLAP_COLS + [f"sas_{c}" for c in CONTROL_COLS] + [f"out_{c}" for c in CONTROL_COLS]
    cols += ["Fx4_aero", "Fy4_aero", "Fz4_aero", "ax4_aero", "ay4_aero", "az4_aero"]
    cols += ["sigma_min_D", "rank_D", "len_err_1", "len_err_2", "len_err_3", "len_err_4", "len_drift"]
    cols += [f"sat_{c}" for c in CONTROL_COLS]
    cols += WIND_COLS + POWER_COLS
    if drive:
        cols += DRIVE_COLS
    if measured:
        cols += MEASURED_COLS
    return tuple(cols)


def _is_angle(name: str) -> bool:
    base = name.rstrip("0123456789")
    return base in ("phi", "theta", "psi")


def _is_rate(name: str) -> bool:
    return name[:1] in "pqr" and name[1:].isdigit()


@functools.lru_cache(maxsize=4)
def column_units(drive: bool = False, measured: bool = False) -> dict:
    """{column: unit} of the series of columns(drive, measured) (also the Parquet column
    metadata); a measured_ column has its state's unit."""
    u = {"t": "s"}
    for n in STATE_COLS:
        u[n] = "deg" if _is_angle(n) else "deg/s" if _is_rate(n) else "ft/s" if n.startswith(("xd", "yd", "zd")) \
            else "ft (z down)" if n.startswith("z") else "ft"
    for n in ("T1", "T2", "T3", "T4"):
        u[n] = "lb"
    for n in CONTROL_COLS:
        u[n] = "deg"
    u.update({"xbar_c": "ft", "ybar_c": "ft", "z4_c": "ft (z down)"})
    for pre in ("y_", "yc_"):
        for k, n in enumerate(OUTPUT_NAMES):
            u[pre + n] = "deg" if k in signals.OUTPUT_ANGLES else "ft (z down)" if n in ("z4", "dz") else "ft"
    for n in FLAP_COLS:
        u[n] = "deg"
    for n in CONTROL_COLS:
        u[f"sas_{n}"] = u[f"out_{n}"] = "deg"
    u.update({"Fx4_aero": "lb", "Fy4_aero": "lb", "Fz4_aero": "lb (z down)",
              "ax4_aero": "ft/s^2", "ay4_aero": "ft/s^2", "az4_aero": "ft/s^2 (z down)", "sigma_min_D": "-",
              "rank_D": "-", "len_drift": "ft"})
    for i in (1, 2, 3, 4):
        u[f"len_err_{i}"] = "ft"
    for n in CONTROL_COLS:
        u[f"sat_{n}"] = "-1/0/+1"
    for n in WIND_COLS:
        u[n] = "ft/s (inertial, z down)"
    for n in POWER_COLS:
        u[n] = "hp"
    if drive:
        u.update({"omega_mr_1": "rad/s", "omega_mr_2": "rad/s", "P_avail_1": "hp", "P_avail_2": "hp"})
    if measured:
        u.update({m: u[n] for m, n in zip(MEASURED_COLS, STATE_COLS)})
    return u


def units_of(names) -> dict:
    """column_units of a series with these column names."""
    names = set(names)
    return column_units(DRIVE_COLS[0] in names, MEASURED_COLS[0] in names)


@functools.lru_cache(maxsize=1)
def _angle_rows() -> np.ndarray:
    return np.array([_is_angle(n) or _is_rate(n) for n in STATE_COLS])


def rows(t, X, out, yc, u_trim, m4, air, drive: bool = False, measured=None) -> np.ndarray:
    """The series' rows (K x ncols) of a chunk: times, states at each step's start, the
    step outputs (split), commands, the plant's air input (AIR.size x K); drive: with the
    drive train's columns (columns(drive)); measured: the state the law saw (48 x K,
    internal units), with MEASURED_COLS (columns(drive, True))."""
    x = X[:signals.NX].copy()
    x[_angle_rows()] *= RAD2DEG
    ang = list(signals.OUTPUT_ANGLES)
    y = out["y"].copy()
    ycc = yc.copy()
    y[ang] *= RAD2DEG
    ycc[ang] *= RAD2DEG
    F = out["load_aero_force"]
    plant_air = air[signals.AIR.slice("plant")]
    wind = np.vstack([plant_air[signals.air_point(p)] for p in WIND_POINTS])
    cols = [t[None, :], x, out["T"], out["u"] * RAD2DEG, yc[0:3], y, ycc, out["flapping"] * RAD2DEG,
            (out["u_in"] - u_trim[:, None]) * RAD2DEG, out["u_out"] * RAD2DEG, F, F / m4,
            out["sigma_min"][None, :], out["rank_D"][None, :], out["length_error"],
            np.abs(out["drift"]).max(axis=0)[None, :], out["saturated"], wind, out["power"] / HP]
    if drive:
        cols.append(out["drive"])
    if measured is not None:
        xm = np.array(measured, float)
        xm[_angle_rows()] *= RAD2DEG
        cols.append(xm)
    M = np.vstack(cols)
    n = len(columns(drive, measured is not None))
    assert M.shape[0] == n, (M.shape, n)
    return M.T


# ---------------------------------------------------------------- writing files

def _format_block(block: np.ndarray) -> str:
    # repr() of a float is its shortest round-trip form: full precision, compact
    return "\n".join(",".join(map(repr, r)) for r in block.tolist()) + "\n"


def _csv_child(conn, path: str, parent_end) -> None:
    """The CSV writer's child process: formats the blocks it receives and appends them to
    path; None ends the file. Reports ("ok", rows) or ("error", message) back."""
    parent_end.close()  # else a parent that dies would never give this end an EOF
    # Ctrl-C (and a SIGTERM sent to the process group, e.g. by a job controller) reaches
    # this child too: the parent turns either into a clean stop and still closes the file,
    # so the child must keep going; the parent's _kill() ends it with SIGKILL.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    ignore_file_size_signal()
    n = 0
    try:
        with open(path, "a") as fh:
            while True:
                try:
                    block = conn.recv()
                except EOFError:  # the parent went away without closing: leave it
                    return
                if block is None:
                    break
                fh.write(_format_block(block))
                n += block.shape[0]
        conn.send(("ok", n))
    except BaseException as exc:  # disk full, permissions, ...: reported to the parent
        try:
            conn.send(("error", os_cause(exc)))
        except OSError:
            pass


def ignore_file_size_signal() -> None:
    """Let a write beyond `ulimit -f` fail with EFBIG instead of killing the process."""
    if hasattr(signal, "SIGXFSZ"):
        try:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        except ValueError:  # not the main thread
            pass


def os_cause(exc: BaseException) -> str:
    """A short cause of an OSError (or any error) for a one-line message."""
    import errno
    if isinstance(exc, OSError) and exc.errno is not None:
        words = {errno.ENOSPC: "no space left on the device", errno.EFBIG: "the file-size limit was reached",
                 errno.EROFS: "the file system is read-only", errno.EACCES: "permission denied",
                 errno.EPERM: "operation not permitted", errno.EISDIR: "a folder has that name",
                 errno.EDQUOT: "the disk quota was reached"}
        return words.get(exc.errno, exc.strerror or str(exc))
    return f"{type(exc).__name__}: {exc}"


def _mp_context():
    import multiprocessing as mp
    import sys
    methods = mp.get_all_start_methods()
    # fork is instant; from Python 3.12 on it warns in a multi-threaded parent (CasADi,
    # BLAS), so forkserver there
    if "fork" in methods and sys.version_info < (3, 12):
        return mp.get_context("fork")
    return mp.get_context("forkserver" if "forkserver" in methods else "spawn")


class CsvWriter:
    """Streams rows into a CSV file (the header: columns()).

    Formatting the floats is what a CSV costs (about 0.5 us a value: 1 s for the paper's
    mission, half a minute for an hour of flight), and it would run on the same core as the
    flight. So by default a child process formats and writes, fed one block at a time
    through a pipe: it works while the flight computes the next chunk (the pipe holds about
    one block, so memory stays bounded), and close() waits for it. The file is the same,
    byte for byte. background=False (or TWINLIFT_CSV_PROCESS=0) writes in this process; so
    does a writer whose child cannot be started. Errors become OutputError.
    """

    def __init__(self, path: Path, background: bool | None = None, names=None):
        self.path = Path(path)
        self.rows = 0
        self._proc = self._conn = None
        try:
            self.fh = open(self.path, "w")
            self.fh.write(",".join(columns() if names is None else names) + "\n")
        except OSError as exc:
            raise OutputError(f"{self.path}: cannot write it ({os_cause(exc)})") from None
        if background is None:
            background = os.environ.get("TWINLIFT_CSV_PROCESS", "1") != "0"
        if background:
            try:
                self.fh.close()
                ctx = _mp_context()
                self._conn, child = ctx.Pipe()
                self._proc = ctx.Process(target=_csv_child, args=(child, str(self.path), self._conn),
                                         name="twinlift-csv", daemon=True)
                self._proc.start()
                child.close()
                self.fh = None
            except (OSError, ValueError, RuntimeError, ImportError) as exc:
                if isinstance(exc, OSError) and exc.errno is not None and exc.errno not in (11, 12, 24):
                    raise OutputError(f"{self.path}: cannot write it ({os_cause(exc)})") from None
                self._proc = self._conn = None
                self.fh = open(self.path, "a")

    def write(self, block: np.ndarray) -> None:
        try:
            if self._proc is None:
                self.fh.write(_format_block(block))
            else:
                self._conn.send(np.ascontiguousarray(block, dtype=float))
        except OSError as exc:  # the child stopped: its reason, if it gave one
            why = self._child_status(exc) if self._proc is not None else os_cause(exc)
            raise OutputError(f"{self.path}: writing failed ({why})") from None
        self.rows += block.shape[0]

    def _child_status(self, exc=None) -> str:
        msg = os_cause(exc) if exc is not None else "the writer process stopped"
        try:
            if self._conn.poll(0.5):
                status, info = self._conn.recv()
                if status == "error":
                    msg = info
        except (OSError, EOFError):
            pass
        return msg

    def close(self) -> Path:
        try:
            if self._proc is None:
                self.fh.close()
            else:
                status, info = None, "the writer process stopped without a word"
                try:
                    self._conn.send(None)
                    status, info = self._conn.recv()
                except (OSError, EOFError):
                    pass
                self._proc.join()
                self._conn.close()
                self._proc = None
                if status != "ok":
                    raise OutputError(f"{self.path}: writing failed ({info})")
        except OSError as exc:
            self.abort()
            raise OutputError(f"{self.path}: writing failed ({os_cause(exc)})") from None
        except BaseException:
            self.abort()
            raise
        return self.path

    def abort(self) -> None:
        """Stop writing and remove the file (it is this writer's own, incomplete)."""
        try:
            if self._proc is None:
                if self.fh is not None:
                    self.fh.close()
            else:
                if self._proc.is_alive():
                    self._proc.kill()  # SIGKILL: the child ignores SIGINT and SIGTERM
                self._proc.join()
                try:
                    self._conn.close()
                except OSError:
                    pass
                self._proc = None
        finally:
            self.path.unlink(missing_ok=True)


#: the Parquet schema-metadata key pandas (>= 2.1) reads into ``DataFrame.attrs``
PANDAS_ATTRS = "PANDAS_ATTRS"


def write_parquet(path: Path, data: np.ndarray, metadata: dict | None = None, names=None) -> Path:
    """The series as Parquet (pyarrow), each column's unit in its field metadata and all of
    them in ``attrs["units"]`` of the DataFrame that ``pandas.read_parquet`` returns (the
    schema's PANDAS_ATTRS entry, which pandas writes and reads for ``df.attrs``);
    ``metadata``: more schema entries (JSON), e.g. ``{"twinlift": {...}}``."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    names = columns() if names is None else names
    units = units_of(names)
    fields = [pa.field(n, pa.float64(), metadata={"unit": units[n]}) for n in names]
    meta = {k: json.dumps(v) for k, v in (metadata or {}).items()}
    meta[PANDAS_ATTRS] = json.dumps({"units": {n: units[n] for n in names}})
    schema = pa.schema(fields, metadata=meta)
    cols = np.asfortranarray(data)  # each column contiguous: pyarrow takes it without a strided copy
    table = pa.Table.from_arrays([pa.array(cols[:, k]) for k in range(cols.shape[1])], schema=schema)
    try:
        pq.write_table(table, path, compression="snappy")
    except OSError as exc:
        Path(path).unlink(missing_ok=True)
        raise OutputError(f"{path}: writing failed ({os_cause(exc)})") from None
    return Path(path)


def json_text(data: dict, indent: int | None = 2) -> str:
    """Strict JSON (NaN and infinities become null); indent None: one line."""
    return json.dumps(finite(data), indent=indent, allow_nan=False, sort_keys=indent is None) + "\n"


def write_json(path: Path, data: dict) -> Path:
    try:
        Path(path).write_text(json_text(data))
    except OSError as exc:
        Path(path).unlink(missing_ok=True)
        raise OutputError(f"{path}: writing failed ({os_cause(exc)})") from None
    return Path(path)


def finite(v):
    """v with numpy scalars and arrays as Python values and non-finite floats as None."""
    if isinstance(v, dict):
        return {str(k): finite(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [finite(x) for x in v]
    if isinstance(v, np.ndarray):
        return finite(v.tolist())
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    if isinstance(v, Path):
        return str(v)
    raise TypeError(f"cannot write {type(v).__name__} to JSON")


def read_csv(path) -> dict:
    """timeseries.csv as {column: array} (for tests and scripts)."""
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    names = Path(path).read_text().split("\n", 1)[0].split(",")
    return {n: data[:, k] for k, n in enumerate(names)}


def read_series(folder):
    """The series of a results folder as a pandas DataFrame (Parquet if there, else CSV),
    with the units in ``df.attrs["units"]``."""
    import pandas as pd
    folder = Path(folder)
    pq_path, csv_path = folder / "timeseries.parquet", folder / "timeseries.csv"
    if pq_path.is_file():
        df = pd.read_parquet(pq_path)
    elif csv_path.is_file():
        df = pd.read_csv(csv_path)
    else:
        raise FileNotFoundError(f"{folder}: no timeseries.parquet or timeseries.csv")
    df.attrs["units"] = {k: v for k, v in column_units(True, True).items() if k in df.columns}
    return df
