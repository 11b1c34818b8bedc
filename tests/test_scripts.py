"""The scripts behind the figures in docs/ keep working (slow tier): each one's quick mode
runs into a temporary folder, exits 0 and writes what its docstring says.

The figures the docs quote are checked elsewhere (scripts/docs_figures.py --check, the
docs-table tests of test_linear.py); here only that a script a reader is told to run does
run, and prints or writes its results, so that none can rot unseen.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

pytestmark = pytest.mark.slow
PY = sys.executable


def _run(args, tmp_path, timeout=600):
    r = subprocess.run([PY, *map(str, args)], cwd=tmp_path, capture_output=True, text=True, timeout=timeout,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stderr[-2000:]
    assert "Traceback" not in r.stderr
    return r.stdout


@pytest.mark.parametrize("script, files, printed", [
    ("uh60_sweep.py", ["uh60_trim_sweep.png", "uh60_power.png"], "Table 4"),
    ("sas_design.py", ["sas_eigenvalues.png"], "SAS"),
    ("load_aero_plot.py", ["load_coefficients.png"], "psi4"),
    ("rotor_fidelity.py", ["rotor_fidelity.json", "rotor_fidelity.md", "table4_options.png"], ""),
    ("modes_figure.py", ["modes_hover.json", "modes_hover.png"], ""),
    ("turbulence_field.py", ["field.json", "field.png"], "| v_g |"),
])
def test_figure_script_quick_mode(script, files, printed, tmp_path):
    out = tmp_path / "out"
    text = _run([ROOT / "scripts" / script, "--quick", "--out", out], tmp_path)
    for f in files:
        assert (out / f).is_file() and (out / f).stat().st_size > 0, f
    assert printed in text
    for f in out.glob("*.json"):
        json.loads(f.read_text())   # complete JSON, not a truncated file


def test_twin_trim_tables_quick_reproduces_table2_columns(tmp_path):
    text = _run([ROOT / "scripts" / "twin_trim_tables.py", "--quick"], tmp_path)
    assert "| phi1 |" in text and "largest difference over the 12 unknowns" in text


def test_benchmark_model_quick(tmp_path):
    text = _run([ROOT / "scripts" / "benchmark_model.py", "--quick", "--no-generate"], tmp_path)
    assert "ratio single-call / batched" in text


def test_swing_damping_one_pair(tmp_path):
    """One case of the sweep behind docs/controller.md section 8: the damped swing's
    half-life is printed for moves along x and y, and both flights complete."""
    text = _run([ROOT / "scripts" / "swing_damping.py", "0.5,0.5"], tmp_path)
    rows = [ln.split() for ln in text.splitlines() if ln.strip().startswith("0.50")]
    assert len(rows) == 2 and all(r[-1] == "True" for r in rows), text
    assert all(0.0 < float(r[4]) < 74.0 for r in rows)   # a half-life inside the hold


def test_view_screenshots_quick(tmp_path):
    if shutil.which("chromium") is None and not os.path.exists("/usr/bin/chromium"):
        why = "Chromium not found (Debian: apt-get install chromium)"
        if os.environ.get("TWINLIFT_REQUIRE_BROWSER") == "1":
            pytest.fail(f"{why} (TWINLIFT_REQUIRE_BROWSER=1 requires the browser tests)")
        pytest.skip(why)
    out = tmp_path / "out"
    text = _run([ROOT / "scripts" / "view_screenshots.py", "--quick", "--out", out], tmp_path)
    assert (out / "view_paper_mission.png").stat().st_size > 10_000
    assert "frames" in text


def test_lqr_example_quick(tmp_path):
    """examples/lqr_outer_loop.py (docs/modes.md): the LQR designed on the linear model flies
    the nonlinear plant; the table compares it with the paper's controller."""
    out = tmp_path / "out"
    text = _run([ROOT / "examples" / "lqr_outer_loop.py", "--quick", "--out", out], tmp_path)
    assert "| peak xbar error (ft) |" in text
    assert (out / "lqr_vs_paper.png").stat().st_size > 0
    d = json.loads((out / "lqr_vs_paper.json").read_text())
    assert max(re for re, _ in d["closed_loop_eigenvalues"]) < 0          # the design is stable
    # flown on the nonlinear plant it stays near the commanded path (it ends within the
    # paper's own controller's final error: the integrators are what the paper lacks)
    assert d["lqr"]["final xbar error (ft)"] < d["paper"]["final xbar error (ft)"]


def test_swing_damping_linear_mode(tmp_path):
    """--linear: the paper's slow swing (-0.0121 +- 0.379i, docs/modes.md) is the first root
    printed for 0,0, and the default (0.5, 0.5, offset 0.5) leaves the loop stable."""
    text = _run([ROOT / "scripts" / "swing_damping.py", "--linear", "0,0", "0.5,0.5,0.5"], tmp_path)
    rows = [ln for ln in text.splitlines() if ln.strip()[:1].isdigit()]
    first_root = rows[0].split("(")[0].split()[-1]
    assert first_root == "-0.0121+0.379i", rows[0]
    assert float(rows[1].split()[3]) < 1e-6


def test_sensor_noise_quick(tmp_path):
    """scripts/sensor_noise.py (docs/controllers.md): without noise both laws hold the hover
    exactly; with noise the load moves, and both flights complete."""
    out = tmp_path / "out"
    _run([ROOT / "scripts" / "sensor_noise.py", "--quick", "--out", out], tmp_path)
    rows = json.loads((out / "sensor_noise.json").read_text())["rows"]
    assert all(r["complete"] for r in rows) and (out / "sensor_noise.png").stat().st_size > 0
    for kind in ("paper", "lqr"):
        quiet, noisy = (r["load_rms_ft"] for r in rows if r["kind"] == kind)
        assert quiet < 1e-9 < 1e-3 < noisy


def test_custom_controller_example_quick(tmp_path):
    """examples/custom_controller.py: the custom law flies from Python and from its mission
    file, with other gains too; every flight completes."""
    out = tmp_path / "out"
    text = _run([ROOT / "examples" / "custom_controller.py", "--quick", "--out", out], tmp_path)
    rows = [ln for ln in text.splitlines() if ln.startswith("| ") and not ln.startswith("| flight")]
    assert len(rows) == 4 and all(" | True | " in ln for ln in rows), text
    assert (out / "custom_mission_file" / "timeseries.csv").is_file()
