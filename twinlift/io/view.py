"""See it fly: a replay of a run as one self-contained HTML page, or as a GIF/MP4.

    twinlift-view results/paper_mission                # -> results/paper_mission/view.html
    twinlift-view results/paper_mission --gif fly.gif  # an animation for papers and slides
    run.view("view.html")                              # from Python (twinlift.Run.view)

The page (template twinlift/data/view_template.html) draws each helicopter (fuselage, tail
boom, fin, main-rotor disc tilted by its flapping, tail rotor), the spreader bar, the load
box, the four cables coloured by tension, a ground grid with distance marks and the
commanded path of the load, with a time slider, play/pause, speed, a camera that follows
the load or stays fixed, and one chosen channel plotted below with a cursor. It needs no
network: the WebGL library is inside the page (docs/view.md).

WebGL library: three.js r169, the npm package ``three`` 0.169.0 (``npm pack three@0.169.0``),
its file build/three.module.min.js copied unchanged to twinlift/data/three.module.min.js,
MIT license in twinlift/data/three.LICENSE.txt. The page embeds the module's source in a
non-executed <script type="text/plain"> and imports it through a blob: URL, which works
from file:// and makes no request.

Page coordinates (what the page's data hold): X = x (north, ft), Y = height = -z (ft,
up), Z = y (east, ft); a right-handed frame like the model's (x, y, z down), so nothing is
mirrored. A body's page-local axes are X forward, Y up, Z right. Quaternions are (x, y, z,
w), as three.js takes them. Data layout: :func:`build` and docs/view.md.
"""

from __future__ import annotations

import base64
import json
import math
import re
import subprocess
from importlib import resources
from pathlib import Path

import numpy as np

from . import results
from .. import signals
from ..errors import ConfigError, OutputError

#: frames per second of flight in the page (the series is resampled to these times)
FPS = 30
#: the load: the 8 x 8 x 20 ft container (twinlift/aero/data/load.yaml), body x along the length
LOAD_SIZE_FT = (20.0, 8.0, 8.0)
FORMAT = "twinlift-view/1"
THREE_VERSION = "0.169.0"
THREE_FILE = "three.module.min.js"
TEMPLATE = "view_template.html"
#: the colour scale of cable tension (matplotlib's "turbo", from 0.08 to 0.95 of it)
TENSION_CMAP = ("turbo", 0.08, 0.95, 15)

DEG = math.pi / 180.0
KT = 1852.0 / (0.3048 * 3600.0)  # ft/s per knot

#: model axes (x, y, z down) -> page axes (x, height, y): a proper rotation
M_PAGE = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


# ---------------------------------------------------------------- geometry
def to_page(v) -> np.ndarray:
    """Model vectors (..., 3: x, y, z down) in page axes (..., 3: x, height, y)."""
    v = np.asarray(v, float)
    return np.stack([v[..., 0], -v[..., 2], v[..., 1]], axis=-1)


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def euler_matrix(phi, theta, psi, sequence: str = "zyx") -> np.ndarray:
    """Body -> inertial direction cosines (..., 3, 3) of body-fixed rotations (rad): "zyx"
    (helicopters, load: psi, then theta, then phi) or "zxy" (the bar: psi, phi, theta)."""
    phi, theta, psi = (np.asarray(a, float) for a in (phi, theta, psi))
    if sequence == "zyx":
        return _rz(psi) @ _ry(theta) @ _rx(phi)
    if sequence == "zxy":
        return _rz(psi) @ _rx(phi) @ _ry(theta)
    raise ValueError(f"unknown Euler sequence {sequence!r}")


def page_rotation(R) -> np.ndarray:
    """A model rotation (body -> inertial) as the rotation of the body's page-local axes."""
    return M_PAGE @ R @ M_PAGE.T


def quaternion(R) -> np.ndarray:
    """Unit quaternions (..., 4: x, y, z, w) of rotation matrices (..., 3, 3)."""
    R = np.asarray(R, float)
    m = R.reshape(-1, 3, 3)
    q = np.empty((m.shape[0], 4))
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    # the largest of w, x, y, z first, for accuracy (Shepperd)
    cand = np.stack([tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], -1)
    k = np.argmax(cand, axis=-1)
    for case in range(4):
        i = np.nonzero(k == case)[0]
        if i.size == 0:
            continue
        a = m[i]
        if case == 0:
            s = 2.0 * np.sqrt(1.0 + tr[i])
            q[i] = np.stack([(a[:, 2, 1] - a[:, 1, 2]) / s, (a[:, 0, 2] - a[:, 2, 0]) / s,
                             (a[:, 1, 0] - a[:, 0, 1]) / s, 0.25 * s], -1)
        elif case == 1:
            s = 2.0 * np.sqrt(1.0 + a[:, 0, 0] - a[:, 1, 1] - a[:, 2, 2])
            q[i] = np.stack([0.25 * s, (a[:, 0, 1] + a[:, 1, 0]) / s, (a[:, 0, 2] + a[:, 2, 0]) / s,
                             (a[:, 2, 1] - a[:, 1, 2]) / s], -1)
        elif case == 2:
            s = 2.0 * np.sqrt(1.0 + a[:, 1, 1] - a[:, 0, 0] - a[:, 2, 2])
            q[i] = np.stack([(a[:, 0, 1] + a[:, 1, 0]) / s, 0.25 * s, (a[:, 1, 2] + a[:, 2, 1]) / s,
                             (a[:, 0, 2] - a[:, 2, 0]) / s], -1)
        else:
            s = 2.0 * np.sqrt(1.0 + a[:, 2, 2] - a[:, 0, 0] - a[:, 1, 1])
            q[i] = np.stack([(a[:, 0, 2] + a[:, 2, 0]) / s, (a[:, 1, 2] + a[:, 2, 1]) / s, 0.25 * s,
                             (a[:, 1, 0] - a[:, 0, 1]) / s], -1)
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    q[q[:, 3] < 0] *= -1.0  # one sign convention: w >= 0
    return q.reshape(R.shape[:-2] + (4,))


def rotate(q, v) -> np.ndarray:
    """Vectors v (..., 3) rotated by unit quaternions q (..., 4: x, y, z, w)."""
    q = np.asarray(q, float)
    v = np.asarray(v, float)
    u, w = q[..., :3], q[..., 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def rotor_rotation(a1_deg, b1_deg, shaft_tilt_deg: float) -> np.ndarray:
    """The main-rotor tip-path plane relative to the helicopter, in its page-local axes
    (X forward, Y up, Z right): the shaft tilted shaft_tilt_deg forward, then the plane
    tilted by a1 (longitudinal, + aft) and b1 (lateral, + right) in shaft axes. The disc's
    normal (local Y of the result) is (-sin t cos b1, cos t cos b1, sin b1), t = a1 - tilt."""
    a1 = np.asarray(a1_deg, float) * DEG
    b1 = np.asarray(b1_deg, float) * DEG
    return _rz(a1 - shaft_tilt_deg * DEG) @ _rx(b1)


def station_to_local(sta_in, bl_in, wl_in, cg) -> list:
    """Airframe station/butt/water line (in) -> page-local coordinates from the c.g. (ft)."""
    x = (cg[0] - sta_in) / 12.0   # STA + aft
    y = (bl_in - cg[1]) / 12.0    # BL + right
    up = (wl_in - cg[2]) / 12.0   # WL + up
    return [x, up, y]


# ---------------------------------------------------------------- inputs
def hook_offsets(P) -> dict:
    """The attachment points in the page-local axes of their bodies: {point: (body index
    0-3, offset ft)}: hooks 1, 2 h_i below the helicopters' c.g., bar ends 3, 4 at +-L/2 on
    the bar's axis (body y), point 5 l above the load's c.g. (modeling/bodies.py)."""
    return {"1": (0, [0.0, -P["h1"], 0.0]), "2": (1, [0.0, -P["h2"], 0.0]),
            "3": (2, [0.0, 0.0, P["L"] / 2]), "4": (2, [0.0, 0.0, -P["L"] / 2]), "5": (3, [0.0, P["l"], 0.0])}


def frame_geometry(c, P) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Page geometry of states: c = {x1, y1, z1, phi1, ..., psi4: arrays (n,)} in the
    series' units (ft, z down; deg). Returns (pos (n, 4, 3) c.g. of bodies 1-4, Rp (n, 4, 3,
    3) their page rotations, points (n, 5, 3) the attachment points 1-5)."""
    pos = np.stack([to_page(np.column_stack([c[f"x{b}"], c[f"y{b}"], c[f"z{b}"]])) for b in (1, 2, 3, 4)], 1)
    Rp = np.stack([page_rotation(euler_matrix(np.asarray(c[f"phi{b}"]) * DEG, np.asarray(c[f"theta{b}"]) * DEG,
                                              np.asarray(c[f"psi{b}"]) * DEG, "zxy" if b == 3 else "zyx"))
                   for b in (1, 2, 3, 4)], 1)
    points = np.stack([pos[:, b] + Rp[:, b] @ np.array(v) for b, v in hook_offsets(P).values()], 1)
    return pos, Rp, points


def _parameters(summary: dict, cfg=None):
    """(multibody parameters, UH-60 parameters, mission config or None) of a run."""
    from .. import config
    from ..model import params
    from ..aero import uh60
    if cfg is None:
        prov = summary.get("provenance") or {}
        doc = prov.get("mission")
        errors = []
        if isinstance(doc, dict):
            try:
                cfg = config.parse(doc, "summary.json provenance.mission")
            except ConfigError as exc:
                errors.append(str(exc))
        if cfg is None and prov.get("mission_file") and Path(str(prov["mission_file"])).is_file():
            try:
                cfg = config.load(prov["mission_file"])
            except ConfigError as exc:
                errors.append(str(exc))
        if cfg is None:
            why = "; ".join(errors) if errors else "it names no mission (provenance.mission)"
            raise ConfigError(f"summary.json: cannot tell the run's parameters ({why})")
    P = config.merged_parameters(cfg) if cfg is not None else params.defaults()
    H = uh60.load_params(dict(cfg.system.aero.uh60) if cfg is not None else None)
    return P, H, cfg


def _finite_columns(df, names) -> tuple[np.ndarray, int]:
    """The columns as an array (rows x names), non-finite values replaced by the last finite
    value before them (or the first after); returns (array, how many were replaced)."""
    A = np.column_stack([np.asarray(df[n], float) if n in df.columns else np.zeros(len(df)) for n in names])
    bad = ~np.isfinite(A)
    nbad = int(bad.sum())
    if nbad:
        for j in np.nonzero(bad.any(axis=0))[0]:
            col = A[:, j]
            ok = np.isfinite(col)
            if not ok.any():
                col[:] = 0.0
                continue
            idx = np.where(ok, np.arange(col.size), 0)
            np.maximum.accumulate(idx, out=idx)
            first = np.argmax(ok)
            idx[:first] = first
            A[:, j] = col[idx]
    return A, nbad


#: the most frames a page holds (issue 27: a 3,000-s run made a 47.8-MB page, a 12,500-s
#: one 197 MB). Engineering choice: a frame is about 530 bytes of base64 data, so 15,000
#: frames are about 8 MB beside three.js's 0.7 MB: under 10 MB for any run; at 30 frames
#: per second that is 500 s of flight (the paper's 112-s mission keeps every frame).
MAX_FRAMES = 15_000
#: the frame rates a long run's page steps down through (frames per second of flight)
FPS_STEPS = (30, 15, 10, 6, 5, 3, 2, 1, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001)


def page_fps(t0: float, t1: float, fps: float = FPS) -> float:
    """The page's frame rate: fps, or for a long run the highest of FPS_STEPS (below fps)
    that keeps the frames within MAX_FRAMES; the full series stays in the results folder."""
    span = max(0.0, float(t1) - float(t0))
    if span * fps + 2 <= MAX_FRAMES:
        return fps
    for f in FPS_STEPS:
        if f <= fps and span * f + 2 <= MAX_FRAMES:
            return f
    return (MAX_FRAMES - 2) / span


def frame_times(t0: float, t1: float, fps: int = FPS) -> np.ndarray:
    """Times of the page's frames: t0 + k / fps up to t1, and t1 itself."""
    n = int(math.floor((t1 - t0) * fps + 1e-9))
    t = t0 + np.arange(n + 1) / fps
    if t1 - t[-1] > 1e-6:
        t = np.append(t, t1)
    return t


def _resample(t_src, A, t_new) -> np.ndarray:
    """Linear interpolation of the rows of A (len(t_src) x k) at t_new."""
    if len(t_src) == 1:
        return np.repeat(A[:1], len(t_new), axis=0)
    j = np.clip(np.searchsorted(t_src, t_new, side="right") - 1, 0, len(t_src) - 2)
    span = t_src[j + 1] - t_src[j]
    w = np.clip((t_new - t_src[j]) / np.where(span > 0, span, 1.0), 0.0, 1.0)[:, None]
    return (1.0 - w) * A[j] + w * A[j + 1]


#: the channels the page offers in its plot: (key, label, unit, columns, function)
def _channel_specs():
    ctl = {"theta0": "collective theta0", "A1s": "lateral cyclic A1s", "B1s": "longitudinal cyclic B1s",
           "theta0TR": "tail-rotor collective theta0TR"}
    specs = [
        ("height", "load height", "ft", ["z4"], lambda c: -c["z4"]),
        ("height_err", "load height - command", "ft", ["z4", "yc_z4"], lambda c: -(c["z4"] - c["yc_z4"])),
        ("x4", "load x (north)", "ft", ["x4"], lambda c: c["x4"]),
        ("y4", "load y (east)", "ft", ["y4"], lambda c: c["y4"]),
        ("xbar_err", "xbar - command", "ft", ["x1", "x2", "yc_xbar"],
         lambda c: (c["x1"] + c["x2"]) / 2 - c["yc_xbar"]),
        ("speed4", "load ground speed", "kt", ["xd4", "yd4"], lambda c: np.hypot(c["xd4"], c["yd4"]) / KT),
        ("dT12", "T1 - T2", "lb", ["T1", "T2"], lambda c: c["T1"] - c["T2"]),
        ("dT34", "T3 - T4", "lb", ["T3", "T4"], lambda c: c["T3"] - c["T4"]),
        ("sT12", "T1 + T2", "lb", ["T1", "T2"], lambda c: c["T1"] + c["T2"]),
        ("sT34", "T3 + T4", "lb", ["T3", "T4"], lambda c: c["T3"] + c["T4"]),
    ]
    for i in (1, 2, 3, 4):
        specs.append((f"T{i}", f"tension T{i}", "lb", [f"T{i}"], lambda c, i=i: c[f"T{i}"]))
    for h in (1, 2):
        for n, words in ctl.items():
            specs.append((f"{n}_{h}", f"{words}, helicopter {h}", "deg", [f"{n}_{h}"],
                          lambda c, k=f"{n}_{h}": c[k]))
    for h in (1, 2):
        for a, words in (("phi", "roll"), ("theta", "pitch"), ("psi", "heading")):
            specs.append((f"{a}{h}", f"{words} {a}{h}, helicopter {h}", "deg", [f"{a}{h}"],
                          lambda c, k=f"{a}{h}": c[k]))
    for h in (1, 2):
        specs.append((f"a1_{h}", f"flapping a1 (+ aft), helicopter {h}", "deg", [f"a1_{h}"],
                      lambda c, k=f"a1_{h}": c[k]))
        specs.append((f"b1_{h}", f"flapping b1 (+ right), helicopter {h}", "deg", [f"b1_{h}"],
                      lambda c, k=f"b1_{h}": c[k]))
    specs += [
        ("psi3", "bar heading psi3", "deg", ["psi3"], lambda c: c["psi3"]),
        ("phi4", "load roll phi4", "deg", ["phi4"], lambda c: c["phi4"]),
        ("theta4", "load pitch theta4", "deg", ["theta4"], lambda c: c["theta4"]),
        ("psi4", "load heading psi4", "deg", ["psi4"], lambda c: c["psi4"]),
        ("contact_N", "ground's force on the load (system.ground)", "lb", ["contact_N"], lambda c: c["contact_N"]),
        ("load_bottom", "load's bottom above the ground", "ft", ["load_bottom_ft"], lambda c: c["load_bottom_ft"]),
        ("dz", "dz = z1 - z2", "ft", ["z1", "z2"], lambda c: c["z1"] - c["z2"]),
    ]
    for h in (1, 2):
        specs.append((f"P_mr_{h}", f"main-rotor power, helicopter {h}", "hp", [f"P_mr_{h}"],
                      lambda c, k=f"P_mr_{h}": c[k]))
    return specs


def _nice_range(lo: float, hi: float, step: float) -> tuple[float, float]:
    lo2, hi2 = math.floor(lo / step) * step, math.ceil(hi / step) * step
    if hi2 - lo2 < step:
        hi2 = lo2 + step
    return float(lo2), float(hi2)


#: the tension palette's ends (RGB) when matplotlib cannot be imported (a broken install, e.g.
#: Pillow missing): a plain blue-to-red ramp, said in a notice
FALLBACK_TENSION_RAMP = ((0.19, 0.33, 0.85), (0.85, 0.16, 0.11))


def _tension_colors() -> list:
    """The page's tension palette: TENSION_CMAP from matplotlib, or, when matplotlib cannot
    be imported, a linear ramp between FALLBACK_TENSION_RAMP's ends (the page still works)."""
    name, a, b, n = TENSION_CMAP
    try:
        from matplotlib import colormaps
    except ImportError as exc:
        from .. import notices
        notices.notice(f"twinlift: matplotlib cannot be imported ({type(exc).__name__}: {str(exc)[:80]}); the replay "
                       "colours the tensions with a plain blue-to-red ramp instead of its colormap")
        lo, hi = FALLBACK_TENSION_RAMP
        return [[round(lo[i] + (hi[i] - lo[i]) * k / (n - 1), 4) for i in range(3)] for k in range(n)]
    cmap = colormaps[name]
    return [[round(float(c), 4) for c in cmap(a + (b - a) * k / (n - 1))[:3]] for k in range(n)]


def _commanded_path(series_t, cmd_flown, segments, t_end_planned, fps) -> np.ndarray:
    """The commanded load path (page coordinates) at frame spacing: the series' commands
    over the flown part and, when the run stopped early, the mission's segments beyond it
    (the unflown commands: offset and steady velocity of the flown ones carried on).
    segments: the mission's command segments (control.commands.Segment), or None when
    they are not known."""
    if segments is None or t_end_planned <= series_t[-1] + 1e-6:
        return cmd_flown
    try:
        from ..control import commands
        t_more = frame_times(series_t[-1], t_end_planned, fps)[1:]
        if t_more.size == 0:
            return cmd_flown
        disp = {ch: commands.channel_commands(t_more, segments, ch)[0] for ch in ("xbar", "ybar", "height")}
        disp_last = {ch: float(commands.channel_commands(np.array([series_t[-1]]), segments, ch)[0][0])
                     for ch in ("xbar", "ybar", "height")}
        last = cmd_flown[-1]
        more = np.column_stack([last[0] + disp["xbar"] - disp_last["xbar"],
                                last[1] + disp["height"] - disp_last["height"],
                                last[2] + disp["ybar"] - disp_last["ybar"]])
        return np.vstack([cmd_flown, more])
    except Exception:  # an unflown path is a nicety: the flown commands are what the run had
        return cmd_flown


def _plan_segments(cfg) -> list | None:
    """The command segments of a mission file's flight plan (None if they cannot be made:
    the unflown path is a nicety)."""
    try:
        from ..control import routes
        return routes.plan_segments(cfg.mission)
    except Exception:  # noqa: BLE001
        return None


def build(series, summary: dict, cfg=None, title: str | None = None, fps: int = FPS, segments=None) -> dict:
    """The page's data of a run (a JSON-ready dict; arrays as base64 float32).

    series: the run's DataFrame (results.columns(), edge units: deg, ft with z down, lb);
    summary: its summary.json; cfg: the MissionFile (else read from summary["provenance"]);
    segments: the mission's command segments (a run's Setup.segments; else those of cfg's
    flight plan, control.routes.plan_segments), for the commanded path beyond a stopped
    run's end.

    Layout (docs/view.md): "format", "title", "complete", "stopped" (summary's cause, kind,
    time_s, or None), "fps", "frames", "t_start", "t_end", "end_time_s" (planned),
    "geometry" (helicopter, bar, load dimensions in page-local axes), "ground" (height and
    grid extent), "tension" (colour scale: range in lb and colours), "channels" (key, label,
    unit of each plot channel), "arrays" ({name: {"shape", "b64"}}, float32 little-endian):
    t (n); pos (n, 4, 3) the c.g. of bodies 1-4; quat (n, 4, 4) their attitudes; rotor
    (n, 2, 4) each main-rotor disc relative to its helicopter; points (n, 5, 3) the
    attachment points 1-5 (hooks 1, 2, bar ends 3, 4, the load's point 5: the cable ends);
    tension (n, 4) lb; cmd (m, 3) the commanded load path (m >= n: the unflown rest of a
    stopped run too); ch_<key> (n) each plot channel.
    """
    if series is None or len(series) == 0:
        raise ConfigError("the run has no rows to show")
    P, H, cfg = _parameters(summary, cfg)
    t_src = np.asarray(series["t"], float)
    if not np.all(np.isfinite(t_src)) or np.any(np.diff(t_src) <= 0):
        raise ConfigError("the series' times are not increasing")
    names = list(signals.X1) + ["xd4", "yd4", "T1", "T2", "T3", "T4"] + list(signals.FLAPPING) + \
        ["yc_xbar", "yc_ybar", "yc_z4", "yc_x4_minus_xbar", "yc_y4_minus_ybar"]
    spec = _channel_specs()
    for _, _, _, cols, _ in spec:
        names += [c for c in cols if c not in names]
    A, replaced = _finite_columns(series, names)
    ang = [k for k, n in enumerate(names) if n.rstrip("0123456789") in ("phi", "theta", "psi")]
    A[:, ang] = np.rad2deg(np.unwrap(np.deg2rad(A[:, ang]), axis=0))
    planned = float(cfg.mission.end_time_s) if cfg is not None else float(t_src[-1])
    fps = page_fps(float(t_src[0]), max(float(t_src[-1]), planned), fps)   # the unflown rest's path too
    t = frame_times(float(t_src[0]), float(t_src[-1]), fps)
    F = _resample(t_src, A, t)
    c = {n: F[:, k] for k, n in enumerate(names)}
    n = t.size

    pos, Rp, points = frame_geometry(c, P)
    quat = quaternion(Rp)
    local = hook_offsets(P)
    tilt = float(H["mr_shaft_tilt_deg"])
    rotor = np.stack([quaternion(rotor_rotation(c[f"a1_{h}"], c[f"b1_{h}"], tilt)) for h in (1, 2)], 1)
    tension = np.column_stack([c[f"T{i}"] for i in (1, 2, 3, 4)])
    cmd_flown = np.column_stack([c["yc_xbar"] + c["yc_x4_minus_xbar"], -c["yc_z4"],
                                 c["yc_ybar"] + c["yc_y4_minus_ybar"]])
    end_planned = float(cfg.mission.end_time_s) if cfg is not None else float(t[-1])
    if segments is None and cfg is not None:
        segments = _plan_segments(cfg)
    cmd = _commanded_path(t, cmd_flown, segments, end_planned, fps)

    # ground, grid, tension scale
    allpts = np.vstack([pos.reshape(-1, 3), cmd])
    ground_y = min(0.0, float(np.min(pos[:, 3, 1]))) - LOAD_SIZE_FT[2] / 2
    if cfg is not None and cfg.system.ground is not None:  # the mission's ground (system.ground)
        ground_y = float(cfg.system.ground.height_ft)
    margin = 150.0
    gx = _nice_range(allpts[:, 0].min() - margin, allpts[:, 0].max() + margin, 50.0)
    gz = _nice_range(allpts[:, 2].min() - margin, allpts[:, 2].max() + margin, 50.0)
    tlo, thi = _nice_range(max(0.0, float(tension.min())), float(tension.max()), 500.0)

    # geometry of the helicopter (UH-60A stations, twinlift/aero/data/uh60.yaml)
    cg = (H["cg_sta_in"], H["cg_bl_in"], H["cg_wl_in"])
    cant = float(H["tr_cant_deg"])
    tr_R = _rx(np.array((90.0 - cant) * DEG))    # disc axis (local Y) -> right and up by the cant
    geometry = {
        "heli": {"mr_radius": float(H["mr_radius"]), "mr_blades": int(H["mr_blades"]),
                 "mr_chord": float(H["mr_chord"]), "shaft_tilt_deg": tilt,
                 "mr_hub": station_to_local(H["mr_hub_sta_in"], H["mr_hub_bl_in"], H["mr_hub_wl_in"], cg),
                 "tr_radius": float(H["tr_radius"]), "tr_cant_deg": cant,
                 "tr_hub": station_to_local(H["tr_hub_sta_in"], H["tr_hub_bl_in"], H["tr_hub_wl_in"], cg),
                 "tr_quat": quaternion(tr_R).tolist(),
                 "hooks": [local["1"][1], local["2"][1]]},
        "bar": {"length": float(P["L"])},
        "load": {"size": [LOAD_SIZE_FT[0], LOAD_SIZE_FT[2], LOAD_SIZE_FT[1]], "point5": local["5"][1],
                 "cable_lengths": [float(P[f"l{i}"]) for i in (1, 2, 3, 4)]},
    }

    arrays = {"t": t, "pos": pos, "quat": quat, "rotor": rotor, "points": points, "tension": tension,
              "cmd": cmd}
    phase_names = None
    if "phase" in series.columns:  # the ground phase at each frame (the step at or before it)
        from . import results
        k = np.clip(np.searchsorted(t_src, t, side="right") - 1, 0, t_src.size - 1)
        arrays["phase"] = np.nan_to_num(np.asarray(series["phase"], float)[k])
        phase_names = list(results.PHASES)
    channels = []
    for key, label, unit, cols, fn in spec:
        if not all(col in series.columns for col in cols):
            continue
        arrays[f"ch_{key}"] = np.asarray(fn(c), float)
        channels.append({"key": key, "label": label, "unit": unit})

    stopped = summary.get("stopped") or None
    if stopped and not isinstance(stopped, dict):
        raise ConfigError(f"summary.json: stopped: expected an object (cause, kind, time_s) or null, "
                          f"got {type(stopped).__name__}")
    if stopped:
        stopped = {k: stopped.get(k) for k in ("cause", "kind", "time_s", "last_good_time_s")}
    events = _events(summary)
    prov = summary.get("provenance") or {}
    src = prov.get("mission_file") or (summary.get("mission") or {}).get("source") or ""
    if title is None:
        title = Path(str(src)).stem if src else "twinlift run"
    mission = summary.get("mission") or {}
    data = {
        "format": FORMAT,
        "title": str(title),
        "mission_file": str(src),
        "run_time": prov.get("time"),
        "twinlift": prov.get("twinlift"),
        "complete": bool(summary.get("complete", True)),
        "stopped": stopped,
        "events": events,
        "steps": summary.get("steps", len(series)),
        "flown_s": summary.get("flown_s"),
        "end_time_s": end_planned,
        "cables": mission.get("cables"),
        "fps": fps,
        "frames": int(n),
        "t_start": float(t[0]),
        "t_end": float(t[-1]),
        "non_finite_replaced": replaced,
        "axes": "page: X = x (north, ft), Y = height = -z (ft, up), Z = y (east, ft); "
                "body page-local: X forward, Y up, Z right; quaternions (x, y, z, w)",
        "geometry": geometry,
        "ground": {"y": ground_y, "x": list(gx), "z": list(gz), "minor_ft": 50.0, "major_ft": 250.0},
        "tension": {"range_lb": [tlo, thi], "colors": _tension_colors(), "slack_lb": 1.0},
        "channels": channels,
        "default_channel": "height",
        "phases": phase_names,
        "arrays": {k: encode(v) for k, v in arrays.items()},
    }
    return data


def _events(summary: dict) -> list:
    """The page's events of summary.json's ``events`` (a list of {kind, time_s, ...}, by time:
    twinlift.flight.events): kind, time_s and a label in words ("engine_failure, helicopter 1
    engine 1"); a summary without the key (older runs) has none."""
    raw = summary.get("events") or []
    if not isinstance(raw, list) or not all(isinstance(e, dict) and isinstance(e.get("kind"), str) and
                                            isinstance(e.get("time_s"), (int, float)) for e in raw):
        raise ConfigError("summary.json: events: expected a list of objects with kind (text) and time_s (s)")
    out = []
    for e in raw:
        what = [f"{k} {e[k]}" for k in ("helicopter", "engine") if k in e]
        if e.get("cables"):
            what.append(f"cable{'s' if len(e['cables']) > 1 else ''} {' and '.join(map(str, e['cables']))}")
        out.append({"kind": e["kind"], "time_s": float(e["time_s"]),
                    "label": e["kind"] + (f", {' '.join(what)}" if what else "")})
    return out


def from_folder(folder) -> dict:
    """The page's data of a results folder (timeseries.parquet or .csv, summary.json)."""
    folder = Path(folder)
    if not folder.exists():
        raise ConfigError(f"{folder}: no such folder")
    if not folder.is_dir():
        raise ConfigError(f"{folder}: not a folder (expected a results folder of twinlift-sim)")
    summ_path = folder / "summary.json"
    if not summ_path.is_file():
        raise ConfigError(f"{folder}: no summary.json (not a results folder of twinlift-sim, "
                          "or its run did not finish writing)")
    try:
        summary = json.loads(summ_path.read_text())
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{summ_path}: cannot read it ({results.os_cause(exc)})") from None
    if not isinstance(summary, dict):
        raise ConfigError(f"{summ_path}: expected a JSON object")
    try:
        series = results.read_series(folder)
    except FileNotFoundError:
        raise ConfigError(f"{folder}: no timeseries.parquet or timeseries.csv") from None
    except Exception as exc:  # a damaged file: pyarrow, pandas parser errors
        raise ConfigError(f"{folder}: cannot read the series ({type(exc).__name__}: "
                          f"{' '.join(str(exc).split())[:200]})") from None
    missing = [n for n in ("t", *signals.X1, "T1", "T2", "T3", "T4") if n not in series.columns]
    if missing:
        raise ConfigError(f"{folder}: the series lacks the columns {', '.join(missing[:6])}"
                          f"{' ...' if len(missing) > 6 else ''}")
    stopped = summary.get("stopped")
    if stopped is not None and not isinstance(stopped, dict):
        raise ConfigError(f"{summ_path}: stopped: expected an object (cause, kind, time_s) or null, "
                          f"got {type(stopped).__name__}")
    name = folder / ("timeseries.parquet" if (folder / "timeseries.parquet").is_file() else "timeseries.csv")
    check_series(series, summary, str(name))
    return build(series, summary)


def check_series(series, summary: dict, source: str) -> None:
    """ConfigError (one line naming source) for a series the page would show wrongly
    (issue 27 item 14): a column of text, a column without one finite value (it would be
    drawn as 0), or a series that ends before the time summary.json says the run flew to
    (a file cut short: the page would show part of the run as all of it)."""
    import pandas as pd
    from ..config.yamlio import show
    flown = summary.get("flown_s")
    dt = (summary.get("mission") or {}).get("time_step_s")
    if isinstance(flown, (int, float)) and len(series):
        t = pd.to_numeric(series["t"], errors="coerce").to_numpy(float)
        t_end = float(t[np.isfinite(t)][-1]) if np.isfinite(t).any() else float("nan")
        # a run that stops writes up to the step before the stop: 1.5 steps of slack
        slack = 1.5 * dt if isinstance(dt, (int, float)) and dt > 0 else 1e-9 * max(1.0, abs(flown))
        if not t_end >= flown - slack:
            raise ConfigError(f"{source}: the series ends at t = {t_end:g} s ({len(series)} rows) but summary.json "
                              f"says the run flew to {flown:g} s: the file is cut short (not shown: a page of "
                              "part of the run would look like all of it)")
    for col in series.columns:
        v = series[col]
        if not (pd.api.types.is_numeric_dtype(v) or pd.api.types.is_bool_dtype(v)):
            bad = pd.to_numeric(v, errors="coerce").isna() & v.notna()
            row = int(np.argmax(bad.to_numpy())) if bad.any() else 0
            raise ConfigError(f"{source}: column {col}: expected numbers, got text "
                              f"({show(v.iloc[row])} in row {row + 1})")
        if len(v) and not np.isfinite(np.asarray(v, float)).any():
            raise ConfigError(f"{source}: column {col}: no finite value in its {len(v)} rows (all empty or NaN); "
                              "the series is damaged")


# ---------------------------------------------------------------- arrays
def encode(a) -> dict:
    """{"shape", "b64"}: an array as base64 of little-endian float32."""
    a = np.ascontiguousarray(np.asarray(a, dtype="<f4"))
    return {"shape": list(a.shape), "b64": base64.b64encode(a.tobytes()).decode("ascii")}


def decode(entry: dict) -> np.ndarray:
    """The array of an encode() entry."""
    raw = base64.b64decode(entry["b64"])
    return np.frombuffer(raw, dtype="<f4").astype(float).reshape(entry["shape"])


# ---------------------------------------------------------------- the page
def _resource_text(name: str) -> str:
    return resources.files("twinlift").joinpath("data", name).read_text(encoding="utf-8")


def page_html(data: dict) -> str:
    """The self-contained page: the template with three.js and the data inside."""
    three = _resource_text(THREE_FILE)
    if re.search(r"</script", three, re.I) or "<!--" in three:
        raise RuntimeError(f"{THREE_FILE} cannot be embedded in a <script> element as it is")
    text = json.dumps(results.finite(data), separators=(",", ":"), allow_nan=False)
    text = text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    html = _resource_text(TEMPLATE)
    title = (data.get("title") or "twinlift").replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    for token, value in (("@@TITLE@@", title), ("@@THREE_VERSION@@", THREE_VERSION),
                         ("@@THREE_SOURCE@@", three), ("@@TWINLIFT_DATA@@", text)):
        if token not in html:
            raise RuntimeError(f"{TEMPLATE}: no {token}")
        html = html.replace(token, value)
    return html


#: the names a replay page may have (a page is HTML: never a run's CSV, JSON or figure)
PAGE_SUFFIXES = (".html", ".htm")


def is_page_file(path) -> bool:
    """Whether path is a replay page twinlift wrote (its data element is in it)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            return 'id="twinlift-data"' in fh.read(1 << 22)
    except OSError:
        return False


def write_page(data: dict, out, what: str = "--out") -> Path:
    """Write the replay page to out without losing anyone's file (issue 27).

    The name must end in .html or .htm. Into a twinlift results folder the page is added as
    one of its recorded files, under the folder's lock (io/outdir.OutputFolder: staged,
    then moved in; a file of the run, or a user's file, is never replaced). Elsewhere it
    replaces nothing but an earlier replay page. OutputError (exit 5) otherwise, with
    nothing changed."""
    from . import outdir
    out = Path(out)
    if out.suffix.lower() not in PAGE_SUFFIXES:
        raise OutputError(f"{what} {out}: expected a page name ending in .html (a replay page is HTML; "
                          "it never takes the name of a run's file)")
    if outdir.is_results_folder(out.parent):
        with outdir.OutputFolder(out.parent, overwrite=True, given_as=what) as folder:
            write_html(data, folder.path(out.name))
            folder.commit([out.name], keep_others=True)
        return out
    if out.exists() and not out.is_dir() and not is_page_file(out):
        raise OutputError(f"{what} {out}: exists and is not a replay page twinlift wrote; move it away "
                          "or choose another name")
    return write_html(data, out)


def write_html(data: dict, path) -> Path:
    """Write the page to path (through a temporary file beside it); OutputError if it cannot."""
    path = Path(path)
    text = page_html(data)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        if path.is_dir():
            raise IsADirectoryError(21, "a folder has that name")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
    except OSError as exc:
        try:
            tmp.unlink(missing_ok=True)
        except OSError:
            pass
        raise OutputError(f"{path}: cannot write it ({results.os_cause(exc)})") from None
    return path


def read_page(source) -> dict:
    """The data embedded in a page (a path or the HTML text), arrays decoded to numpy."""
    text = str(source)
    if not text.lstrip().startswith("<"):
        text = Path(source).read_text(encoding="utf-8")
    m = re.search(r'<script type="application/json" id="twinlift-data">(.*?)</script>', text, re.S)
    if m is None:
        raise ValueError("no twinlift data in this page")
    data = json.loads(m.group(1))
    data["arrays"] = {k: decode(v) for k, v in data["arrays"].items()}
    return data


# ---------------------------------------------------------------- GIF / MP4
ENCODERS = {"gif": ("pillow", "Pillow", "pip install pillow"),
            "mp4": ("ffmpeg", "ffmpeg", "apt-get install ffmpeg, or conda install ffmpeg")}


def check_encoder(kind: str) -> None:
    """ConfigError (one line, exit status 2) when matplotlib's writer for kind is missing."""
    from matplotlib import animation
    writer, name, how = ENCODERS[kind]
    if not animation.writers.is_available(writer):
        other = "--gif" if kind == "mp4" else "the HTML page (twinlift-view without --gif)"
        raise ConfigError(f"cannot write a {kind.upper()}: its encoder {name} is not installed "
                          f"(install it: {how}; or use {other})")


def _box_faces(center, q, size) -> np.ndarray:
    """The 6 faces (6 x 4 x 3) of a box of size (page-local X, Y, Z) at center, rotated by q."""
    hx, hy, hz = (s / 2 for s in size)
    corners = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    w = center + rotate(q, corners)
    idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return w[np.array(idx)]


#: a helicopter's side outline in page-local axes (ft from the c.g.): nose, cabin roof, boom, fin
HELI_OUTLINE = np.array([[17.5, -1.0, 0], [13, 2.6, 0], [5, 4.8, 0], [-6, 4.8, 0], [-9, 3.0, 0], [-29, 4.2, 0],
                         [-33.5, 12.5, -0.8], [-31.5, 12.5, -0.8], [-28.5, 3.0, 0], [-8.5, -1.8, 0], [-8, -3.6, 0],
                         [12, -3.6, 0], [17.5, -1.0, 0]])


def animate(data: dict, out, kind: str = "gif", fps: int = 15, speed: float = 4.0, dpi: int = 100,
            progress=None) -> Path:
    """An animation of a page's data (build() or read_page()) drawn by matplotlib: a camera
    that follows the load, the page's geometry (bodies, rotor discs, cables coloured by
    tension, the commanded and flown paths, a ground grid). kind "gif" (Pillow) or "mp4"
    (ffmpeg); fps: frames per second of the animation; speed: seconds of flight per second
    of animation. ConfigError if the encoder is missing, OutputError if out cannot be written."""
    from matplotlib import animation
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import LinearSegmentedColormap, Normalize
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    check_encoder(kind)
    out = Path(out)
    A = {k: (v if isinstance(v, np.ndarray) else decode(v)) for k, v in data["arrays"].items()}
    t = A["t"]
    step = speed / fps
    times = np.arange(t[0], t[-1] + 1e-9, step) if t[-1] > t[0] else np.array([t[0]])
    if times[-1] < t[-1] - 1e-6:
        times = np.append(times, t[-1])
    idx = np.clip(np.searchsorted(t, times - 1e-6), 0, t.size - 1)
    g = data["geometry"]
    lo, hi = data["tension"]["range_lb"]
    cmap = LinearSegmentedColormap.from_list("tension", data["tension"]["colors"])
    norm = Normalize(lo, hi)
    half, tall = 130.0, 175.0
    gy = data["ground"]["y"]

    def M(v):  # page (north, height, east) -> matplotlib's (north, west, up): right-handed
        v = np.asarray(v, float)
        return np.stack([v[..., 0], -v[..., 2], v[..., 1]], -1)

    def clip(rel):  # points outside the followed window -> NaN (mplot3d does not clip lines)
        rel = np.array(rel, float)
        rel[(np.abs(rel[:, 0]) > half) | (np.abs(rel[:, 2]) > half)] = np.nan
        return rel

    fig = Figure(figsize=(8, 6), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0.0, 0.02, 0.86, 0.88], projection="3d")
    ax.set_box_aspect((2 * half, 2 * half, tall))
    ax.view_init(elev=16, azim=-125)
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_zlim(gy, gy + tall)
    ax.grid(False)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.set_facecolor((1, 1, 1, 0))
        axis.pane.set_edgecolor((0.8, 0.8, 0.8, 1))
    ax.set_ylabel("west (ft)", fontsize=8)
    ax.set_zlabel("height (ft)", fontsize=8)
    ax.tick_params(labelsize=7)
    fig.text(0.02, 0.965, data["title"] + " (twinlift replay)", fontsize=11, weight="bold")
    info = fig.text(0.02, 0.93, "", fontsize=9, family="monospace")
    stop = data.get("stopped")
    if stop:
        fig.text(0.02, 0.012, f"stopped at t = {stop['time_s']:.2f} s: {stop['cause']}"[:120], fontsize=8,
                 color="#b00020", weight="bold")
    cax = fig.add_axes([0.89, 0.28, 0.02, 0.42])
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), cax=cax).set_label("cable tension (lb)", fontsize=8)
    cax.tick_params(labelsize=7)

    ngrid = int(2 * half // 50.0) + 2
    ax.zaxis.pane.set_facecolor((0.79, 0.83, 0.74, 1.0))
    grid = [ax.plot([], [], [], color="#9aa68e", lw=0.6)[0] for _ in range(2 * ngrid)]
    cmd_line, = ax.plot([], [], [], color="#e07b00", lw=1.2, ls="--")
    trail_line, = ax.plot([], [], [], color="#1f5fbf", lw=1.1)
    heli_lines = [ax.plot([], [], [], color=c, lw=1.6)[0] for c in ("#3d4a2e", "#2e3f4a")]
    tr_lines = [ax.plot([], [], [], color="#333333", lw=0.8)[0] for _ in range(2)]
    discs = [Poly3DCollection([np.zeros((3, 3))], facecolor=(0.25, 0.27, 0.3, 0.2), edgecolor=(0.15, 0.15, 0.15, 0.8),
                              lw=0.6) for _ in range(2)]
    for d in discs:
        ax.add_collection3d(d)
    bar_line, = ax.plot([], [], [], color="#333333", lw=2.6)
    cable_lines = [ax.plot([], [], [], lw=2.0)[0] for _ in range(4)]
    sling_lines = [ax.plot([], [], [], color="#555555", lw=0.6)[0] for _ in range(4)]
    box = Poly3DCollection(np.zeros((6, 4, 3)), facecolor="#c9852e", edgecolor="#6b4216", lw=0.5)
    ax.add_collection3d(box)
    ring = np.linspace(0.0, 2 * np.pi, 49)
    disc = np.column_stack([np.cos(ring), np.zeros_like(ring), np.sin(ring)])
    mr_local = lambda qr: np.asarray(g["heli"]["mr_hub"]) + rotate(qr, disc * g["heli"]["mr_radius"])  # noqa: E731
    tr_local = np.asarray(g["heli"]["tr_hub"]) + rotate(np.asarray(g["heli"]["tr_quat"]), disc * g["heli"]["tr_radius"])
    size = g["load"]["size"]
    tops = np.array([[sx * size[0] / 2, size[1] / 2, sz * size[2] / 2] for sx in (-1, 1) for sz in (-1, 1)])
    cmd = A["cmd"]

    def put(line, pts):
        m = M(pts)
        line.set_data_3d(m[:, 0], m[:, 1], m[:, 2])

    def draw(n):
        i = idx[n]
        c = A["pos"][i, 3]
        off = np.array([c[0], 0.0, c[2]])
        ax.set_xlabel(f"x - {c[0]:.0f} ft (north)", fontsize=8)
        for k, (axis, o) in enumerate(((0, c[0]), (2, c[2]))):
            first = math.ceil((o - half) / 50.0) * 50.0 - o
            for m in range(ngrid):
                v = first + 50.0 * m
                ln = grid[k * ngrid + m]
                if v > half:
                    ln.set_data_3d([], [], [])
                    continue
                seg = np.array([[v, gy, -half], [v, gy, half]]) if axis == 0 else np.array([[-half, gy, v], [half, gy, v]])
                put(ln, seg)
        put(cmd_line, clip(cmd - off))
        put(trail_line, clip(A["pos"][: i + 1, 3] - off))
        for h in range(2):
            p, q = A["pos"][i, h] - off, A["quat"][i, h]
            put(heli_lines[h], p + rotate(q, HELI_OUTLINE))
            put(tr_lines[h], p + rotate(q, tr_local))
            discs[h].set_verts([M(p + rotate(q, mr_local(A["rotor"][i, h])))])
        pts = A["points"][i] - off
        put(bar_line, pts[[2, 3]])
        for j, (a, b) in enumerate(((0, 2), (1, 3), (2, 4), (3, 4))):
            T = A["tension"][i, j]
            cable_lines[j].set_color(cmap(norm(T)) if T >= data["tension"]["slack_lb"] else "#999999")
            put(cable_lines[j], pts[[a, b]])
        q4 = A["quat"][i, 3]
        corners = (A["pos"][i, 3] - off) + rotate(q4, tops)
        for j in range(4):
            put(sling_lines[j], np.array([pts[4], corners[j]]))
        box.set_verts(M(_box_faces(A["pos"][i, 3] - off, q4, size)))
        Ts = A["tension"][i]
        info.set_text(f"t = {t[i]:6.2f} s   load height {A['pos'][i, 3, 1]:6.1f} ft   "
                      f"T1..T4 = {Ts[0]:.0f} {Ts[1]:.0f} {Ts[2]:.0f} {Ts[3]:.0f} lb")
        return []

    writer = animation.PillowWriter(fps=fps) if kind == "gif" else \
        animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    tmp = out.with_name(f".{out.stem}.tmp{out.suffix}")
    try:
        if out.is_dir():
            raise IsADirectoryError(21, "a folder has that name")
        if not out.parent.is_dir():
            raise FileNotFoundError(2, "no such folder")
        # frames drawn and grabbed one by one (FuncAnimation would draw each twice)
        with writer.saving(fig, str(tmp), dpi):
            for n in range(len(times)):
                draw(n)
                writer.grab_frame()
                if progress is not None:
                    progress(n, len(times))
        tmp.replace(out)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"{out}: cannot write it ({results.os_cause(exc)})") from None
    except subprocess.CalledProcessError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"{out}: the encoder failed (exit status {exc.returncode})") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return out
