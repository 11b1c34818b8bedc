"""The compile cache's key covers every file that shapes the compiled functions' inputs, and
only what builds functions (twinlift.compiled.keys).

Checked on copies of the package laid out as an installed wheel (twinlift.generated and
twinlift.examples inside twinlift/): the same keys as the source tree; a reordered or added
entry of an aerodynamic table (the order of model.system.AERO, the step's data vector)
gives other keys, a changed number the same ones (numbers are inputs). Each key is
computed in a fresh interpreter that imports the copy (source_key is computed once per
process).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

_PROBE = """
import json, sys
sys.path.insert(0, sys.argv[1])
import twinlift.compiled as c
assert c.__file__.startswith(sys.argv[1]), c.__file__
print(json.dumps([c.source_key(), c.source_key(everything=True)]))
"""


def _keys(site: Path) -> list[str]:
    r = subprocess.run([sys.executable, "-c", _PROBE, str(site)], capture_output=True, text=True, timeout=120,
                       cwd=site)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """twinlift/ as an installed wheel has it: generated/ and examples/ inside the package."""
    site = tmp_path_factory.mktemp("site")
    ignore = shutil.ignore_patterns("__pycache__")
    shutil.copytree(ROOT / "twinlift", site / "twinlift", ignore=ignore)
    shutil.copytree(ROOT / "generated", site / "twinlift" / "generated", ignore=ignore)
    shutil.copytree(ROOT / "examples", site / "twinlift" / "examples", ignore=ignore)
    return site


def _edited(wheel: Path, tmp_path: Path, edit) -> Path:
    site = tmp_path / "site"
    shutil.copytree(wheel, site)
    table = site / "twinlift" / "aero" / "data" / "uh60.yaml"
    table.write_text(edit(table.read_text()))
    return site


def test_an_installed_wheel_has_the_keys_of_the_source_tree(wheel):
    """Its extra modules (twinlift/generated/__init__.py, twinlift/examples/*.py) are data:
    editing an example does not recompile anything."""
    tree = _keys(ROOT)
    assert _keys(wheel) == tree
    example = next((wheel / "twinlift" / "examples").glob("*.py"))
    example.write_text(example.read_text() + "\n# edited\n")
    assert _keys(wheel) == tree


def _swap_first_two_entries(text: str) -> str:
    lines = text.splitlines(keepends=True)
    i, j = [k for k, ln in enumerate(lines) if re.match(r"^\w+:\s*\{", ln)][:2]
    lines[i], lines[j] = lines[j], lines[i]
    return "".join(lines)


def test_the_order_and_the_names_of_a_table_are_in_the_key_its_numbers_are_not(wheel, tmp_path):
    tree = _keys(ROOT)
    swapped = _keys(_edited(wheel, tmp_path / "a", _swap_first_two_entries))
    assert swapped[0] != tree[0] and swapped[1] != tree[1]
    added = _keys(_edited(wheel, tmp_path / "b", lambda t: t + 'extra_coefficient: {value: 1.0, unit: "-", '
                                                                   'source: "a test"}\n'))
    assert added[0] != tree[0] and added[0] != swapped[0]
    number = _keys(_edited(wheel, tmp_path / "c", lambda t: t.replace("value: 32.174", "value: 32.2", 1)))
    assert number == tree


def test_the_key_layouts_are_the_vectors_the_functions_take():
    """keys.layouts() against the owners of the layouts: its aerodynamic tables, in
    model.system.AERO's block order, are AERO's names; its signals entries are the Layouts of
    twinlift.signals; the parameters are the generated functions' order."""
    from twinlift import signals
    from twinlift.compiled import keys
    from twinlift.model import system
    lay = keys.layouts()
    aero = [n for block in ("uh60", "load", "bar", "ground") for n in lay[f"twinlift.aero.data/{block}.yaml"]]
    assert aero == system.AERO.names
    for name in ("AIR", "CARRIED", "COMMAND", "CTRL", "STEP_OUT"):
        assert lay[name]["names"] == getattr(signals, name).names
    assert lay["PARAMS"] == list(signals.PARAMS)
