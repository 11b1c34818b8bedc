"""The package's shape: its import graph has no cycle, docs/architecture.md names the modules
that exist (all of them), the flat layout's documented import paths still give the modules
that do their jobs now, and `import twinlift` stays light.

The graph is read from the sources with ast, module-level and function-level imports alike
(an import inside a function is a dependency all the same: it fails, or loops, the first
time that function runs). ``from pkg import name`` counts as an import of the submodule
pkg.name when there is one, else of pkg.
"""

from __future__ import annotations

import ast
import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "twinlift"
ARCHITECTURE = ROOT / "docs" / "architecture.md"


def module_files(package: Path) -> dict[str, Path]:
    """{dotted name: file} of every module of a package folder (packages by __init__.py)."""
    out = {}
    for f in sorted(package.rglob("*.py")):
        parts = list(f.relative_to(package.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


def import_graph(package: Path) -> dict[str, set[str]]:
    """{module: the package's modules it imports}, module- and function-level imports."""
    mods = module_files(package)

    def known(name: str) -> str | None:  # the longest prefix of name that is a module here
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    graph: dict[str, set[str]] = {m: set() for m in mods}
    for mod, path in mods.items():
        is_pkg = path.name == "__init__.py"
        here = mod.split(".") if is_pkg else mod.split(".")[:-1]  # the package relative imports start in
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [known(a.name) for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = here[:len(here) - node.level + 1]
                    src = ".".join(base + ([node.module] if node.module else []))
                else:
                    src = node.module or ""
                targets = [known(f"{src}.{a.name}") if f"{src}.{a.name}" in mods else known(src)
                           for a in node.names]
            graph[mod].update(t for t in targets if t is not None and t != mod)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan, iterative)."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = 0
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            v, children = work[-1]
            for w in children:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
    return out


# ---------------------------------------------------------------- the graph reader itself

def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        f = tmp_path / "pkg" / rel
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
    return tmp_path / "pkg"


def test_the_graph_sees_function_level_and_from_package_imports(tmp_path):
    """A planted cycle through a function-level `from .. import name` (name a submodule) and
    a module-level `from .sub import x` is found; `from . import attribute` of a package
    counts as the package; without the function-level import there is no cycle."""
    pkg = _package(tmp_path, {
        "__init__.py": "from .errors import Oops\n",
        "errors.py": "class Oops(Exception):\n    pass\n",
        "a/__init__.py": "",
        "a/one.py": "from .two import f\n",
        "a/two.py": "def f():\n    from .. import b\n    return b\n",
        "b.py": "import pkg.a.one\nfrom . import Oops\n",
    })
    g = import_graph(pkg)
    assert g["pkg.a.two"] == {"pkg.b"} and g["pkg.b"] == {"pkg.a.one", "pkg"} and g["pkg"] == {"pkg.errors"}
    assert cycles(g) == [["pkg.a.one", "pkg.a.two", "pkg.b"]]
    (pkg / "a" / "two.py").write_text("def f():\n    return 1\n")
    assert cycles(import_graph(pkg)) == []


# ---------------------------------------------------------------- twinlift's graph

def test_no_import_cycle_in_twinlift():
    g = import_graph(PACKAGE)
    assert len(g) > 60 and "twinlift.flight.simulate" in g["twinlift.flight.mission"]  # the graph was read
    found = cycles(g)
    assert not found, "import cycles (function-level imports included): " + "; ".join(
        " <-> ".join(c) for c in found)


def test_the_runtime_does_not_import_modeling_or_sympy():
    g = import_graph(PACKAGE)
    for mod, path in module_files(PACKAGE).items():
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else []
            assert not any(n.split(".")[0] in ("sympy", "modeling") for n in names), mod
    assert g  # (the loop above ran over the package)


# ---------------------------------------------------------------- docs/architecture.md

def _doc_paths(text: str) -> set[str]:
    return set(re.findall(r"`(twinlift/[\w/]+\.py)`", text))


def test_architecture_names_every_module_and_only_modules_that_exist():
    text = ARCHITECTURE.read_text()
    named = _doc_paths(text)
    files = {f.relative_to(ROOT).as_posix() for f in module_files(PACKAGE).values()}
    assert not named - files, f"docs/architecture.md names modules that do not exist: {sorted(named - files)}"
    assert not files - named, f"modules docs/architecture.md does not name: {sorted(files - named)}"


def test_architecture_dotted_names_exist():
    """Every `twinlift.x.y` the page quotes is a module, or a name a module has."""
    text = ARCHITECTURE.read_text()
    dotted = set(re.findall(r"`(twinlift(?:\.\w+)+)", text))
    assert dotted
    missing = []
    for name in sorted(dotted):
        parts = name.split(".")
        for k in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:k]))
                break
            except ModuleNotFoundError:
                continue
        for attr in parts[k:]:
            if not hasattr(obj, attr):
                missing.append(name)
                break
            obj = getattr(obj, attr)
    assert not missing, f"docs/architecture.md quotes names that do not exist: {missing}"


# ---------------------------------------------------------------- the flat layout's names

def test_legacy_names_are_the_new_modules():
    from twinlift import _legacy
    assert _legacy.OLD_NAMES
    for old, new in _legacy.OLD_NAMES.items():
        mod = importlib.import_module(old)
        assert mod is importlib.import_module(new), old
        assert mod.__name__ == new and mod.__spec__.name == new, old   # its own identity, untouched
        leaf = old.rpartition(".")[2]
        scope: dict = {}
        exec(f"from twinlift import {leaf} as m", scope)
        assert scope["m"] is mod, old


def test_legacy_names_are_no_files_and_no_others_are_kept():
    from twinlift import _legacy
    top = {f.stem for f in PACKAGE.glob("*.py")} | {d.name for d in PACKAGE.iterdir() if (d / "__init__.py").is_file()}
    assert not {old.rpartition(".")[2] for old in _legacy.OLD_NAMES} & top  # no shim files
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("twinlift.integrators")  # an old name no document used


def test_import_twinlift_stays_light():
    """`import twinlift` (what every command-line tool does first) loads no numerical
    library and none of the package's modules beyond the error family, the version and the
    finder of the old names."""
    code = ("import sys, twinlift; print(sorted(m for m in sys.modules if m.startswith('twinlift'))); "
            "print([m for m in ('numpy', 'casadi', 'pandas', 'scipy', 'matplotlib') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT).stdout
    mods, heavy = out.splitlines()
    assert mods == str(["twinlift", "twinlift._early", "twinlift._legacy", "twinlift.errors", "twinlift.version"]), mods
    assert heavy == "[]"


def test_one_mode_class_in_twinlift():
    """Issue 26: one helicopter's modes and the twin-lift system's are one class (ast: one
    `class Mode` in twinlift/, in linear/modal.py)."""
    where = [f.relative_to(ROOT).as_posix() for f in sorted(PACKAGE.rglob("*.py"))
             for node in ast.walk(ast.parse(f.read_text(), str(f)))
             if isinstance(node, ast.ClassDef) and node.name == "Mode"]
    assert where == ["twinlift/linear/modal.py"], where


# ---------------------------------------------------------------- what an install holds and runs

def _pyproject() -> dict:
    tomllib = pytest.importorskip("tomllib", reason="tomllib is Python 3.11+")
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_every_package_folder_is_shipped():
    """pyproject.toml lists packages by hand: a subpackage missing there is missing from an
    installed wheel (and only the installed-package check of CI would notice)."""
    listed = set(_pyproject()["tool"]["setuptools"]["packages"])
    folders = {".".join(d.relative_to(ROOT).parts) for d in PACKAGE.rglob("*")
               if d.is_dir() and (d / "__init__.py").is_file()}
    assert folders - listed == set()


def test_every_console_script_takes_version_and_python_m_twinlift_knows_them(capsys):
    """Each entry point of [project.scripts] is a tool of twinlift.cli.TOOLS (what `python -m
    twinlift` lists and dispatches), and `--version` prints its name and the versions."""
    from twinlift import __version__
    from twinlift.cli import TOOLS
    scripts = _pyproject()["project"]["scripts"]
    assert {f"twinlift-{k}": f"{mod}:main" for k, (mod, _) in TOOLS.items()} == scripts
    for script, target in scripts.items():
        mod, _, fn = target.partition(":")
        with pytest.raises(SystemExit) as done:
            rc = getattr(importlib.import_module(mod), fn)(["--version"])
            raise SystemExit(rc)   # a tool that catches argparse's exit returns the status
        assert done.value.code in (0, None), script
        out = capsys.readouterr().out
        assert out.startswith(f"{script} (twinlift {__version__}, CasADi "), (script, out)


def test_python_m_twinlift_lists_and_dispatches():
    run = [sys.executable, "-m", "twinlift"]
    listing = subprocess.run(run, capture_output=True, text=True, cwd=ROOT, timeout=60)
    from twinlift.cli import TOOLS
    assert listing.returncode == 0 and all(f"  {t} " in listing.stdout for t in TOOLS)
    eq = subprocess.run([*run, "equations"], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert eq.returncode == 0 and eq.stdout.startswith("kinematics ")   # the tool's own listing
    bad = subprocess.run([*run, "simm"], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "did you mean 'sim'?" in bad.stderr
