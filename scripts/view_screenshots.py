"""Screenshots of the replay page for docs/view.md, taken in headless Chromium (Playwright).

    .venv/bin/python scripts/view_screenshots.py                 # flies both missions itself (about 45 s)
    .venv/bin/python scripts/view_screenshots.py --paper results/paper_mission --failed results/failed
    .venv/bin/python scripts/view_screenshots.py --quick [--out DIR]

Writes docs/figures/view_paper_mission.png (the paper's mission, examples/paper_mission.yaml,
at t = 50 s, mid-move) and docs/figures/view_failed_run.png (the paper's mission with
mission.failure.max_attitude_deg = 6, which stops at about 69 s; at 3 deg, the value the issue
names, it stops at t = 0 and the replay is one frame), and prints the page's size, frames and
load time. Runs: twinlift.Mission.run, saved without figures; pages: twinlift.io.view
(from_folder, write_html), kept in a temporary folder. --out DIR puts the screenshots there.

--quick flies the paper's mission cut to its 6-s lift (8 s in all, as .ci/run's
installed-package check) and makes one screenshot, view_paper_mission.png at t = 4 s, into
--out (default: a new temporary folder; never docs/), with the run's folder and the page.

Needs Debian's chromium (/usr/bin/chromium) and the Python package playwright (never
`playwright install`); the network is blocked for the page (every request that is not
file:// is aborted, and none may be made).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from script_out import out_dir  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]
FAILED = ["mission.failure.max_attitude_deg=6"]
QUICK = ["mission.end_time_s=8", "mission.segments=[{channel: height, start_s: 0, duration_s: 6, target_ft: 25}]"]
DOCS = ROOT / "docs"


def fly(overrides, folder: Path) -> Path:
    from twinlift import Mission
    run = Mission.from_yaml(ROOT / "examples" / "paper_mission.yaml", overrides).run()
    run.save(folder, figures=False, overwrite=True)
    return folder


def page_of(folder: Path, html: Path) -> dict:
    from twinlift.io import view
    data = view.from_folder(folder)
    view.write_html(data, html)
    return data


def shoot(html: Path, png: Path, when_s: float | None, camera: str = "follow", size=(1280, 800)) -> dict:
    from playwright.sync_api import sync_playwright
    if not Path(CHROMIUM).is_file():
        raise SystemExit(f"Chromium not found at {CHROMIUM} (Debian: apt-get install chromium)")
    problems, requests = [], []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": size[0], "height": size[1]})
        page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: problems.append(str(e)))

        def route(r):
            if r.request.url.startswith("file://"):
                r.continue_()
            else:
                requests.append(r.request.url)
                r.abort()
        page.route("**/*", route)
        t0 = time.perf_counter()
        page.goto(html.resolve().as_uri())
        # polled from here: wait_for_function would evaluate a string in the page, which
        # the page's Content-Security-Policy forbids (no 'unsafe-eval')
        while not page.evaluate("() => !!(window.twinliftView && (window.twinliftView.ready || "
                                "window.twinliftView.fatal))"):
            if time.perf_counter() - t0 > 120:
                raise SystemExit(f"{html}: not ready after 120 s")
            page.wait_for_timeout(10)
        load_s = time.perf_counter() - t0
        fatal = page.evaluate("window.twinliftView.fatal || null")
        if fatal:
            raise SystemExit(f"{html}: {fatal}")
        n = page.evaluate("window.twinliftView.frames")
        k = n - 1 if when_s is None else min(n - 1, round(when_s * page.evaluate("window.twinliftView.fps")))
        page.evaluate(f"window.twinliftView.setCamera('{camera}')")
        page.evaluate(f"window.twinliftView.setFrame({k})")
        page.wait_for_timeout(200)
        page.screenshot(path=str(png))
        browser.close()
    if problems or requests:
        raise SystemExit(f"{html}: console errors {problems}, network requests {requests}")
    return {"load_s": load_s, "frame": k}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--paper", type=Path, help="results folder of the paper's mission (default: fly it)")
    ap.add_argument("--failed", type=Path, help="results folder of a failed run (default: fly the paper's "
                                                "mission with " + FAILED[0] + ")")
    ap.add_argument("--quick", action="store_true",
                    help="one screenshot of an 8-s flight (the lift), into --out with its run and page")
    ap.add_argument("--out", type=Path, metavar="DIR",
                    help="folder of the screenshots (default docs/figures; with --quick a temporary folder)")
    args = ap.parse_args(argv)
    if args.quick:
        out = work = out_dir(args.out, True, DOCS / "figures", "twinlift-view-")
        shots = [("view_paper_mission", args.paper or fly(QUICK, work / "paper"), 4.0)]
    else:
        out = args.out or DOCS / "figures"
        work = Path(tempfile.mkdtemp(prefix="twinlift-view-"))
        paper = args.paper or fly(None, work / "paper")
        failed = args.failed or fly(FAILED, work / "failed")
        shots = [("view_paper_mission", paper, 50.0), ("view_failed_run", failed, None)]
    out.mkdir(parents=True, exist_ok=True)
    for name, folder, when in shots:
        html = work / f"{name}.html"
        data = page_of(folder, html)
        info = shoot(html, out / f"{name}.png", when)
        print(f"{name}: {html.stat().st_size / 1e6:.2f} MB, {data['frames']} frames, "
              f"loaded in {info['load_s']:.2f} s (headless Chromium), frame {info['frame']} -> "
              f"{out / (name + '.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
