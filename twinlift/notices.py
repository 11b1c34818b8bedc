"""The one channel between twinlift's long steps and whoever runs them.

- ``notice(text)``: a one-line notice on the logger "twinlift" (level WARNING), said once
  per process for each text: the compile cache's fallbacks and rebuilds, the pre-flight
  warnings of a mission. The command line prints them (twinlift.cli.common); a Python
  user sees them through logging.
- ``checkpoint()``: called between the steps of a long piece of work (a compile) so that
  an interrupt can stop it there. The command line installs its ``Signals.check``, which
  raises an interrupt whose exception CasADi swallowed while a graph was built (CasADi's
  argument conversion catches exceptions raised inside it), so a Ctrl-C does not wait for
  the compile.
- ``waiting()``: called when a build has started its last compiler and only waits (the
  command line imports the results' writers meanwhile: cli.common.Preload).

``hooked(checkpoint=..., waiting=...)`` installs hooks for a block and puts the previous
ones back after it; nothing else rebinds them. With no hook installed both calls do nothing.
"""

from __future__ import annotations

import contextlib
import logging
from typing import Callable

#: the logger of every notice (handlers: twinlift.cli.common for the command line)
LOGGER = logging.getLogger("twinlift")

_SAID: set = set()
_hooks: dict[str, Callable[[], None] | None] = {"checkpoint": None, "waiting": None}


def notice(text: str) -> None:
    """A one-line notice (logging, logger "twinlift"), once per process for each text."""
    if text not in _SAID:
        _SAID.add(text)
        LOGGER.warning(text)


def info(text: str) -> None:
    """A line of progress (logger "twinlift", level INFO: the command line prints it)."""
    LOGGER.info(text)


def checkpoint() -> None:
    """Where long work may be stopped: the installed checkpoint hook, if any (it raises)."""
    hook = _hooks["checkpoint"]
    if hook is not None:
        hook()


def waiting() -> None:
    """A build only waits for its compilers from now on: the installed waiting hook, if any."""
    hook = _hooks["waiting"]
    if hook is not None:
        hook()


def installed(name: str) -> Callable[[], None] | None:
    """The hook installed as `name` ("checkpoint" or "waiting"), or None."""
    return _hooks[name]


@contextlib.contextmanager
def hooked(checkpoint: Callable[[], None] | None = None, waiting: Callable[[], None] | None = None):
    """Install the given hooks (None: keep the one installed) for the block; the ones they
    replaced are put back after it, whatever happens."""
    given = {k: v for k, v in (("checkpoint", checkpoint), ("waiting", waiting)) if v is not None}
    previous = {k: _hooks[k] for k in given}
    _hooks.update(given)
    try:
        yield
    finally:
        _hooks.update(previous)
