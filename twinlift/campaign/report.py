"""What a campaign says: runs.parquet, the printed table, the figures.

runs.parquet, one row per sample (sorted by sample):
  sample                      the sample id (0 ... n-1)
  <name> ...                  the varied values, under their override names (m4,
                              atmosphere.wind.speed_kt, ...); numbers as float64 (or int64),
                              words as strings, other YAML values as JSON text
  complete                    the mission was flown to its end
  failure_kind                '' when complete; trim (no trim), a RunFailure kind (attitude,
                              airspeed, saturation, rank, non_finite, length_error, slack,
                              ...), worker_died (the sample killed its workers), config or
                              error (an exception: a bug, named in failure_cause)
  failure_cause, failure_time_s   the one-line cause and the time the run stopped (s)
  flown_s                     the time flown (s)
  <metric> ...                every number of the scorecard's metrics (units in the names)
  claim.<name>, check.<name>  the status of each paper claim and project check (holds,
                              fails, not reached, not applicable)
  trim_reused, trim_s, prepare_s, flight_s, wall_time_s   the trim came from the worker's
                              cache; seconds spent (wall_time_s: the whole sample)
  worker, notices             the Dask worker that flew it; the sample's notices

Figures (matplotlib.figure.Figure, no pyplot state): fig_histograms (the key metrics of
the complete samples), fig_vs_<name> (each key metric against each varied name, the
failures marked by kind along the bottom), fig_envelope (grids: where the mission
completes, and the failure kind and time elsewhere).
"""

from __future__ import annotations

import io
import json
import math
import re

import numpy as np

from .journal import FIGURE_PREFIX
from .worker import FIXED_FIRST, FIXED_LAST  # the row's columns (made there)

#: the key metrics of the table and the figures unless the campaign names its own
DEFAULT_METRICS = ("overshoot_ft", "cross_track_peak_ft", "attitude_peak_deg", "control_margin_min_deg",
                   "load_swing_peak_ft", "final_position_error_ft", "power_peak_hp_1", "rms_error_xbar_ft")
COMPLETE_COLOR = "#59a14f"
KIND_COLORS = ("#e15759", "#f28e2b", "#4e79a7", "#b07aa1", "#9c755f", "#edc948", "#76b7b2", "#ff9da7", "#bab0ac")


# ---------------------------------------------------------------- the table of runs

def _column(values: list):
    """A column of varied values in a type Parquet keeps: numbers, booleans, strings or JSON."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return [None if v is None else bool(v) for v in values]
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        if present and all(isinstance(v, int) for v in present) and len(present) == len(values):
            return np.asarray(values, dtype=np.int64)
        return np.asarray([np.nan if v is None else float(v) for v in values], dtype=float)
    if all(isinstance(v, str) for v in present):
        return list(values)
    return [None if v is None else json.dumps(v, sort_keys=True) for v in values]


def runs_frame(rows: list[dict], names: list[str]):
    """The runs table of journal rows.

    Parameters
    ----------
    rows : list of dict
        One row per sample (the journal's).
    names : list of str
        The varied names (their columns follow `sample`).

    Returns
    -------
    pandas.DataFrame
        Sorted by sample; the columns of the module docstring, in that order.
    """
    import pandas as pd
    rows = sorted(rows, key=lambda r: int(r["sample"]))
    keys: dict = {}
    for r in rows:
        for k in r:
            keys.setdefault(k, None)
    claims = [k for k in keys if k.startswith(("claim.", "check."))]
    fixed = {"sample", *names, *FIXED_FIRST, *FIXED_LAST, *claims}
    metrics = [k for k in keys if k not in fixed]
    order = ["sample", *names, *FIXED_FIRST, *metrics, *claims, *FIXED_LAST]
    data = {}
    for k in order:
        col = [r.get(k) for r in rows]
        if k == "sample":
            data[k] = np.asarray(col, dtype=np.int64)
        elif k in names:
            data[k] = _column(col)
        elif k in ("complete", "trim_reused", "all_paper_claims_hold"):
            data[k] = pd.array(col, dtype="boolean")
        elif k in metrics or k.endswith("_s"):
            data[k] = np.asarray([np.nan if v is None else float(v) for v in col], dtype=float)
        else:
            data[k] = pd.array(["" if v is None and k in ("failure_kind", "failure_cause", "notices") else v
                                for v in col], dtype="string")
    return pd.DataFrame(data, columns=order)


def parquet_bytes(df, metadata: dict | None = None) -> bytes:
    """The runs table as Parquet (snappy), metadata under the key 'twinlift'."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    if metadata:
        meta[b"twinlift"] = json.dumps(metadata, default=str).encode()
    table = table.replace_schema_metadata(meta)
    buf = io.BytesIO()
    pq.write_table(table, buf, compression="snappy")
    return buf.getvalue()


def metric_names(df) -> list[str]:
    """The scorecard metrics among the table's columns."""
    start = list(df.columns).index("flown_s") + 1 if "flown_s" in df.columns else 0
    return [c for c in list(df.columns)[start:] if not c.startswith(("claim.", "check.")) and c not in FIXED_LAST]


def key_metrics(df, chosen=None) -> tuple[list[str], list[str]]:
    """(the key metrics present in df, those asked for but not measured)."""
    have = set(metric_names(df))
    want = list(chosen) if chosen else list(DEFAULT_METRICS)
    return [m for m in want if m in have], ([m for m in want if m not in have] if chosen else [])


# ---------------------------------------------------------------- statistics and the table

def statistics(df, metrics: list[str]) -> dict:
    """What the table says, as numbers.

    Parameters
    ----------
    df : pandas.DataFrame
        The runs table.
    metrics : list of str
        The key metrics.

    Returns
    -------
    dict
        samples, complete, stopped, failure_rate, failures_by_kind {kind: count}, metrics
        {name: {n, median, p5, p95, min, max}} over the complete samples, claims {name:
        share holding among the complete samples that reached a verdict}.
    """
    n = len(df)
    done = df[df["complete"].fillna(False).astype(bool)] if n else df
    kinds = df.loc[df["failure_kind"].fillna("") != "", "failure_kind"].value_counts() if n else {}
    out = {"samples": n, "complete": int(len(done)), "stopped": int(n - len(done)),
           "failure_rate": (n - len(done)) / n if n else 0.0,
           "failures_by_kind": {str(k): int(v) for k, v in dict(kinds).items()}, "metrics": {}, "claims": {}}
    for m in metrics:
        x = done[m].to_numpy(dtype=float) if len(done) else np.array([])
        x = x[np.isfinite(x)]
        out["metrics"][m] = ({"n": int(x.size), "median": float(np.median(x)), "p5": float(np.percentile(x, 5)),
                              "p95": float(np.percentile(x, 95)), "min": float(x.min()), "max": float(x.max())}
                             if x.size else {"n": 0})
    for c in [c for c in df.columns if c.startswith("claim.")]:
        s = [v for v in (done[c].dropna() if len(done) else []) if v in ("holds", "fails")]
        if s:  # of the samples with a verdict (not "not reached", not "not applicable")
            out["claims"][c[len("claim."):]] = sum(v == "holds" for v in s) / len(s)
    return out


def _g(v: float) -> str:
    if not math.isfinite(v):
        return "-"
    return f"{v:.4g}" if abs(v) < 1e5 else f"{v:.3e}"


def table_text(stats: dict, title: str, missing=()) -> str:
    """The printed table: counts, key metrics (median, 5th, 95th percentile), failures by kind."""
    n, c = stats["samples"], stats["complete"]
    lines = [f"{title}: {n} samples, {c} complete ({100 * c / n if n else 0:.1f} %), "
             f"{stats['stopped']} stopped ({100 * stats['failure_rate']:.1f} %)"]
    if stats["metrics"]:
        lines.append(f"  {'key metric (over the complete samples)':40s} {'median':>10s} {'5 %':>10s} {'95 %':>10s}")
        for m, s in stats["metrics"].items():
            if s.get("n"):
                lines.append(f"  {m:40s} {_g(s['median']):>10s} {_g(s['p5']):>10s} {_g(s['p95']):>10s}")
            else:
                lines.append(f"  {m:40s} {'-':>10s} {'-':>10s} {'-':>10s}")
    if missing:
        lines.append(f"  not measured by the scorecard: {', '.join(missing)}")
    fk = stats["failures_by_kind"]
    lines.append("  stopped, by kind: " + (", ".join(f"{k} {v} ({100 * v / n:.1f} %)" for k, v in
                                                     sorted(fk.items(), key=lambda kv: -kv[1])) if fk else "none"))
    if stats["claims"]:
        held = ", ".join(f"{k} {100 * v:.0f} %" for k, v in stats["claims"].items())
        lines.append(f"  the paper's claims holding (share of the complete samples that reached a verdict): {held}")
    return "\n".join(lines)


# ---------------------------------------------------------------- figures

def safe_name(name: str) -> str:
    """A varied name as part of a file name."""
    return re.sub(r"[^A-Za-z0-9_]+", "_", name).strip("_") or "value"


def _positions(values: list) -> tuple[np.ndarray, list | None]:
    """x positions of varied values: the numbers themselves, or categories 0, 1, ... (labels)."""
    if all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in values
           if v is not None):
        return np.asarray([np.nan if v is None else float(v) for v in values]), None
    labels = []
    for v in values:
        if str(v) not in labels:
            labels.append(str(v))
    return np.asarray([labels.index(str(v)) for v in values], float), labels


def _kind_colors(df) -> dict:
    kinds = sorted(set(df["failure_kind"].dropna()) - {""})
    return {k: KIND_COLORS[i % len(KIND_COLORS)] for i, k in enumerate(kinds)}


def _grid_of(n: int, ncols: int = 3) -> tuple[int, int]:
    ncols = max(1, min(ncols, n))
    return int(math.ceil(n / ncols)), ncols


def fig_histograms(df, metrics: list[str], title: str):
    """Histograms of the key metrics over the complete samples (5th, 50th, 95th percentile marked)."""
    from matplotlib.figure import Figure
    rows, cols = _grid_of(max(1, len(metrics)))
    f = Figure(figsize=(3.4 * cols, 2.6 * rows + 0.5))
    done = df[df["complete"].fillna(False).astype(bool)]
    for k, m in enumerate(metrics):
        ax = f.add_subplot(rows, cols, k + 1)
        x = done[m].to_numpy(dtype=float)
        x = x[np.isfinite(x)]
        if x.size:
            ax.hist(x, bins=max(5, min(40, int(np.sqrt(x.size) * 2))), color="#4e79a7", alpha=0.85)
            for q, ls in ((5, ":"), (50, "-"), (95, ":")):
                ax.axvline(np.percentile(x, q), color="k", ls=ls, lw=1)
        else:
            ax.text(0.5, 0.5, "no complete sample", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel(m, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    f.suptitle(f"{title}: key metrics of the {len(done)} complete samples of {len(df)} "
               "(lines: median, 5th and 95th percentiles)", fontsize=9)
    f.subplots_adjust(left=0.07, right=0.98, bottom=0.1, top=0.9, hspace=0.55, wspace=0.3)
    return f


def fig_against(df, name: str, metrics: list[str], title: str):
    """Each key metric against one varied name; the stopped samples marked along the bottom."""
    from matplotlib import transforms
    from matplotlib.figure import Figure
    rows, cols = _grid_of(max(1, len(metrics)))
    f = Figure(figsize=(3.4 * cols, 2.6 * rows + 0.6))
    x, labels = _positions(list(df[name]))
    ok = df["complete"].fillna(False).astype(bool).to_numpy()
    colors = _kind_colors(df)
    kinds = df["failure_kind"].fillna("").to_numpy()
    for k, m in enumerate(metrics):
        ax = f.add_subplot(rows, cols, k + 1)
        y = df[m].to_numpy(dtype=float)
        ax.plot(x[ok], y[ok], "o", ms=3, color="#4e79a7", alpha=0.8, label="complete")
        bottom = transforms.blended_transform_factory(ax.transData, ax.transAxes)
        for kind, col in colors.items():
            w = kinds == kind
            if w.any():
                ax.plot(x[w], np.full(w.sum(), 0.03), "x", ms=5, color=col, transform=bottom, label=f"stopped: {kind}")
        ax.set_ylabel(m, fontsize=8)
        ax.set_xlabel(axis_label(name), fontsize=8)
        if labels is not None:
            ax.set_xticks(range(len(labels)), [lab[:12] for lab in labels], fontsize=7, rotation=30)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if k == 0 and (colors or ok.any()):
            ax.legend(fontsize=6, loc="best")
    f.suptitle(f"{title}: key metrics against {name} ({int(ok.sum())} complete of {len(df)}; "
               "x along the bottom: stopped samples)", fontsize=9)
    f.subplots_adjust(left=0.08, right=0.98, bottom=0.12, top=0.9, hspace=0.6, wspace=0.35)
    return f


def fig_envelope(df, axes: list[str], metric: str | None, title: str):
    """The flight envelope of a grid: on the first two grid names, where the mission
    completes (green, with `metric` written in), and elsewhere the failure kind and time.
    A cell with several samples (more grid names, or drawn names) shows the share that
    completes and the most frequent failure."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch, Rectangle
    xname = axes[0]
    yname = axes[1] if len(axes) > 1 else None
    xs, xl = _positions(list(df[xname]))
    ys, yl = _positions(list(df[yname])) if yname else (np.zeros(len(df)), None)
    ux, uy = np.unique(xs[np.isfinite(xs)]), np.unique(ys[np.isfinite(ys)])
    colors = _kind_colors(df)
    # constrained layout: the legend (outside the axes, right) and the labels are fitted
    # inside the figure whatever the grid's size, the axes take what is left
    f = Figure(figsize=(max(5.0, 1.05 * len(ux) + 2.2) + 1.2, max(2.6, 0.75 * len(uy) + 1.8)), layout="constrained")
    ax = f.add_subplot()
    ok = df["complete"].fillna(False).astype(bool).to_numpy()
    kinds = df["failure_kind"].fillna("").to_numpy()
    tstop = df["failure_time_s"].to_numpy(dtype=float)
    vals = df[metric].to_numpy(dtype=float) if metric else None
    for i, xv in enumerate(ux):
        for j, yv in enumerate(uy):
            w = (xs == xv) & (ys == yv)
            if not w.any():
                continue
            n_ok = int(ok[w].sum())
            if n_ok == w.sum():
                color, text = COMPLETE_COLOR, "complete"
                if vals is not None and np.isfinite(vals[w]).any():
                    text = f"{np.nanmedian(vals[w]):.3g}"
            else:
                ks, counts = np.unique(kinds[w & ~ok], return_counts=True)
                kind = str(ks[np.argmax(counts)])
                color = colors.get(kind, "#bab0ac")
                t = np.nanmin(tstop[w & ~ok]) if np.isfinite(tstop[w & ~ok]).any() else float("nan")
                text = kind + (f"\n{t:.1f} s" if math.isfinite(t) else "")
                if w.sum() > 1:
                    text += f"\n{n_ok}/{int(w.sum())} ok"
            ax.add_patch(Rectangle((i - 0.5, j - 0.5), 1, 1, facecolor=color, edgecolor="white", lw=2))
            ax.text(i, j, text, ha="center", va="center", fontsize=7, color="white" if color != "#edc948" else "k")
    ax.set_xlim(-0.5, len(ux) - 0.5)
    ax.set_ylim(-0.5, len(uy) - 0.5)
    ax.set_xticks(range(len(ux)), [xl[int(v)] for v in ux] if xl else [f"{v:g}" for v in ux], fontsize=8)
    ax.set_yticks(range(len(uy)), ([yl[int(v)] for v in uy] if yl else [f"{v:g}" for v in uy]) if yname else [""],
                  fontsize=8)
    ax.set_xlabel(axis_label(xname), fontsize=9)
    if yname:
        ax.set_ylabel(axis_label(yname), fontsize=9)
    handles = [Patch(color=COMPLETE_COLOR, label="complete" + (f" ({metric}, median)" if metric else ""))]
    handles += [Patch(color=c, label=f"stopped: {k} (time)") for k, c in colors.items()]
    f.legend(handles=handles, fontsize=7, loc="outside right upper")
    ax.set_title(f"{title}: flight envelope ({int(ok.sum())} of {len(df)} complete)", fontsize=9)
    return f


def axis_label(name: str) -> str:
    """A varied name with its unit, for an axis: "m4 (slug)", "atmosphere.wind.speed_kt (kt)"."""
    from ..config.overrides import unit
    u = unit(name)
    return f"{name} ({u})" if u else name


def figures(df, names: list[str], grid_names: list[str], metrics: list[str], title: str) -> dict:
    """A campaign's figures.

    Parameters
    ----------
    df : pandas.DataFrame
        The runs table.
    names : list of str
        The names to plot the key metrics against (fig_vs_<name>).
    grid_names : list of str
        The grid's names (fig_envelope on the first two), or [].
    metrics : list of str
        The key metrics.
    title : str
        The campaign's name in the titles.

    Returns
    -------
    dict
        {file stem: matplotlib.figure.Figure}.
    """
    out = {}
    if not len(df):
        return out
    if metrics:
        out[f"{FIGURE_PREFIX}histograms"] = fig_histograms(df, metrics, title)
        for name in names:
            if df[name].nunique(dropna=True) > 1:
                out[f"{FIGURE_PREFIX}vs_{safe_name(name)}"] = fig_against(df, name, metrics, title)
    if grid_names:
        out[f"{FIGURE_PREFIX}envelope"] = fig_envelope(df, grid_names, metrics[0] if metrics else None, title)
    return out


def figure_bytes(fig, dpi: int = 110) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()
