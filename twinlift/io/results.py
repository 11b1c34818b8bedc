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
import threading
from pathlib import Path

import numpy as np

from .. import signals
from ..errors import OutputError

RAD2DEG = 180.0 / math.pi  # rad -> deg, at the edge
HP = 550.0                 # ft lb/s per hp

G = signals.SERIES_GROUPS
STATE_COLS = list(G["state"])
CONTROL_COLS = list(G["controls"])
OUTPUT_NAMES = signals.OUTPUTS
FLAP_COLS = list(G["flapping"])
WIND_COLS = list(G["air"])
POWER_COLS = list(G["power"])
#: the drive train's columns (system.engines other than none; signals.DRIVE_OUT): the
#: main-rotor speeds (rad/s) and the power available (hp)
DRIVE_COLS = list(G["drive"])
#: the measured state (mission.sensors: what the law saw, twinlift.control.sensors), after
#: the others, only when the mission has sensors: ``measured_`` + each STATE name
MEASURED_COLS = list(G["measured"])
#: the events' state (mission.events; twinlift.flight.events), last, only when the mission
#: has events: engines out per helicopter (0, 1, 2), each cable intact (1) or broken (0)
EVENT_COLS = list(G["events"])
#: the load's ground contact (system.ground, twinlift.model.contact), last, only with a ground:
#: the total normal force (lb), the lowest corner's height above the ground (ft) and the phase
#: (PHASES' index: 0 airborne, 1 on_ground: the ground carries some of the load, contact_N > 0)
GROUND_COLS = list(G["ground"])
#: the phase column's codes: its value is the index of the name
PHASES = ("airborne", "on_ground")
#: the air point that stands for each body in the wind columns
WIND_POINTS = ("fus_1", "fus_2", "bar", "load")


@functools.lru_cache(maxsize=8)
def columns(drive: bool = False, measured: bool = False, events: bool = False, ground: bool = False) -> tuple:
    """The series' column names, in order (timeseries.csv's header): the groups of
    signals.SERIES_GROUPS in order; drive: the plant has the rotor speed as a state
    (structure.Plant.drive), whose DRIVE_COLS come in their place; measured: the mission has
    sensors (structure.Structure.sensors), MEASURED_COLS; events: the mission has events
    (structure.Structure.events), EVENT_COLS; ground: the plant has the ground
    (structure.Plant.ground), GROUND_COLS last."""
    have = {"drive": drive, "measured": measured, "events": events, "ground": ground}
    return tuple(c for g, cols in G.items() if have.get(g, True) for c in cols)


def _is_angle(name: str) -> bool:
    base = name.rstrip("0123456789")
    return base in ("phi", "theta", "psi")


def _is_rate(name: str) -> bool:
    return name[:1] in "pqr" and name[1:].isdigit()


@functools.lru_cache(maxsize=8)
def column_units(drive: bool = False, measured: bool = False, events: bool = False, ground: bool = False) -> dict:
    """{column: unit} of the series of columns(drive, measured, events, ground) (also the
    Parquet column metadata); a measured_ column has its state's unit."""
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
    if events:
        u.update({n: "engines (0, 1, 2)" if n.startswith("engines_out") else "1 intact / 0 broken"
                  for n in EVENT_COLS})
    if ground:
        u.update({"contact_N": "lb", "load_bottom_ft": "ft (up, above the ground)",
                  "phase": "0 airborne, 1 on_ground"})
    return u


def units_of(names) -> dict:
    """column_units of a series with these column names (any subset: output.columns may
    keep a later column of an optional group alone)."""
    names = set(names)
    return {k: v for k, v in column_units(True, True, True, True).items() if k in names}


def expand_columns(items, drive: bool = False, measured: bool = False, where: str = "output.columns",
                   events: bool = False, ground: bool = False) -> tuple:
    """The series' column names that `output.columns` items (group names of
    signals.SERIES_GROUPS or column names) select, in the series' order, ``t`` first;
    ValueError (one line, naming where) for a group or column this series does not have."""
    have = columns(drive, measured, events, ground)
    want = {"t"}
    for item in items:
        cols = signals.SERIES_GROUPS.get(item, (item,) if item in signals.SERIES_COLUMNS else None)
        if cols is None:
            raise ValueError(f"{where}: unknown column or group {item!r}")
        missing = [c for c in cols if c not in have]
        if missing:
            need = {"drive": "system.engines", "measured": "mission.sensors", "events": "mission.events",
                    "ground": "system.ground"}
            group = next(g for g in signals.SERIES_OPTIONAL if item == g or item in signals.SERIES_GROUPS[g])
            why = f"the series has it only with {need[group]}"
            raise ValueError(f"{where}: {item!r}: {why}")
        want.update(cols)
    return tuple(c for c in have if c in want)


class Selection:
    """What of a run's series is written (`output.columns`, `.rate_hz`, `.precision`): the
    columns, every `stride`-th row from row 0 plus the last row, float64 or float32. The
    run itself (the monitor, the scorecard, Run.series) keeps every step; only the files
    are thinned.

    rows(block) selects from consecutive blocks of a stream (a row's index is its place
    in the stream), holding back a block's last row when it is off the grid: finish()
    gives it if no row followed, so the series' last row is always written. apply(data)
    does the same to a whole series."""

    def __init__(self, all_names, names=None, stride: int = 1, precision: str = "float64"):
        self.all_names = tuple(all_names)
        self.names = self.all_names if names is None else tuple(names)
        self.index = None if self.names == self.all_names else \
            np.array([self.all_names.index(n) for n in self.names], dtype=np.intp)
        self.stride = int(stride)
        self.dtype = np.dtype(np.float32 if precision == "float32" else np.float64)
        self.precision = self.dtype.name
        self._seen = 0
        self._held = None

    @classmethod
    def of(cls, output, all_names, dt: float) -> "Selection":
        """The selection of a mission's output section (config.schema.Output) for a series
        with these columns at time step dt (s)."""
        names = set(all_names)
        names = None if output.columns is None else expand_columns(
            output.columns, DRIVE_COLS[0] in names, MEASURED_COLS[0] in names, events=EVENT_COLS[0] in names,
            ground=GROUND_COLS[0] in names)
        stride = 1 if output.rate_hz is None else int(round(1.0 / (output.rate_hz * dt)))
        return cls(all_names, names, stride, output.precision)

    @property
    def trivial(self) -> bool:
        """Every column, every row, float64: the files as the run holds them."""
        return self.index is None and self.stride == 1 and self.dtype == np.float64

    def _cast(self, block):
        if self.index is not None:
            block = block[:, self.index]
        return block.astype(self.dtype, copy=False)

    def rows(self, block: np.ndarray) -> np.ndarray:
        """The rows and columns of the next block of the stream that are written now."""
        n = block.shape[0]
        if self.stride == 1 or n == 0:  # an empty block keeps what is held back
            self._seen += n
            return self._cast(block[:0] if n == 0 else block)
        k = np.arange(self._seen, self._seen + n)
        self._seen += n
        keep = k % self.stride == 0
        self._held = None if keep[-1] else block[-1:].copy()
        return self._cast(block[keep])

    def finish(self) -> np.ndarray:
        """The last row of the stream if it was held back (off the grid), else no row."""
        held, self._held = self._held, None
        if held is None:
            return self._cast(np.empty((0, len(self.all_names))))
        return self._cast(held)

    def apply(self, data: np.ndarray) -> np.ndarray:
        """The written part of a whole series (its last row always in)."""
        if self.trivial:
            return data
        if self.stride > 1 and data.shape[0]:
            keep = np.zeros(data.shape[0], bool)
            keep[::self.stride] = True
            keep[-1] = True
            data = data[keep]
        return self._cast(data)

    def describe(self) -> dict:
        return {"columns": len(self.names), "stride": self.stride, "precision": self.precision}


@functools.lru_cache(maxsize=1)
def _angle_rows() -> np.ndarray:
    return np.array([_is_angle(n) or _is_rate(n) for n in STATE_COLS])


def rows(t, X, out, yc, u_trim, m4, air, drive: bool = False, measured=None, events=None,
         ground=None) -> np.ndarray:
    """The series' rows (K x ncols) of a chunk: times, states at each step's start, the
    step outputs (split), commands, the plant's air input (AIR.size x K); drive: with the
    drive train's columns (columns(drive)); measured: the state the law saw (48 x K,
    internal units), with MEASURED_COLS (columns(drive, True)); events: the events' input of
    the steps (signals.EVENT_INPUTS x K), with EVENT_COLS (columns(drive, measured, True)); ground: the GROUND_COLS rows (3 x K: normal force lb,
    bottom height ft, phase code), with columns(drive, measured, events, True)."""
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
    if events is not None:
        from ..flight.events import Schedule  # the columns of the input
        cols.append(Schedule.columns(events))
    if ground is not None:
        cols.append(np.asarray(ground, float))
    M = np.vstack(cols)
    n = len(columns(drive, measured is not None, events is not None, ground is not None))
    assert M.shape[0] == n, (M.shape, n)
    return M.T


# ---------------------------------------------------------------- writing files

def _format_block(block: np.ndarray) -> str:
    # repr() of a float is its shortest round-trip form: full precision, compact; a
    # float32 series (output.precision) with 9 significant digits, which read back to the
    # same float32 (IEEE 754: 9 digits round-trip binary32)
    if block.dtype == np.float32:
        return "\n".join(",".join(map("{:.9g}".format, r)) for r in block.tolist()) + "\n"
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
    one block), and close() waits for it. A thread of this process sends the blocks, so
    the flight never waits for the child's formatting (the blocks queue in memory: the run
    holds its whole series anyway) and the child can still be formatting while the run's
    other files are written, until close(). The file is the same, byte for byte. background=False (or TWINLIFT_CSV_PROCESS=0) writes in this process; so
    does a writer whose child cannot be started. Errors become OutputError. select: a
    Selection of the rows (the stream's) and columns written (names: the stream's
    columns then); None: all of them.
    """

    def __init__(self, path: Path, background: bool | None = None, names=None, select: "Selection | None" = None):
        self.path = Path(path)
        self.rows = 0
        self._proc = self._conn = None
        self.select = None if select is None or select.trivial else select
        if select is not None:
            names = select.names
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
                self._queue, self._send_error = [], None
                self._ready = threading.Condition()
                self._sender = threading.Thread(target=self._send_loop, name="twinlift-csv-send", daemon=True)
                self._sender.start()
            except (OSError, ValueError, RuntimeError, ImportError) as exc:
                if isinstance(exc, OSError) and exc.errno is not None and exc.errno not in (11, 12, 24):
                    raise OutputError(f"{self.path}: cannot write it ({os_cause(exc)})") from None
                self._proc = self._conn = None
                self.fh = open(self.path, "a")

    def write(self, block: np.ndarray) -> None:
        if self.select is not None:
            block = self.select.rows(block)
        self._put(block)

    #: blocks queued for the sender at most (about 0.5 MB each for the paper's mission): a
    #: writer further behind makes write() wait, so memory stays bounded
    MAX_QUEUED = 64

    def _send_loop(self) -> None:
        """The sender thread: the queued blocks to the child, in order, until None (the end);
        a failure is kept for the next write or close to report (the rest is dropped)."""
        while True:
            with self._ready:
                while not self._queue:
                    self._ready.wait()
                item = self._queue.pop(0)
                self._ready.notify_all()
            if item is None:
                return
            if self._send_error is None:
                try:
                    self._conn.send(item)
                except BaseException as exc:  # noqa: BLE001 - any failure ends the file: reported
                    self._send_error = exc if isinstance(exc, OSError) else OSError(f"{type(exc).__name__}: {exc}")

    def _enqueue(self, item) -> None:
        with self._ready:
            while item is not None and len(self._queue) >= self.MAX_QUEUED and self._sender.is_alive():
                self._ready.wait(1.0)
            self._queue.append(item)
            self._ready.notify_all()

    def drain(self) -> None:
        """Wait until every block written so far has been handed to the child and end the
        sender thread (before this process forks, e.g. for the figures); the child may still
        be formatting. Later writes are sent directly."""
        sender = getattr(self, "_sender", None)
        if sender is not None:
            self._enqueue(None)
            sender.join()
            self._sender = None

    def _put(self, block: np.ndarray) -> None:
        if not block.shape[0]:
            return
        try:
            if self._proc is None:
                self.fh.write(_format_block(block))
            else:
                if self._send_error is not None:
                    raise self._send_error
                block = np.array(block, dtype=block.dtype if block.dtype == np.float32 else float, order="C",
                                 copy=True)  # a copy: the caller may reuse its array once write() returns
                if self._sender is None:  # drained: sent here
                    self._conn.send(block)
                else:
                    self._enqueue(block)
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
            if self.select is not None:
                self._put(self.select.finish())  # the last row, if it was off the grid
            if self._proc is None:
                self.fh.close()
            else:
                status, info = None, "the writer process stopped without a word"
                self.drain()
                if self._send_error is not None:  # the child stopped: its reason, if it gave one
                    why = self._child_status(self._send_error)
                    self.abort()
                    raise OutputError(f"{self.path}: writing failed ({why})")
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
                if info != self.rows:  # every row written reached the file, or it does not count
                    raise OutputError(f"{self.path}: writing failed (the writer process wrote {info} of "
                                      f"{self.rows} rows)")
        except OutputError:
            self.abort()
            raise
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
                sender = getattr(self, "_sender", None)
                if sender is not None:  # its send fails on the dead child's pipe, or it is idle
                    with self._ready:
                        self._queue.clear()
                    self.drain()
                try:
                    self._conn.close()
                except OSError:
                    pass
                self._proc = None
        finally:
            self.path.unlink(missing_ok=True)


#: the Parquet schema-metadata key pandas (>= 2.1) reads into ``DataFrame.attrs``
PANDAS_ATTRS = "PANDAS_ATTRS"


def write_parquet(path: Path, data: np.ndarray, metadata: dict | None = None, names=None,
                  select: "Selection | None" = None) -> Path:
    """The series as Parquet (pyarrow), each column's unit in its field metadata and all of
    them in ``attrs["units"]`` of the DataFrame that ``pandas.read_parquet`` returns (the
    schema's PANDAS_ATTRS entry, which pandas writes and reads for ``df.attrs``);
    ``metadata``: more schema entries (JSON), e.g. ``{"twinlift": {...}}``; select: a
    Selection of the rows, columns and precision written (names: data's columns then)."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    names = columns() if names is None else names
    if select is not None:
        data, names = select.apply(data), select.names
    units = units_of(names)
    kind = pa.float32() if data.dtype == np.float32 else pa.float64()
    fields = [pa.field(n, kind, metadata={"unit": units[n]}) for n in names]
    meta = {k: json.dumps(v) for k, v in (metadata or {}).items()}
    meta[PANDAS_ATTRS] = json.dumps({"units": {n: units[n] for n in names}})
    schema = pa.schema(fields, metadata=meta)
    cols = np.asfortranarray(data)  # each column contiguous: pyarrow takes it without a strided copy
    # Array.from_buffers, not pa.array: pa.array asks whether its argument is a pandas
    # object and so imports pandas (about 1 s) into a run that never uses it
    table = pa.Table.from_arrays([pa.Array.from_buffers(kind, cols.shape[0], [None, pa.py_buffer(cols[:, k])])
                                  for k in range(cols.shape[1])], schema=schema)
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
    df.attrs["units"] = units_of(df.columns)
    return df
