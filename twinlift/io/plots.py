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


def paper_figures(series, title: str = "", stopped: str | None = None) -> dict:
    """{name: matplotlib Figure} of Figs. 5-12. series: a mapping of the series' columns
    (t in s, the columns of timeseries.csv). stopped: None, or why the run stopped (shown)."""
    from matplotlib.figure import Figure

    t = series["t"]
    out = {}
    note = f" [INCOMPLETE: {stopped}]" if stopped else ""

    def fig(name, ylabel, lines, caption):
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
