"""Shared test set-up: paths, markers, and the runs that several test files use.

Markers (pyproject.toml; `make test` runs `-m "not slow"`, `make test-all` and .ci/run all):
  slow       regenerating generated/, compiling step variants, subprocess and signal tests,
             the example missions
  needs_tex  needs pdflatex: skipped with the reason when it is absent, unless
             TWINLIFT_REQUIRE_TEX=1 (which .ci/run sets after installing TeX)
  browser    needs Chromium (Playwright): skipped unless present, required when
             TWINLIFT_REQUIRE_BROWSER=1
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

# The tiered compile (twinlift.compiled) leaves a background compiler behind a cold run: the
# tests compile at the default flags in the foreground (their subprocesses inherit this),
# and tests/test_compiled_tiers.py turns it on where it is what they test.
os.environ["TWINLIFT_TIERED"] = "0"

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"
BIN = Path(sys.executable).parent
#: the paper's mission cut to its first 10 s: the lift
LIFT = ["mission.end_time_s=10",
        "mission.segments=[{channel: height, start_s: 0, duration_s: 6, target_ft: 25}]"]


def pytest_collection_modifyitems(config, items):
    tex = shutil.which("pdflatex") is not None
    for item in items:
        # required (CI): the test runs and fails on its own if the tool is missing
        if "needs_tex" in item.keywords and not tex and os.environ.get("TWINLIFT_REQUIRE_TEX") != "1":
            item.add_marker(pytest.mark.skip(reason="pdflatex not found (Debian: apt-get install "
                                                    "texlive-latex-base); .ci/run installs it and requires it"))


@pytest.fixture(scope="session")
def paper_mission():
    from twinlift import Mission
    return Mission.from_yaml(EX / "paper_mission.yaml")


@pytest.fixture(scope="session")
def paper_run(paper_mission):
    """The paper's mission (112 s), flown once for the whole session."""
    return paper_mission.run()


@pytest.fixture(scope="session")
def lift_mission():
    from twinlift import Mission
    return Mission.from_yaml(EX / "paper_mission.yaml", LIFT)


@pytest.fixture(scope="session")
def lift(lift_mission):
    """The paper's mission shortened to its 10-s lift (LIFT): the controllers' and timing
    tests' common mission."""
    return lift_mission


def max_series_diff(a, b) -> float:
    """The largest absolute difference between two series (DataFrames) over their common columns."""
    import numpy as np
    cols = [c for c in a.columns if c in b.columns]
    return max(float(np.nanmax(np.abs(a[c].to_numpy() - b[c].to_numpy()))) for c in cols)
