"""The replay page (twinlift.io.view, twinlift-view; docs/view.md).

Without a browser: the geometry in the page's embedded data agrees with the model
(twinlift.model.points), heights are up, frames and file size, the failed-run banner data,
the CLI's errors and exit codes, the GIF/MP4 encoders (and the message when one is missing).

In a browser (marker ``browser``): headless Chromium (Debian's /usr/bin/chromium) driven by
Playwright opens the page from disk with the network blocked (every request that is not
file:// is aborted, and the test fails if any is made), reports no console error, draws a
non-blank canvas, draws the cable ends where the model puts them, and moving the slider
moves the load on screen (screenshots compared). Skipped with the reason when Chromium or
Playwright is missing, unless TWINLIFT_REQUIRE_BROWSER=1 (then they fail).
"""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

import twinlift
from twinlift import config, model, signals
from twinlift.io import results, view
from twinlift.cli import view as cli

EX = Path(__file__).resolve().parents[1] / "examples"
MID_S = 56.0          # mid-mission: a frame time that is also a step of the series (0.1 s multiple)
TOL_FT = 0.01
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]


# ---------------------------------------------------------------- runs and pages
@pytest.fixture(scope="module")
def paper_folder(paper_run, tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("view") / "paper"
    paper_run.save(folder, figures=False)
    return folder


@pytest.fixture(scope="module")
def paper_page(paper_folder) -> Path:
    out = paper_folder / "view.html"
    assert cli.main([str(paper_folder)]) == 0  # the default: view.html in the results folder
    return out


@pytest.fixture(scope="module")
def paper_data(paper_page) -> dict:
    return view.read_page(paper_page)


def _failed_folder(tmp_path_factory, max_attitude_deg: float, name: str) -> Path:
    from twinlift import Mission
    run = Mission.from_yaml(EX / "paper_mission.yaml", [f"mission.failure.max_attitude_deg={max_attitude_deg}"]).run()
    folder = tmp_path_factory.mktemp("view") / name
    run.save(folder, figures=False)
    return folder


@pytest.fixture(scope="module")
def failed_at_start(tmp_path_factory) -> Path:
    """The paper's mission with a 3-deg attitude bound: stops at t = 0 (the trim's pitch is 4.5 deg)."""
    return _failed_folder(tmp_path_factory, 3, "failed3")


@pytest.fixture(scope="module")
def failed_mid(tmp_path_factory) -> Path:
    """The paper's mission with a 6-deg attitude bound: stops during the move."""
    folder = _failed_folder(tmp_path_factory, 6, "failed6")
    if json.loads((folder / "summary.json").read_text()).get("complete"):
        pytest.skip("the paper's mission no longer exceeds 6 deg of attitude: pick another bound")
    return folder


def _state(row) -> np.ndarray:
    """A series row as the 48-state in internal units (deg -> rad)."""
    x = np.array([float(row[n]) for n in signals.STATE])
    ang = [k for k, n in enumerate(signals.STATE) if n.rstrip("0123456789") in ("phi", "theta", "psi")
           or (n[:1] in "pqr" and n[1:].isdigit())]
    x[ang] = np.deg2rad(x[ang])
    return x


def _model_points_page(folder: Path, t: float) -> tuple[np.ndarray, dict]:
    """model.points at the series row of time t, in page coordinates (5 x 3), and the parameters."""
    df = results.read_series(folder)
    j = int(np.argmin(np.abs(df["t"].to_numpy() - t)))
    assert abs(df["t"].iloc[j] - t) < 1e-6
    summary = json.loads((folder / "summary.json").read_text())
    P = config.merged_parameters(config.parse(summary["provenance"]["mission"], "summary"))
    return view.to_page(model.points(_state(df.iloc[j]), P).T), P


def _frame(data: dict, t: float) -> int:
    k = int(np.argmin(np.abs(data["arrays"]["t"] - t)))
    assert abs(data["arrays"]["t"][k] - t) < 1e-4
    return k


# ---------------------------------------------------------------- geometry (no browser)
@pytest.mark.parametrize("t", [0.0, MID_S])
def test_cable_ends_in_the_page_are_the_models_points(paper_folder, paper_data, t):
    """The 5 attachment points the page draws (the cable ends) = model.points(x, P) to 0.01 ft,
    both as embedded and as rebuilt from the bodies' drawn poses (c.g. + rotation x offset)."""
    want, P = _model_points_page(paper_folder, t)
    A = paper_data["arrays"]
    k = _frame(paper_data, t)
    np.testing.assert_allclose(A["points"][k], want, atol=TOL_FT, rtol=0)
    pos, q = A["pos"][k], A["quat"][k]
    rebuilt = np.array([pos[0] + view.rotate(q[0], [0, -P["h1"], 0]), pos[1] + view.rotate(q[1], [0, -P["h2"], 0]),
                        pos[2] + view.rotate(q[2], [0, 0, P["L"] / 2]), pos[2] + view.rotate(q[2], [0, 0, -P["L"] / 2]),
                        pos[3] + view.rotate(q[3], [0, P["l"], 0])])
    np.testing.assert_allclose(rebuilt, want, atol=TOL_FT, rtol=0)
    # each cable drawn between its two points has the model's length (inelastic cables)
    for i, (a, b) in enumerate(((0, 2), (1, 3), (2, 4), (3, 4))):
        assert abs(np.linalg.norm(A["points"][k, b] - A["points"][k, a]) - P[f"l{i + 1}"]) < TOL_FT


def test_geometry_of_arbitrary_states_matches_the_model():
    """frame_geometry (the page's kinematics: Euler zyx, the bar's zxy) = model.points for
    states far from the trim (angles up to 40 deg on every body)."""
    from twinlift.model import params
    P = params.defaults()
    rng = np.random.default_rng(7)
    for _ in range(20):
        x = np.zeros(signals.NX)
        for b in (1, 2, 3, 4):
            x[signals.body_position(b)] = rng.uniform(-500, 500, 3)
            x[signals.body_angles(b)] = rng.uniform(-0.7, 0.7, 3)
        c = {n: np.array([x[k] * (180 / np.pi if n.rstrip("0123456789") in ("phi", "theta", "psi") else 1.0)])
             for k, n in enumerate(signals.X1)}
        _, Rp, pts = view.frame_geometry(c, P)
        np.testing.assert_allclose(pts[0], view.to_page(model.points(x, P).T), atol=1e-9)
        q = view.quaternion(Rp[0])              # the attitudes the page draws: same rotations
        for b in range(4):
            np.testing.assert_allclose(view.rotate(q[b], np.eye(3)), Rp[0, b].T, atol=1e-12)


def test_heights_are_up(paper_folder, paper_data):
    """The page's Y is height (-z): the load at 25 ft mid-mission, the helicopters above it."""
    df = results.read_series(paper_folder)
    A = paper_data["arrays"]
    k = _frame(paper_data, MID_S)
    j = int(np.argmin(np.abs(df["t"].to_numpy() - MID_S)))
    assert A["pos"][k, 3, 1] == pytest.approx(-df["z4"].iloc[j], abs=TOL_FT)
    assert 24.0 < A["pos"][k, 3, 1] < 26.0
    assert np.all(A["pos"][:, :2, 1] > A["pos"][:, 3:4, 1] + 100)
    assert paper_data["ground"]["y"] < A["pos"][:, 3, 1].min()
    ch = A["ch_height"]
    assert ch[k] == pytest.approx(A["pos"][k, 3, 1], abs=1e-3)


def test_rotor_disc_tilts():
    """The tip-path plane: the shaft 3 deg forward, a1 > 0 tilts it aft, b1 > 0 to the right."""
    up = np.array([0.0, 1.0, 0.0])
    n0 = view.rotor_rotation(0.0, 0.0, 3.0) @ up
    assert n0[0] == pytest.approx(np.sin(np.radians(3.0))) and n0[2] == pytest.approx(0.0)
    n_aft = view.rotor_rotation(5.0, 0.0, 3.0) @ up
    assert n_aft[0] == pytest.approx(np.sin(np.radians(-2.0)))
    n_right = view.rotor_rotation(3.0, 4.0, 3.0) @ up
    assert n_right[2] == pytest.approx(np.sin(np.radians(4.0))) and n_right[0] == pytest.approx(0.0, abs=1e-12)


def test_frames_and_file_size(paper_folder, paper_page, paper_data):
    """30 frames per second of flight, the series' last row the last frame; the paper's
    mission (112 s) in one file under 5 MB, three.js inside it and nothing fetched from a
    network."""
    A = paper_data["arrays"]
    t = A["t"]
    t_last = float(results.read_series(paper_folder)["t"].iloc[-1])
    assert t[0] == 0.0 and t[-1] == pytest.approx(t_last, abs=1e-4) and t_last > 111.9
    assert np.allclose(np.diff(t[:-1]), 1 / 30, atol=1e-5) and 0 < t[-1] - t[-2] <= 1 / 30 + 1e-5
    assert paper_data["frames"] == len(t) == int(np.ceil(t_last * 30 - 1e-6)) + 1
    size = paper_page.stat().st_size
    assert size < 5e6, f"{size / 1e6:.2f} MB"
    html = paper_page.read_text()
    assert "three.js authors" in (Path(twinlift.__file__).parent / "data" / "three.LICENSE.txt").read_text().lower()
    assert f'const t="{view.THREE_VERSION.split(".")[1]}"' in html  # the bundled three.js r169 module
    assert not re.search(r"""(src|href|url)\s*[=(]\s*["']?(https?:)?//""", html.replace(
        view._resource_text(view.THREE_FILE), "")), "the page names a network resource"
    assert "default-src 'none'" in html


def test_page_channels(paper_data):
    keys = [c["key"] for c in paper_data["channels"]]
    for k in ("height", "dT12", "dT34", "theta0_1", "B1s_2", "a1_1", "b1_2", "T1"):
        assert k in keys
    A = paper_data["arrays"]
    np.testing.assert_allclose(A["ch_dT12"], A["tension"][:, 0] - A["tension"][:, 1], atol=0.05)
    lo, hi = paper_data["tension"]["range_lb"]
    assert lo <= A["tension"].min() and A["tension"].max() <= hi


def test_failed_run_banner_data(failed_at_start, tmp_path, capsys):
    """A run that stopped: the page carries summary.json's "stopped" (cause, kind, time) and
    ends at that time; the command line says the run stopped early."""
    out = tmp_path / "v.html"
    assert cli.main([str(failed_at_start), "--out", str(out)]) == 0
    assert "[run stopped early]" in capsys.readouterr().out
    data = view.read_page(out)
    st = json.loads((failed_at_start / "summary.json").read_text())["stopped"]
    assert data["complete"] is False
    assert data["stopped"]["cause"] == st["cause"] and "max_attitude_deg" in st["cause"]
    assert data["stopped"]["time_s"] == st["time_s"] and data["stopped"]["kind"] == "attitude"
    assert data["frames"] == 1 and data["arrays"]["t"][-1] == pytest.approx(st["time_s"])


def test_failed_run_mid_mission(failed_mid, tmp_path):
    """Stopped during the move: the replay ends at the stop, where the load was; the
    commanded path goes on to the mission's end (what it was asked to fly)."""
    data = view.from_folder(failed_mid)
    st = json.loads((failed_mid / "summary.json").read_text())["stopped"]
    t = view.decode(data["arrays"]["t"])
    assert t[-1] == pytest.approx(st["time_s"], abs=1e-6) and t[-1] < 112
    cmd = view.decode(data["arrays"]["cmd"])
    assert len(cmd) > data["frames"]
    assert cmd[-1, 0] == pytest.approx(2250.0 + 0.28, abs=1.0)   # x of the commanded end (xbar + offset)
    pos = view.decode(data["arrays"]["pos"])
    want, _ = _model_points_page(failed_mid, float(t[-1]))
    np.testing.assert_allclose(view.decode(data["arrays"]["points"])[-1], want, atol=TOL_FT)
    assert pos[-1, 3, 0] > 100  # it stopped on the way


def test_run_view(paper_run, tmp_path):
    """Run.view(): the page's HTML (path None) or the file written (a path)."""
    text = paper_run.view()
    assert text.startswith("<!doctype html>") and 'id="twinlift-data"' in text
    path = paper_run.view(tmp_path / "r.html")
    assert path == tmp_path / "r.html" and path.read_text() == text
    assert view.read_page(text)["frames"] == len(view.frame_times(0.0, float(paper_run.series["t"].iloc[-1])))


# ---------------------------------------------------------------- the command line
def test_cli_errors(paper_folder, tmp_path, capsys):
    def err(argv, code):
        assert cli.main(argv) == code
        e = capsys.readouterr().err.strip()
        assert e.startswith("twinlift-view: ") and "\n" not in e, e
        return e
    assert "no such folder" in err([str(tmp_path / "nothing")], 2)
    (tmp_path / "empty").mkdir()
    assert "no summary.json" in err([str(tmp_path / "empty")], 2)
    half = tmp_path / "half"
    half.mkdir()
    shutil.copy(paper_folder / "summary.json", half)
    assert "no timeseries" in err([str(half)], 2)
    err([str(paper_folder), "--gif", str(tmp_path / "a.gif"), "--mp4", str(tmp_path / "a.mp4")], 2)
    err([str(paper_folder), "--gif", str(tmp_path / "a.png")], 2)
    err([str(paper_folder), "--bogus"], 2)
    assert "cannot write" in err([str(paper_folder), "--out", str(tmp_path / "no" / "such" / "v.html")], 5)
    (tmp_path / "adir.html").mkdir()
    assert "cannot write" in err([str(paper_folder), "--out", str(tmp_path / "adir.html")], 5)


def test_encoder_missing(failed_at_start, tmp_path, capsys, monkeypatch):
    """No ffmpeg (or no Pillow): one line naming the encoder and how to get it, exit status 2,
    and no file."""
    import matplotlib
    monkeypatch.setitem(matplotlib.rcParams, "animation.ffmpeg_path", str(tmp_path / "no-ffmpeg"))
    assert cli.main([str(failed_at_start), "--mp4", str(tmp_path / "a.mp4")]) == 2
    e = capsys.readouterr().err.strip()
    assert "\n" not in e and "ffmpeg is not installed" in e and "--gif" in e, e
    from matplotlib import animation
    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    assert cli.main([str(failed_at_start), "--gif", str(tmp_path / "a.gif")]) == 2
    e = capsys.readouterr().err.strip()
    assert "\n" not in e and "Pillow is not installed" in e, e
    assert not list(tmp_path.glob("*.gif")) and not list(tmp_path.glob("*.mp4"))


def test_gif(paper_folder, tmp_path):
    from PIL import Image
    out = tmp_path / "fly.gif"
    assert cli.main([str(paper_folder), "--gif", str(out), "--speed", "28", "--fps", "2", "--dpi", "50"]) == 0
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 9 and im.size == (400, 300)
    assert not list(tmp_path.glob(".*tmp*"))


def test_mp4(failed_mid, tmp_path):
    """The MP4 export (ffmpeg): skipped where ffmpeg is missing, unless TWINLIFT_REQUIRE_FFMPEG=1
    (.ci/run installs it and sets that)."""
    if shutil.which("ffmpeg") is None:
        why = "ffmpeg not installed (Debian: apt-get install ffmpeg)"
        if os.environ.get("TWINLIFT_REQUIRE_FFMPEG") == "1":
            pytest.fail(f"{why} (TWINLIFT_REQUIRE_FFMPEG=1 requires the MP4 test)")
        pytest.skip(why)
    out = tmp_path / "fly.mp4"
    assert cli.main([str(failed_mid), "--mp4", str(out), "--speed", "30", "--fps", "2", "--dpi", "50"]) == 0
    assert out.read_bytes()[4:8] == b"ftyp"


# ---------------------------------------------------------------- in a browser
def _skip_or_fail(why: str):
    if os.environ.get("TWINLIFT_REQUIRE_BROWSER") == "1":
        pytest.fail(f"{why} (TWINLIFT_REQUIRE_BROWSER=1 requires the browser tests)")
    pytest.skip(why)


@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _skip_or_fail("the Python package playwright is not installed (pip install playwright)")
    if not Path(CHROMIUM).is_file():
        _skip_or_fail(f"Chromium not found at {CHROMIUM} (Debian: apt-get install chromium)")
    pw = sync_playwright().start()
    try:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
    except Exception as exc:  # noqa: BLE001 - any launch failure means no browser here
        pw.stop()
        _skip_or_fail(f"Chromium does not start: {' '.join(str(exc).split())[:200]}")
    yield b
    b.close()
    pw.stop()


def wait_ready(page, timeout_s: float = 120.0) -> None:
    """Poll from Python until the page says it is ready (Playwright's wait_for_function
    would evaluate strings in the page, which the page's policy forbids: no 'unsafe-eval')."""
    deadline = time.monotonic() + timeout_s
    while not page.evaluate("() => !!(window.twinliftView && (window.twinliftView.ready || window.twinliftView.fatal))"):
        if time.monotonic() > deadline:
            raise TimeoutError(f"the page was not ready after {timeout_s:g} s")
        page.wait_for_timeout(20)


class Opened:
    """A page opened from disk with the network blocked; what it logged and requested."""

    def __init__(self, browser, path: Path, size=(1200, 800)):
        self.errors, self.blocked = [], []
        self.page = browser.new_page(viewport={"width": size[0], "height": size[1]})
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        self.page.route("**/*", self._route)
        self.page.goto(path.resolve().as_uri())
        wait_ready(self.page)
        self.api = lambda expr: self.page.evaluate(f"window.twinliftView.{expr}")

    def _route(self, route):
        if route.request.url.startswith("file://"):
            route.continue_()
        else:
            self.blocked.append(route.request.url)
            route.abort()

    def canvas_png(self):
        from PIL import Image
        self.page.wait_for_timeout(100)
        return np.asarray(Image.open(io.BytesIO(self.page.locator("#scene").screenshot())).convert("RGB")).astype(int)

    def close(self):
        self.page.close()


@pytest.fixture
def opened(browser, paper_page):
    o = Opened(browser, paper_page)
    yield o
    o.close()


@pytest.mark.browser
def test_page_opens_offline_without_errors(opened):
    assert opened.api("fatal") is None
    assert opened.api("webgl()").startswith("WebGL")
    opened.page.wait_for_timeout(300)
    assert opened.errors == []
    assert opened.blocked == [], f"the page asked the network for {opened.blocked}"
    assert opened.api("frames") > 3300


@pytest.mark.browser
def test_canvas_is_drawn(opened):
    img = opened.canvas_png()
    colours = np.unique(img.reshape(-1, 3) // 8, axis=0)
    assert len(colours) > 50, "the 3-D view looks blank"
    assert img.std() > 10
    # the load box (orange) is on screen where the page says the load is
    x, y, _ = opened.api("loadOnScreen()")
    patch = img[int(y) - 6:int(y) + 7, int(x) - 6:int(x) + 7]
    orange = (patch[..., 0] > 150) & (patch[..., 1] > 80) & (patch[..., 1] < 170) & (patch[..., 2] < 110)
    assert orange.any(), "no load box drawn at the load's position"


@pytest.mark.browser
def test_slider_moves_the_load(opened):
    """Moving the time slider (keyboard, as a user) moves the load on screen: the two
    screenshots differ, and where the load was and is now both lie in the changed region."""
    opened.api("setCamera('fixed')")
    a = opened.canvas_png()
    xa, ya, _ = opened.api("loadOnScreen()")
    slider = opened.page.locator("#slider")
    slider.focus()
    for _ in range(2):
        opened.page.keyboard.press("PageUp")
    opened.page.keyboard.press("End")
    n = opened.api("frames")
    assert opened.api("frame()") == n - 1 and slider.input_value() == str(n - 1)
    b = opened.canvas_png()
    xb, yb, _ = opened.api("loadOnScreen()")
    assert np.hypot(xb - xa, yb - ya) > 50, "the load did not move on screen"
    changed = np.abs(a - b).sum(axis=-1) > 40
    assert changed.mean() > 0.001
    for x, y in ((xa, ya), (xb, yb)):
        assert changed[int(y) - 8:int(y) + 9, int(x) - 8:int(x) + 9].any(), (x, y)
    assert re.search(r"t = (111\.99|112\.00) / ", opened.page.locator("#time").inner_text())
    assert opened.errors == []


@pytest.mark.browser
def test_drawn_cable_ends_are_the_models_points(opened, paper_folder):
    """The cable lines as drawn by the page (their vertices) = model.points at t = 0 and mid-mission."""
    for t in (0.0, MID_S):
        k = round(t * 30)
        assert opened.api(f"setFrame({k})") == pytest.approx(t, abs=1e-4)
        ends = np.array(opened.api("cableEnds()"))          # 4 x 6
        want, _ = _model_points_page(paper_folder, t)
        for i, (a, b) in enumerate(((0, 2), (1, 3), (2, 4), (3, 4))):
            np.testing.assert_allclose(ends[i, :3], want[a], atol=TOL_FT)
            np.testing.assert_allclose(ends[i, 3:], want[b], atol=TOL_FT)


@pytest.mark.browser
def test_plot_channel_and_play(opened):
    opened.page.select_option("#channel", "dT12")
    assert opened.page.locator("#readout").inner_text().startswith("T1 - T2 = ")
    opened.page.select_option("#speed", "16")
    opened.page.click("#play")
    opened.page.wait_for_timeout(600)
    opened.page.click("#play")
    assert opened.api("time()") > 2.0
    assert opened.errors == []


@pytest.mark.browser
def test_failed_run_page(browser, failed_mid, tmp_path):
    out = tmp_path / "failed.html"
    view.write_html(view.from_folder(failed_mid), out)
    o = Opened(browser, out)
    try:
        banner = o.page.locator("#banner")
        assert banner.is_visible()
        st = json.loads((failed_mid / "summary.json").read_text())["stopped"]
        text = banner.inner_text()
        assert f"t = {st['time_s']:.2f} s" in text and st["cause"] in text
        assert o.page.locator("#slider").get_attribute("max") == str(o.api("frames") - 1)
        assert o.errors == [] and o.blocked == []
    finally:
        o.close()


def test_sim_view_flag_writes_the_page_with_the_results(tmp_path, monkeypatch, capsys):
    """twinlift-sim --view writes view.html beside the results, recorded as twinlift's own
    (so --overwrite replaces it), and its data is the run's."""
    from twinlift.cli import sim
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_text("mission:\n  end_time_s: 3\noutput:\n  figures: false\n")
    assert sim.main(["m.yaml", "--out", "out", "--quiet", "--view"]) == 0
    record = json.loads((tmp_path / "out" / ".twinlift-files.json").read_text())
    assert "view.html" in record["files"]
    data = view.read_page((tmp_path / "out" / "view.html").read_text())
    assert data["frames"] == len(view.frame_times(0.0, 3.0))


def test_view_never_replaces_a_file_it_did_not_write(paper_folder, tmp_path, capsys):
    """A user's file at --out (or --gif) is refused with exit 5 and left as it was; an
    earlier replay page is replaced; in a results folder the page joins its record."""
    mine = tmp_path / "mine.html"
    mine.write_text("my notes")
    assert cli.main([str(paper_folder), "--out", str(mine)]) == 5
    assert mine.read_text() == "my notes"
    assert "is not a replay page twinlift wrote" in capsys.readouterr().err
    gif = tmp_path / "mine.gif"
    gif.write_bytes(b"GIF89a")
    assert cli.main([str(paper_folder), "--gif", str(gif)]) == 5
    assert gif.read_bytes() == b"GIF89a"
    page = tmp_path / "page.html"
    assert cli.main([str(paper_folder), "--out", str(page)]) == 0
    assert cli.main([str(paper_folder), "--out", str(page)]) == 0   # its own page: replaced
