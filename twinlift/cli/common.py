"""What every twinlift command does the same way: errors to exit codes, notices, signals.

An error twinlift raises on purpose (twinlift.errors.TwinliftError) is printed as its one
line and ends the command with its exit code; anything else is an internal error (exit
status 1, one line; --debug shows the traceback). numpy's floating-point warnings are
silenced (twinlift checks its results itself); twinlift's notices (logger "twinlift")
are printed as one line each.
"""

from __future__ import annotations

import logging
import signal
import sys
import threading
import warnings

from .. import notices
from ..errors import EXIT_INTERNAL, Interrupted, OutputError, TwinliftError, one_line


class _Notice(logging.Handler):
    def __init__(self, prog: str):
        super().__init__(logging.INFO)
        self.prog = prog

    def emit(self, record) -> None:
        try:
            msg = one_line(record.getMessage()).removeprefix("twinlift: ")
            kind = "notice"
            if msg.startswith("warning: "):  # a finding about the run, not about the tool
                kind, msg = "warning", msg.removeprefix("warning: ")
            sys.stderr.write(f"{self.prog}: {kind}: {msg}\n")
        except (AttributeError, ValueError, OSError):
            pass


def _say(text: str) -> None:
    try:
        print(text, file=sys.stderr)
    except (AttributeError, ValueError, OSError):
        pass


class Signals:
    """SIGINT/SIGTERM as exceptions (Interrupted) until flying() is called, then as a flag
    that the flight checks between chunks (stop()); leaving the block puts the old handlers
    back. Only the first signal is raised: a second one while the first is being handled
    (cleaning up the output folder, ending the compilers) is ignored."""

    def __init__(self):
        self.reason = None
        self.code = 0
        self.pending = None   # the signal whose Interrupted was raised before flying()
        self._old = {}

    def __enter__(self):
        self._hooks = notices.hooked(checkpoint=self.check)
        self._hooks.__enter__()
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.getsignal(sig)
                signal.signal(sig, self._raise)
        return self

    def _raise(self, signum, frame):
        if self.pending:   # a second signal while the first one's exception is handled
            return
        name = "SIGTERM" if signum == signal.SIGTERM else "SIGINT"
        self.pending = name
        raise Interrupted(f"interrupted by {name}", name)

    def flying(self) -> None:
        """From now on an interrupt stops the flight at the next chunk and keeps what was flown.

        A signal that came during the set-up but whose exception did not arrive here (CasADi
        turns an exception raised inside its own calls into a RuntimeError, which a fallback
        may take for a failure of its own) is raised now: the run stops before flying."""
        self.check()
        if not self._old:
            return

        def flag(signum, frame):
            self.reason = "interrupted by " + ("SIGINT" if signum == signal.SIGINT else "SIGTERM")
            self.code = 130 if signum == signal.SIGINT else 143
        for sig in self._old:
            signal.signal(sig, flag)

    def check(self) -> None:
        """Raise the Interrupted of a signal whose exception was swallowed (see flying());
        the compile calls it between its steps (twinlift.notices.checkpoint)."""
        if self.pending and not self.reason:
            raise Interrupted(f"interrupted by {self.pending}", self.pending)

    def stop(self):
        return self.reason

    def __exit__(self, *exc):
        self._hooks.__exit__(None, None, None)
        for sig, h in self._old.items():
            signal.signal(sig, h if h is not None else signal.SIG_DFL)


class Preload:
    """Imports `modules` in a thread while a cold compile leaves the main thread waiting
    for the compiler (twinlift.notices.waiting): the results' writers need pandas and
    matplotlib, about 1 s of imports. Started only then: beside the trim or the graph
    building it would only compete for the interpreter. join() before forking
    (results.CsvWriter): a fork while a thread holds an import lock could leave the child
    stuck. An import that fails here is tried again, and reported, where it is used."""

    def __init__(self, modules):
        self.modules = tuple(modules)
        self.thread = None

    def __enter__(self):
        self._hooks = notices.hooked(waiting=self.start)
        self._hooks.__enter__()
        return self

    def __exit__(self, *exc):
        self._hooks.__exit__(None, None, None)
        self.join()
        return False

    def start(self) -> None:
        if self.thread is None:
            self.thread = threading.Thread(target=self._load, name="twinlift-preload", daemon=True)
            self.thread.start()

    def join(self) -> None:
        if self.thread is not None:
            self.thread.join()

    def _load(self) -> None:
        import importlib
        for name in self.modules:
            try:
                importlib.import_module(name)
            except Exception:  # noqa: BLE001 - the real import reports it
                pass


class _StdoutFailed(OutputError):
    """stdout cannot take the command's output (a full disk, /dev/full, a closed pipe)."""


class _GuardedStdout:
    """sys.stdout while a command runs: a failing write or flush becomes one _StdoutFailed
    (an OutputError, exit 5) instead of an OSError from anywhere (issue 27: `> /dev/full`
    gave "internal error: OSError" after the results were written)."""

    def __init__(self, real):
        self.real = real

    def _fail(self, exc: OSError):
        from ..io.results import os_cause
        if isinstance(exc, BrokenPipeError):
            raise exc
        raise _StdoutFailed(f"stdout: cannot write the output ({os_cause(exc)}); the files the command wrote are "
                            "complete") from None

    def write(self, text):
        try:
            return self.real.write(text)
        except OSError as exc:
            self._fail(exc)

    def flush(self):
        try:
            self.real.flush()
        except OSError as exc:
            self._fail(exc)

    def __getattr__(self, name):
        return getattr(self.real, name)


def _silence_stdout() -> None:
    """After stdout failed: point fd 1 at /dev/null, so that the interpreter's final flush
    of what is still buffered does not print a traceback at exit."""
    import os
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 1)
        os.close(fd)
        sys.stdout = open(os.devnull, "w")
    except OSError:
        pass


def run(prog: str, body, args, debug: bool = False) -> int:
    """Call body(args) and turn whatever it raises into one line and an exit status."""
    handler = _Notice(prog)
    log = logging.getLogger("twinlift")
    log.addHandler(handler)
    log.propagate = False
    real = sys.stdout
    guarded = real is not None and not isinstance(real, _GuardedStdout)
    if guarded:
        sys.stdout = _GuardedStdout(real)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            import numpy as np
            with np.errstate(all="ignore"):
                code = body(args)
        if sys.stdout is not None:
            sys.stdout.flush()   # the output's errors here, as one line, not at the interpreter's exit
        return code
    except _StdoutFailed as exc:
        _silence_stdout()
        _say(f"{prog}: {exc}")
        return exc.exit_code
    except TwinliftError as exc:
        if debug:
            import traceback
            traceback.print_exc()
        _say(f"{prog}: {exc}" if not hasattr(exc, "report") else exc.report(prog=prog))
        return exc.exit_code
    except KeyboardInterrupt:
        if debug:
            raise
        _say(f"{prog}: interrupted")
        return 130
    except BrokenPipeError:  # e.g. `twinlift-sim ... | head`
        _silence_stdout()
        return EXIT_INTERNAL
    except Exception as exc:  # last resort: one line, not a traceback
        if debug:
            raise
        text = " ".join(str(exc).split())
        _say(f"{prog}: internal error: {type(exc).__name__}: {text[:300]} (rerun with --debug)")
        return EXIT_INTERNAL
    finally:
        log.removeHandler(handler)
        if guarded and isinstance(sys.stdout, _GuardedStdout):
            sys.stdout = real


def standard_options(parser, prog: str) -> None:
    """The options every twinlift command has: --debug (tracebacks) and --version."""
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    parser.add_argument("--version", action="version", version=version_text(prog))


def version_text(prog: str) -> str:
    import casadi

    from ..version import __version__
    return f"{prog} (twinlift {__version__}, CasADi {casadi.__version__}, Python {sys.version.split()[0]})"
