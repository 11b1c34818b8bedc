"""The import paths of twinlift's flat layout, kept where users have them.

Until the package was split by job (docs/architecture.md), every module sat in twinlift/
itself, and README.md, docs/ and the examples imported them as ``twinlift.params``,
``from twinlift import linearize`` and so on. Those names still work: each is an alias
of the module that now does that job, the same module object (``twinlift.params is
twinlift.model.params``), so state set through one name (a monkeypatch, a cache) is seen
through the other. Only the documented names are kept; new code imports the new paths.

The aliases are made by a finder on ``sys.meta_path`` (installed by twinlift/__init__.py;
it imports nothing until an old name is imported), not by files at the top of the
package: the layout shows only the modules that exist.
"""

from __future__ import annotations

import importlib
import sys
from importlib.machinery import ModuleSpec

#: old dotted name -> the module that does its job now
OLD_NAMES = {
    "twinlift.atmosphere": "twinlift.air.atmosphere",
    "twinlift.commands": "twinlift.control.commands",
    "twinlift.configuration": "twinlift.model.geometry",
    "twinlift.controller": "twinlift.control.feedback",
    "twinlift.linearize": "twinlift.linear.single",
    "twinlift.mission": "twinlift.flight.mission",
    "twinlift.modes": "twinlift.linear.modal",
    "twinlift.outdir": "twinlift.io.outdir",
    "twinlift.params": "twinlift.model.params",
    "twinlift.plots": "twinlift.io.plots",
    "twinlift.references": "twinlift.analysis.references",
    "twinlift.results": "twinlift.io.results",
    "twinlift.routes": "twinlift.control.routes",
    "twinlift.sas": "twinlift.control.sas",
    "twinlift.sas_gains": "twinlift.control.sas_gains",
    "twinlift.scorecard": "twinlift.analysis.scorecard",
    "twinlift.simulate": "twinlift.flight.simulate",
    "twinlift.system": "twinlift.model.system",
    "twinlift.trim": "twinlift.flight.trim",
    "twinlift.trim_single": "twinlift.flight.trim_single",
    "twinlift.view": "twinlift.io.view",
}


class _Alias:
    """Loads an old name as the module that now has its job (the same object)."""

    def __init__(self, target: str):
        self.target = target
        self.spec = None

    def create_module(self, spec):
        module = importlib.import_module(self.target)
        self.spec = module.__spec__
        return module

    def exec_module(self, module):
        # the import system has just given the module the alias' spec: give it back its own
        # (its __name__, __file__ and __loader__ are left as they were)
        module.__spec__ = self.spec


class _Finder:
    """Finds the old names of OLD_NAMES (and nothing else)."""

    def find_spec(self, fullname, path=None, target=None):
        new = OLD_NAMES.get(fullname)
        if new is None:
            return None
        return ModuleSpec(fullname, _Alias(new))


def install() -> None:
    """Put the finder on sys.meta_path (once), after the finders of real files."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())
