"""The compiler of the compile cache: C from CasADi functions, gcc in parallel, build
folders, the build locks.

Recipe (docs/performance.md): each SX part (an MX function of SX calls is first expanded to
one SX function with common subexpressions eliminated: ``prepared``) is written as C by
CasADi and built with ``-O1 -march=native -ffp-contract=off``: straight-line code gains
nothing measurable from -O2/-O3 but takes twice as long to compile; no fused
multiply-adds, so the compiled code does the IEEE operations of CasADi's VM.
TWINLIFT_CFLAGS (space-separated) replaces the optimisation flags; a compiler that rejects
-march=native gets the portable flags.

A function may be built in parts (:class:`Parts`): SX functions compiled as separate
translation units in parallel (one compiler per core, TWINLIFT_COMPILE_JOBS), joined by a
small MX function that calls them (its C calls theirs), all linked into one library.

``build_library`` builds in a temporary folder ``.build-XXXX`` inside the cache (with an
``.owner`` file naming the process; folders of killed processes are removed by the next
build, ``clear_stale_builds``). Compilers run in their own session with TMPDIR set to the
build folder; an error or an interrupt ends their process groups and removes the folder.
The library and then its record are moved in with os.replace (keys.install). A build holds
an advisory lock on ``<lib>.lock`` (fcntl.flock, POSIX; ``build_lock``): processes that
need the same library at once compile it once. Between its steps a build calls
twinlift.notices.checkpoint() (an interrupt may stop it there) and, once only compilers
run, twinlift.notices.waiting().
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import casadi as ca

from .. import notices
from .keys import install

#: optimisation flags (TWINLIFT_CFLAGS overrides them); PORTABLE_OPT is the fallback
DEFAULT_OPT = ("-O1", "-march=native", "-ffp-contract=off")
PORTABLE_OPT = ("-O1", "-ffp-contract=off")
LINK = ("-fPIC", "-shared")
FLAGS = (*DEFAULT_OPT, *LINK)
PORTABLE_FLAGS = (*PORTABLE_OPT, *LINK)
#: the first tier of a tiered compile (the default flags follow in the background)
TIER0_FLAGS = ("-O0", "-ffp-contract=off", *LINK)
#: what is done to f before its C is generated, and how parts are joined (in the key)
RECIPE = "expand-cse-parts-2"
#: an MX function is expanded only if its SX form has at most this many operations
EXPAND_LIMIT = 1_500_000


@dataclass
class Parts:
    """A function built from SX parts: ``glue(callables)`` makes the MX function that calls
    them; each part is compiled on its own (in parallel) and all are linked together.

    parts: the part Functions, or zero-argument callables that build them (a cold compile
    then builds the next part while the compiler works on the previous one)."""

    parts: list
    glue: Callable

    def functions(self) -> list:
        return [p() if callable(p) and not isinstance(p, ca.Function) else p for p in self.parts]


def compiler() -> str | None:
    """The C compiler to use ($CC, cc, gcc or clang on PATH), or None (also with TWINLIFT_JIT=0)."""
    if os.environ.get("TWINLIFT_JIT", "1") == "0":
        return None
    for cc in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


def default_flags() -> tuple:
    """FLAGS, or TWINLIFT_CFLAGS (space-separated) with the link flags."""
    env = os.environ.get("TWINLIFT_CFLAGS")
    return (*env.split(), *LINK) if env is not None else FLAGS


def jobs() -> int:
    """Compilers run at once: TWINLIFT_COMPILE_JOBS, default one per core."""
    try:
        return max(1, int(os.environ.get("TWINLIFT_COMPILE_JOBS", "0")) or len(os.sched_getaffinity(0)))
    except (ValueError, AttributeError):
        return max(1, os.cpu_count() or 1)


def _sx_size(f: ca.Function, memo: dict, limit: int) -> int:
    """Operations of f once expanded to SX (stops counting past `limit`); -1 if some call
    cannot be expanded (externals, maps, ...)."""
    if f.is_a("SXFunction"):
        return f.n_instructions()
    if not f.is_a("MXFunction"):
        return -1
    key = (f.name(), f.n_instructions(), f.nnz_in(), f.nnz_out())
    if key in memo:
        return memo[key]
    total = 0
    for k in range(f.n_instructions()):
        if f.instruction_id(k) == ca.OP_CALL:
            g = f.instruction_MX(k).which_function()
            n = _sx_size(g, memo, limit)
            if n < 0:
                memo[key] = -1
                return -1
            total += n
        else:
            total += 1
        if total > limit:
            break
    memo[key] = total
    return total


def prepared(f: ca.Function) -> ca.Function:
    """The function whose C is generated: an SX function, or an MX function of SX calls
    expanded to one, with common subexpressions eliminated (same inputs, outputs and
    values); anything else as it is."""
    if f.is_a("SXFunction"):
        ins = f.sx_in()
        return ca.Function(f.name(), ins, f.call(ins), f.name_in(), f.name_out(), {"cse": True})
    if not f.is_a("MXFunction"):
        return f
    n = _sx_size(f, {}, EXPAND_LIMIT)
    if n < 0 or n > EXPAND_LIMIT:
        return f
    try:
        e = f.expand()
        ins = e.sx_in()
        return ca.Function(f.name(), ins, e.call(ins), f.name_in(), f.name_out(), {"cse": True})
    except RuntimeError:  # something CasADi cannot expand: generate f as it is
        return f


class _Jobs:
    """Compiler processes, each in its own process group, ended together on any error."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.running: list = []

    def start(self, cmd: list) -> None:
        env = dict(os.environ, TMPDIR=str(self.tmp))
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env,
                             start_new_session=True)
        self.running.append((p, cmd))

    def wait(self, limit: int | None = None) -> None:
        """Wait until at most `limit` processes run (None: all finished); a failure raises."""
        while self.running and (limit is None or len(self.running) > limit):
            notices.checkpoint()
            p, cmd = self.running[0]
            _, err = p.communicate()  # an interrupt here leaves p in self.running, for end()
            self.running.pop(0)
            if p.returncode != 0:
                raise subprocess.CalledProcessError(p.returncode, cmd, stderr=err)

    def end(self) -> None:
        for p, _ in list(self.running):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
        self.running = []


def compile_objects(cc: str, flags: tuple, sources, tmp: Path, meanwhile=None) -> list[Path]:
    """Object files of the C sources, compiled in parallel (one process per core).

    sources: paths, or callables that write a source and return its path (called one at a
    time, each while the compiler works on the earlier ones); meanwhile: other work of
    this process, done once the first compiler has started."""
    opt = [fl for fl in flags if fl not in ("-shared",)]
    made: list[Path] = []
    jobs_ = _Jobs(tmp)

    def start(src: Path, flagset) -> None:
        jobs_.wait(jobs() - 1)
        prefix = f"-DCASADI_CODEGEN_PREFIX -DCODEGEN_PREFIX={src.stem}_"
        jobs_.start([cc, *flagset, "-pipe", *prefix.split(), "-c", str(src), "-o", str(src.with_suffix(".o"))])

    try:
        try:
            for src in sources:
                src = src() if callable(src) else src
                made.append(src)
                start(src, opt)
                if meanwhile is not None:
                    meanwhile()
            notices.waiting()
            jobs_.wait()
        except subprocess.CalledProcessError:
            portable = [fl for fl in opt if not fl.endswith("=native")]
            if len(portable) == len(opt):
                raise
            jobs_.end()  # the compiler does not know -march=native: the portable build
            for src in made:
                start(src, portable)
            jobs_.wait()
    finally:
        jobs_.end()
    return [src.with_suffix(".o") for src in made]


def codegen(f: ca.Function, folder: Path, stem: str) -> Path:
    gen = ca.CodeGenerator(f"{stem}.c", {"with_header": False})
    gen.add(f)
    gen.generate(str(folder) + os.sep)
    return folder / f"{stem}.c"


def link(cc: str, objs: list[Path], out: Path, tmp: Path) -> None:
    jobs_ = _Jobs(tmp)
    try:
        jobs_.start([cc, "-shared", "-Wl,-Bsymbolic", *map(str, objs), "-o", str(out), "-lm"])
        jobs_.wait()
    finally:
        jobs_.end()


def clear_stale_builds(folder: Path) -> None:
    """Remove build folders left by a process that was killed (SIGKILL) while compiling:
    each has an .owner file with its process id."""
    for d in folder.glob(".build-*"):
        try:
            pid = int((d / ".owner").read_text().split()[0])
        except (OSError, ValueError, IndexError):
            continue
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(d, ignore_errors=True)
        except PermissionError:
            pass


def build_library(built, name: str, cc: str, flags: tuple, lib: Path, key: str, expand: bool = True,
                  then: Callable[[list[Path]], int | None] | None = None, meanwhile=None) -> int | None:
    """Generate, compile and link `built` (a Function or Parts) into lib, with its record.
    meanwhile: work done while the first compiler runs (compile_cached).

    then(sources): called with the C sources once lib is installed, before the build folder
    goes (the tiered compile moves them to a background build of their own); what it
    returns is returned (the background's process id)."""
    lib.parent.mkdir(parents=True, exist_ok=True)
    clear_stale_builds(lib.parent)
    with tempfile.TemporaryDirectory(dir=lib.parent, prefix=".build-") as tmp_s:
        tmp = Path(tmp_s)
        (tmp / ".owner").write_text(f"{os.getpid()}\n")
        sources: list[Path] = []
        if isinstance(built, Parts):
            part_fns = []

            def writer(part):
                def write():
                    notices.checkpoint()
                    f = part() if callable(part) and not isinstance(part, ca.Function) else part
                    f = prepared(f) if expand else f
                    notices.checkpoint()
                    part_fns.append(f)
                    sources.append(codegen(f, tmp, f.name()))
                    return sources[-1]
                return write
            objs = compile_objects(cc, flags, [writer(p) for p in built.parts], tmp, meanwhile)
            # the glue calls the parts as externals: each part linked alone, loaded for its
            # signature, then everything linked into one library
            exts = []
            for p, obj in zip(part_fns, objs):
                so = obj.with_suffix(".so")
                link(cc, [obj], so, tmp)
                exts.append(ca.external(p.name(), str(so)))
            top = built.glue(exts)
            if top.name() != name:
                raise ValueError(f"glue made {top.name()!r}, expected {name!r}")
            glue_src = codegen(top, tmp, f"{name}_glue")
            sources.append(glue_src)
            objs += compile_objects(cc, flags, [glue_src], tmp)
        else:
            f = prepared(built) if expand else built
            sources.append(codegen(f, tmp, name))
            objs = compile_objects(cc, flags, sources, tmp, meanwhile)
        out = tmp / lib.name
        link(cc, objs, out, tmp)
        install_library(out, lib, name, key, flags)  # atomic: a half-written library is never picked up
        if then is not None:
            return then(sources)
    return None


def install_library(out: Path, lib: Path, name: str, key: str, flags: tuple) -> None:
    install(out, lib, name, key, casadi=ca.__version__, flags=list(flags), written=time.time())


def open_lock(lib: Path) -> int | None:
    """A descriptor of lib's lock file (created if missing), or None if the cache cannot hold one."""
    try:
        return os.open(lib.with_name(lib.name + ".lock"), os.O_RDWR | os.O_CREAT, 0o644)
    except OSError:
        return None


def lock_busy(lib: Path) -> bool:
    """True if some process holds lib's build lock now."""
    import fcntl  # POSIX (Linux, macOS): twinlift runs there only (README)
    fd = open_lock(lib)
    if fd is None:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return False
    except BlockingIOError:
        return True
    finally:
        os.close(fd)


@contextlib.contextmanager
def build_lock(lib: Path):
    """Hold the advisory lock of lib's build (``<lib>.lock``, left in the cache: removing a
    lock file another process may hold would let a third one build beside it). Waiting polls
    the lock and calls notices.checkpoint(), so an interrupt is not held up by another process's
    compile. A cache that cannot hold a lock file builds unlocked."""
    import fcntl  # POSIX (Linux, macOS): twinlift runs there only (README)
    lib.parent.mkdir(parents=True, exist_ok=True)
    fd = open_lock(lib)
    if fd is None:
        yield
        return
    try:
        waited = False
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if not waited:
                    waited = True
                    notices.info(f"twinlift: waiting for another process compiling {lib.name}")
                notices.checkpoint()
                time.sleep(0.05)
        yield
    finally:
        os.close(fd)  # releases the lock


