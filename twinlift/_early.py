"""Ctrl-C (or SIGTERM) in the first moments of a command-line tool, before its main() has
installed the tools' signal handling (twinlift.cli.common): one line and exit 130/143 instead
of a KeyboardInterrupt traceback from whatever module was being imported (issue 27 item 16).

Installed by `import twinlift` only when the program is one of twinlift's console scripts
(sys.argv[0] named twinlift-*): a notebook, a test runner or a user's script keeps Python's
own handling. Nothing has been written at that point, so exiting at once loses nothing;
the tools' own handlers replace this one as soon as their main() runs."""

from __future__ import annotations

import os
import signal
import sys
import threading


def _stop(signum, frame) -> None:  # noqa: ARG001 - a signal handler's signature
    prog = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "twinlift"
    name = "SIGTERM" if signum == signal.SIGTERM else "SIGINT"
    try:
        os.write(2, f"{prog}: interrupted by {name}\n".encode())
    finally:
        os._exit(143 if signum == signal.SIGTERM else 130)


def install() -> bool:
    """Install _stop for SIGINT and SIGTERM if this process is a twinlift console script whose
    handlers are still Python's defaults; returns whether it did."""
    prog = os.path.basename(sys.argv[0]) if getattr(sys, "argv", None) and sys.argv[0] else ""
    if not prog.startswith("twinlift-") or threading.current_thread() is not threading.main_thread():
        return False
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler \
            or signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        return False
    signal.signal(signal.SIGINT, _stop)
    signal.signal(signal.SIGTERM, _stop)
    return True


install()
