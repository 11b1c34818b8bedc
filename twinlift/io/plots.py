"""The paper's Figs. 5-12 from a run, as matplotlib Figures (no pyplot, no global state).

fig05_load_x        load longitudinal position x4 (ft) and its command
fig06_load_y        load lateral position y4 (ft) and its command
fig07_load_height   load height (ft, up) and its command
fig08_roll          helicopter roll attitudes phi1, phi2 (deg)
fig09_pitch         helicopter pitch attitudes theta1, theta2 (deg)
fig10_yaw           helicopter yaw attitudes psi1, psi2 and their command (deg)
fig11_tensions      cable tensions T1..T4 (lb)
fig12_load_aero     load aerodynamic specific force, inertial components (ft/s^2)

Figures are built on matplotlib.figure.Figure directly: they follow the user's style
(rcParams) and backend, need no display, and leave pyplot's state alone. A run that stopped
early says so in every title.
"""

from __future__ import annotations

from pathlib import Path

FIGURE_NAMES = ("fig05_load_x", "fig06_load_y", "fig07_load_height", "fig08_roll",
                "fig09_pitch", "fig10_yaw", "fig11_tensions", "fig12_load_aero")
FORMATS = ("png", "pdf", "svg")


def file_names(fmt: str = "png") -> list[str]:
    return [f"{n}.{fmt}" for n in FIGURE_NAMES]


def envelope(t, y, buckets: int = 1500):
    """(t, y) thinned for drawing: the first, minimum, maximum and last sample of each of
    `buckets` runs of samples, in time order; drawn at a figure's width this is the same
    line (every peak kept) with a fraction of the points."""
    import numpy as np
    t, y = np.asarray(t), np.asarray(y)
    n = len(t)
    if n <= 4 * buckets:
        return t, y
    edges = np.linspace(0, n, buckets + 1).astype(int)
    starts = edges[:-1]
    if np.isnan(y).any():  # argmin/argmax keep a NaN; the comparison below would not
        idx = []
        for a, b in zip(starts, edges[1:]):
            seg = y[a:b]
            idx += [a, a + int(np.argmin(seg)), a + int(np.argmax(seg)), b - 1]
        idx = np.unique(idx)
        return t[idx], y[idx]
    bucket = np.repeat(np.arange(buckets), np.diff(edges))

    def first(where):  # in each bucket, the first sample where `where` holds
        pos = np.flatnonzero(where)
        return pos[np.unique(bucket[pos], return_index=True)[1]]
    lo = first(y == np.minimum.reduceat(y, starts)[bucket])
    hi = first(y == np.maximum.reduceat(y, starts)[bucket])
    idx = np.unique(np.concatenate([starts, lo, hi, edges[1:] - 1]))  # sorted: time order
    return t[idx], y[idx]


def paper_figures(series, title: str = "", stopped: str | None = None, names=None) -> dict:
    """{name: matplotlib Figure} of Figs. 5-12. series: a mapping of the series' columns
    (t in s, the columns of timeseries.csv). stopped: None, or why the run stopped (shown).
    names: only these of FIGURE_NAMES (default: all)."""
    from matplotlib.figure import Figure

    t = series["t"]
    out = {}
    note = f" [INCOMPLETE: {stopped}]" if stopped else ""

    def fig(name, ylabel, lines, caption):
        if names is not None and name not in names:
            return
        f = Figure(figsize=(7.0, 3.6))
        ax = f.add_subplot()
        for y, label, style in lines:
            ax.plot(*envelope(t, y), style, label=label, lw=1.4)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.set_title(f"{caption}{' - ' + title if title else ''}{note}", fontsize=9 if note else 10)
        if len(lines) > 1:
            ax.legend(fontsize=8, loc="best")
        # fixed margins: tight_layout measures the text of every figure and costs as much
        # as drawing it
        f.subplots_adjust(left=0.12, right=0.97, bottom=0.14, top=0.91)
        out[name] = f

    x4c = series["x4"][0] + (series["xbar_c"] - series["xbar_c"][0])
    y4c = series["y4"][0] + (series["ybar_c"] - series["ybar_c"][0])
    fig(FIGURE_NAMES[0], "x4 (ft)", [(series["x4"], "load x4", "-"), (x4c, "command", "--")],
        "Fig. 5: load longitudinal position")
    fig(FIGURE_NAMES[1], "y4 (ft)", [(series["y4"], "load y4", "-"), (y4c, "command", "--")],
        "Fig. 6: load lateral position")
    fig(FIGURE_NAMES[2], "height (ft, up)", [(-series["z4"], "load height", "-"),
                                            (-series["z4_c"], "command", "--")],
        "Fig. 7: load vertical position")
    fig(FIGURE_NAMES[3], "roll (deg)", [(series["phi1"], "phi1", "-"), (series["phi2"], "phi2", "--")],
        "Fig. 8: helicopter roll attitude")
    fig(FIGURE_NAMES[4], "pitch (deg)", [(series["theta1"], "theta1", "-"), (series["theta2"], "theta2", "--")],
        "Fig. 9: helicopter pitch attitude")
    fig(FIGURE_NAMES[5], "yaw (deg)", [(series["psi1"], "psi1", "-"), (series["psi2"], "psi2", "--"),
                                       (series["yc_psi1"], "command", ":")],
        "Fig. 10: helicopter yaw attitude")
    fig(FIGURE_NAMES[6], "tension (lb)", [(series[f"T{i}"], f"T{i}", s) for i, s in
                                          zip((1, 2, 3, 4), ("-", "--", "-.", ":"))],
        "Fig. 11: cable tension forces")
    fig(FIGURE_NAMES[7], "specific force (ft/s^2)",
        [(series["ax4_aero"], "x (inertial)", "-"), (series["ay4_aero"], "y", "--"),
         (series["az4_aero"], "z (down)", ":")],
        "Fig. 12: load aerodynamic specific forces")
    return out


#: the drive train's figure (system.engines: the series has omega_mr_n), beside the paper's
DRIVE_FIGURE = "rotor_speed_power"


def drive_figure(series, events=(), title: str = "", stopped: str | None = None):
    """The rotor speeds and the power of each helicopter (a matplotlib Figure): main-rotor
    speed omega_mr_n (rad/s) above, the rotors' shaft power P_mr_n + P_tr_n and the power
    available P_avail_n (hp) below; each event of summary.json's events (dicts with kind,
    time_s) marked by a dotted line and its kind. series: a mapping of the series' columns."""
    from matplotlib.figure import Figure

    t = series["t"]
    f = Figure(figsize=(7.0, 5.4))
    ax1, ax2 = f.subplots(2, 1, sharex=True)
    for n, style, color in ((1, "-", "C0"), (2, "--", "C1")):
        ax1.plot(*envelope(t, series[f"omega_mr_{n}"]), style, color=color, lw=1.4, label=f"helicopter {n}")
        ax2.plot(*envelope(t, series[f"P_mr_{n}"] + series[f"P_tr_{n}"]), style, color=color, lw=1.4,
                 label=f"rotor power {n}")
        ax2.plot(*envelope(t, series[f"P_avail_{n}"]), style, color=color, lw=0.9, alpha=0.6,
                 label=f"available {n}")
    late = float(t[0]) + 0.6 * (float(t[-1]) - float(t[0]))
    for e in events:
        te = float(e["time_s"])
        for ax in (ax1, ax2):
            ax.axvline(te, color="#b00020", ls=":", lw=1.2)
        ax1.annotate(str(e["kind"]), (te, 1.0), xycoords=("data", "axes fraction"), xytext=(-3 if te > late else 3, -12),
                     textcoords="offset points", fontsize=8, color="#b00020", ha="right" if te > late else "left")
    ax1.set_ylabel("main-rotor speed (rad/s)")
    ax2.set_ylabel("shaft power (hp)")
    ax2.set_xlabel("time (s)")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    note = f" [INCOMPLETE: {stopped}]" if stopped else ""
    ax1.set_title(f"rotor speeds and power{' - ' + title if title else ''}{note}", fontsize=9 if note else 10)
    f.subplots_adjust(left=0.12, right=0.97, bottom=0.09, top=0.94, hspace=0.08)
    return f


def save(figures: dict, folder, fmt: str = "png", dpi: int = 110) -> list[str]:
    """Write each Figure as <folder>/<name>.<fmt>; returns the file names."""
    from ..errors import OutputError
    from .results import os_cause
    names = []
    for name, f in figures.items():
        path = Path(folder) / f"{name}.{fmt}"
        try:
            f.savefig(path, dpi=dpi, format=fmt)
        except OSError as exc:
            path.unlink(missing_ok=True)
            raise OutputError(f"{path}: writing the figure failed ({os_cause(exc)})") from None
        names.append(path.name)
    return names


#: the series' columns the figures read
FIGURE_COLUMNS = ("t", "x4", "y4", "z4", "xbar_c", "ybar_c", "z4_c", "phi1", "phi2", "theta1", "theta2",
                  "psi1", "psi2", "yc_psi1", "T1", "T2", "T3", "T4", "ax4_aero", "ay4_aero", "az4_aero")


def _save_child(conn, series, folder, fmt, dpi, title, stopped, names) -> None:
    """The second figure process: draws and writes `names`, reports ("ok", files) or
    ("error", message) back."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # the parent turns a Ctrl-C into a clean stop
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    try:
        conn.send(("ok", save(paper_figures(series, title, stopped, names), folder, fmt, dpi)))
    except BaseException as exc:  # noqa: BLE001 - reported to the parent, which raises it
        conn.send(("error", str(exc)))


def save_paper_figures(series, folder, fmt: str = "png", dpi: int = 110, title: str = "",
                       stopped: str | None = None, processes: int | None = None) -> list[str]:
    """Draw and write Figs. 5-12 into folder; returns the file names (FIGURE_NAMES' order).

    Drawing (Agg) is what figures cost (about 0.1 s each), so with processes = 2 (the
    default on a machine with 2 or more cores; TWINLIFT_FIGURE_PROCESS=0 turns it off) a
    forked child draws every other figure while this process draws the rest: the files
    are the same, byte for byte. A child that cannot be started leaves all of them here;
    a figure that fails to write raises OutputError."""
    import os
    from ..errors import OutputError
    from .results import _mp_context
    if processes is None:
        processes = 2 if (os.cpu_count() or 1) >= 2 and os.environ.get("TWINLIFT_FIGURE_PROCESS", "1") != "0" else 1
    series = {c: series[c] for c in FIGURE_COLUMNS}
    import matplotlib.figure  # noqa: F401 - imported once, before the fork, for both processes
    import matplotlib.backends.backend_agg  # noqa: F401
    proc = None
    if processes > 1:
        ctx = _mp_context()
        try:
            conn, child = ctx.Pipe(duplex=False)
            proc = ctx.Process(target=_save_child, name="twinlift-figures", daemon=True,
                               args=(child, series, str(folder), fmt, dpi, title, stopped, FIGURE_NAMES[0::2]))
            proc.start()
            child.close()
        except (OSError, ValueError, RuntimeError, ImportError):
            proc = None
    mine = FIGURE_NAMES[1::2] if proc is not None else FIGURE_NAMES
    try:
        done = save(paper_figures(series, title, stopped, mine), folder, fmt, dpi)
    finally:
        if proc is not None:
            try:
                status, info = conn.recv() if conn.poll(600) else ("error", "the figure process did not answer")
            except (EOFError, OSError):
                status, info = "error", "the figure process stopped without a word"
            proc.join(5)
            if proc.is_alive():
                proc.kill()
                proc.join()
            conn.close()
    if proc is not None:
        if status != "ok":
            raise OutputError(info)
        done = done + info
    order = {f"{n}.{fmt}": k for k, n in enumerate(FIGURE_NAMES)}
    return sorted(done, key=order.__getitem__)
