"""The second tier of a tiered compile: the -O1 library built by a detached process.

``compile_cached(..., tiered=True)`` (twinlift.compiled.cache) flies a cold run on a quick
-O0 build and hands the same C sources to ``start``: they move to a build folder of their
own and a detached process (``python -m twinlift.compiled FOLDER``: its own session, nice
19, stdin/stdout/stderr closed) takes the -O1 library's lock, waits until the run that
started it has ended (at most BACKGROUND_DELAY_S: a notebook's process lives on), compiles
the sources one at a time (a core stays free), links, installs library and record, and
removes its folder (``main``); it gives up after BACKGROUND_TIMEOUT_S. The lock is taken
before the wait, so a run during the wait sees the build under way and does not restart it.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .build import build_lock, compile_objects, install_library, link
from .keys import verified

#: seconds after which a background build gives up (it normally takes 15-25 s)
BACKGROUND_TIMEOUT_S = 900
#: the background build starts when the run that started it ends, or after this many
#: seconds (a notebook's process lives on): the run keeps both cores meanwhile
BACKGROUND_DELAY_S = 10.0


def tiering() -> bool:
    """Whether compile_cached(..., tiered=True) may build -O0 first (TWINLIFT_TIERED, default 1)."""
    return os.environ.get("TWINLIFT_TIERED", "1") != "0" and os.environ.get("TWINLIFT_CFLAGS") is None


def start(sources: list[Path], name: str, cc: str, lib: Path, key: str, flags: tuple) -> int | None:
    """Move the C sources to a build folder of their own and start the detached process that
    compiles them into lib (``python -m twinlift.compiled``, ``main``); its process id, or None."""
    folder = Path(tempfile.mkdtemp(dir=lib.parent, prefix=".build-"))
    try:
        for src in sources:
            os.replace(src, folder / src.name)
        spec = {"name": name, "cc": cc, "lib": str(lib), "key": key, "flags": list(flags),
                "sources": [src.name for src in sources], "after_pid": os.getpid(),
                "delay_s": BACKGROUND_DELAY_S}
        (folder / "spec.json").write_text(json.dumps(spec))
        (folder / ".owner").write_text(f"{os.getpid()}\n")
        p = subprocess.Popen([sys.executable, "-m", "twinlift.compiled", str(folder)], stdin=subprocess.DEVNULL,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
                             close_fds=True, cwd=str(folder))
    except OSError:
        shutil.rmtree(folder, ignore_errors=True)
        return None
    (folder / ".owner").write_text(f"{p.pid}\n")
    return p.pid


def _wait_for_exit(pid: int, limit_s: float) -> None:
    """Return when process pid has ended, or after limit_s seconds."""
    end = time.monotonic() + limit_s
    while time.monotonic() < end:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        except PermissionError:
            pass
        time.sleep(0.1)


def main(folder: Path) -> int:
    """The detached build of a tiered compile: compile the sources in `folder` at their
    flags, niced and one at a time (a core stays free for the run that started it), under
    the library's lock; install the library; remove the folder. Exits quietly whatever
    happens (nobody reads its output): a failed build is retried by the next run."""
    try:
        os.nice(19)
    except OSError:
        pass
    def too_long(*_):
        raise TimeoutError(f"background build over {BACKGROUND_TIMEOUT_S} s")
    signal.signal(signal.SIGALRM, too_long)
    signal.alarm(BACKGROUND_TIMEOUT_S)
    os.environ["TWINLIFT_COMPILE_JOBS"] = "1"
    try:
        (folder / ".owner").write_text(f"{os.getpid()}\n")
        spec = json.loads((folder / "spec.json").read_text())
        lib = Path(spec["lib"])
        # the lock first: while this waits, a run that needs lib sees its build under way
        # and flies on the -O0 library, instead of taking the build for lost and restarting it
        with build_lock(lib):
            _wait_for_exit(int(spec["after_pid"]), float(spec["delay_s"]))
            if verified(lib, spec["name"], spec["key"]) is None:
                return 0  # another process built it meanwhile
            flags = tuple(spec["flags"])
            objs = compile_objects(spec["cc"], flags, [folder / n for n in spec["sources"]], folder)
            out = folder / lib.name
            link(spec["cc"], objs, out, folder)
            install_library(out, lib, spec["name"], spec["key"], flags)
        return 0
    except (OSError, ValueError, KeyError, TimeoutError, subprocess.CalledProcessError):
        return 1
    finally:
        shutil.rmtree(folder, ignore_errors=True)


