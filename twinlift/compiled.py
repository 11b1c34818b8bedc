"""Compile CasADi functions to C, with a self-checking on-disk cache, falling back to CasADi's VM.

``compile_cached(name, recipe_key, build)`` returns a loaded ``casadi.external`` for the
function ``build()`` would make, without building it when the cache holds it: the key is
what determines the function (``recipe_key``: its options and the plant's structure, never
numbers, which are inputs) with a hash of the sources that build it (``source_key()``), the
CasADi version, the compiler and its flags. ``compile_function(f)`` does the same keyed on
f's serialization. With no C compiler (or TWINLIFT_JIT=0) the function runs in CasADi's
virtual machine (same results, several times slower), and twinlift says so once.

A function may be built in parts (:class:`Parts`): SX functions compiled as separate
translation units in parallel (one compiler per core), joined by a small MX function that
calls them (its C calls theirs), all linked into one library. The closed-loop step is two
parts, the control law and the plant step, of about the same size: on 2 cores its cold
compile takes half the time of one file, and little is lost, as the two share few
subexpressions (docs/performance.md).

Recipe (docs/performance.md): each SX part (an MX function of SX calls is first expanded to
one SX function with common subexpressions eliminated) is written as C by CasADi and built
with ``-O1 -march=native -ffp-contract=off``: straight-line code gains nothing measurable
from -O2/-O3 but takes twice as long to compile; no fused multiply-adds, so the compiled
code does the IEEE operations of CasADi's VM. TWINLIFT_CFLAGS (space-separated) replaces
the optimisation flags; a compiler that rejects -march=native gets the portable flags.

The cache ($TWINLIFT_CACHE, default ~/.cache/twinlift) is trusted only after a check: each
library has a record (``<lib>.json``: its name, key, size and sha256, written after the
library); a library whose record is missing or does not match (truncated, garbled, empty,
another function's) is rebuilt with a one-line notice instead of being loaded (loading a
truncated library crashes the process). Compilers run in their own process group with
their own temporary folder; an interrupt ends the group and removes the folder. A build
holds an advisory lock on ``<lib>.lock`` (fcntl.flock), so processes that need the same
library at once (test workers, campaign workers, two terminals) compile it once: the others
wait for the lock, then load what the first built.

Tiered compile (``compile_cached(..., tiered=True)``: a single run, not a campaign): on a
cache miss the library is first built at -O0 (a quarter of the -O1 compile time; the flight
about 1.7x slower), used at once, and the same C sources are then compiled at the default
flags by a detached background process (``python -m twinlift.compiled``: niced, one
compiler at a time, under the library's lock) that installs the library for the next runs
and removes its build folder. TWINLIFT_TIERED=0, explicit flags or TWINLIFT_CFLAGS turn it
off. Both tiers do the same IEEE operations (no fused multiply-adds), so their results agree.

``compile_cached(..., meanwhile=fn)``: the caller's own work (the trim) done once the first
compiler has started, so that its time hides in the compile's; called once in any case.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import logging
import os
import platform
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import casadi as ca

from .errors import InstallationError

LOG_NOTICE = logging.getLogger("twinlift")


def _no_checkpoint() -> None:
    return None


#: called between the steps of a build: the command line's Signals.check, which raises an
#: interrupt whose exception CasADi swallowed while the graph was built (its argument
#: conversion catches exceptions raised inside it), so a Ctrl-C does not wait for the compile
checkpoint: Callable[[], None] = _no_checkpoint
#: called when a build has started its last compiler and only waits (the command line
#: imports the writers' modules meanwhile: cli.common.Preload)
waiting: Callable[[], None] = _no_checkpoint

#: optimisation flags (TWINLIFT_CFLAGS overrides them); PORTABLE_OPT is the fallback
DEFAULT_OPT = ("-O1", "-march=native", "-ffp-contract=off")
PORTABLE_OPT = ("-O1", "-ffp-contract=off")
LINK = ("-fPIC", "-shared")
FLAGS = (*DEFAULT_OPT, *LINK)
PORTABLE_FLAGS = (*PORTABLE_OPT, *LINK)
#: the first tier of a tiered compile (the default flags follow in the background)
TIER0_FLAGS = ("-O0", "-ffp-contract=off", *LINK)
#: seconds after which a background build gives up (it normally takes 15-25 s)
BACKGROUND_TIMEOUT_S = 900
#: the background build starts when the run that started it ends, or after this many
#: seconds (a notebook's process lives on): the run keeps both cores meanwhile
BACKGROUND_DELAY_S = 10.0
#: what is done to f before its C is generated, and how parts are joined (in the key)
RECIPE = "expand-cse-parts-2"
#: an MX function is expanded only if its SX form has at most this many operations
EXPAND_LIMIT = 1_500_000


@dataclass
class CompileLog:
    """What this module did in this process (read by the benchmark and the tests)."""

    hits: list = field(default_factory=list)       # (name, seconds to check + load)
    misses: list = field(default_factory=list)     # (name, seconds to generate + compile)
    fallbacks: list = field(default_factory=list)  # (name, reason)
    rebuilt: list = field(default_factory=list)    # (name, why the cached entry was refused)
    tier0: list = field(default_factory=list)      # (name, the library built later, pid or None)


LOG = CompileLog()
_SAID: set = set()


def notice(text: str) -> None:
    """A one-line notice (logging, logger "twinlift"), once per process for each text."""
    if text not in _SAID:
        _SAID.add(text)
        LOG_NOTICE.warning(text)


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


def cache_dir() -> Path:
    d = os.environ.get("TWINLIFT_CACHE")
    return Path(d) if d else Path.home() / ".cache" / "twinlift"


def compiler() -> str | None:
    if os.environ.get("TWINLIFT_JIT", "1") == "0":
        return None
    for cc in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


def default_flags() -> tuple:
    env = os.environ.get("TWINLIFT_CFLAGS")
    return (*env.split(), *LINK) if env is not None else FLAGS


def jobs() -> int:
    try:
        return max(1, int(os.environ.get("TWINLIFT_COMPILE_JOBS", "0")) or len(os.sched_getaffinity(0)))
    except (ValueError, AttributeError):
        return max(1, os.cpu_count() or 1)


_CPU = None


def _cpu_id() -> str:
    """Identifies the CPU for flags such as -march=native (a cache may be shared)."""
    global _CPU
    if _CPU is None:
        text = ""
        try:
            with open("/proc/cpuinfo") as fh:
                for line in fh:
                    if line.startswith(("model name", "flags", "Features", "CPU part")):
                        text += line
                    if line.strip() == "":
                        break  # the first processor is enough
        except OSError:
            pass
        _CPU = platform.machine() + "|" + platform.processor() + "|" + text
    return _CPU


#: modules and folders (relative to twinlift/) that nothing cached through compile_cached
#: depends on (files, results, the user, the trims, the linear models): editing them does
#: not invalidate compiled code
_NOT_IN_FUNCTIONS = {"cli", "config", "campaign", "data", "io", "analysis", "linear",
                     "__init__.py", "_legacy.py", "version.py", "errors.py",
                     "model/params.py", "aero/ratings.py", "air/atmosphere.py",
                     "control/commands.py", "control/routes.py", "control/sas_gains.py", "control/gains.py",
                     "flight/trim.py", "flight/settle.py", "flight/trim_single.py", "flight/mission.py",
                     "flight/monitor.py", "flight/fly.py", "flight/run.py"}
_SOURCE_KEY: dict = {}


def source_key(everything: bool = False) -> str:
    """sha256 of everything a built function depends on besides its explicit options: the
    runtime package's sources (twinlift/**/*.py, less the I/O-only modules, or all of them
    with everything=True) and the generated functions' manifest."""
    if everything not in _SOURCE_KEY:
        from . import artifacts
        root = Path(__file__).resolve().parent
        h = hashlib.sha256()
        for f in sorted(root.rglob("*.py")):
            rel = f.relative_to(root)
            if (rel.parts[0] in _NOT_IN_FUNCTIONS or rel.as_posix() in _NOT_IN_FUNCTIONS) and not everything:
                continue
            h.update(str(rel).encode())
            h.update(f.read_bytes())
        h.update((artifacts.generated_dir() / "manifest.json").read_bytes())
        _SOURCE_KEY[everything] = h.hexdigest()
    return _SOURCE_KEY[everything]


def _digest(*parts: str, flags=()) -> str:
    h = hashlib.sha256()
    for part in parts:
        h.update(part.encode())
        h.update(b"\0")
    if any(fl.startswith(("-march=native", "-mcpu=native", "-mtune=native")) for fl in flags):
        h.update(_cpu_id().encode())
    return h.hexdigest()[:20]


def _file_sha(path: Path) -> str:
    from .io.outdir import file_sha256
    return file_sha256(path)


def _record_path(lib: Path) -> Path:
    return lib.with_name(lib.name + ".json")


def _lock_path(lib: Path) -> Path:
    return lib.with_name(lib.name + ".lock")


def _verified(lib: Path, name: str, key: str) -> str | None:
    """None if lib is the library its record says (name, key, size, sha256), else why not."""
    rec_path = _record_path(lib)
    if not lib.is_file():
        return "missing"
    try:
        rec = json.loads(rec_path.read_text())
    except (OSError, ValueError):
        return "its record is missing or unreadable"
    if rec.get("name") != name or rec.get("key") != key:
        return f"its record names another function ({rec.get('name')!r})"
    size = lib.stat().st_size
    if size != rec.get("size"):
        return f"size {size} bytes, recorded {rec.get('size')} (truncated or replaced)"
    if _file_sha(lib) != rec.get("sha256"):
        return "its contents do not match the recorded sha256 (damaged or replaced)"
    return None


def _load(lib: Path, name: str, key: str, expect: ca.Function | None = None):
    """The verified external at lib, or None (with a notice) if the entry is bad."""
    why = _verified(lib, name, key)
    if why == "missing":
        return None
    if why is None:
        try:
            f = ca.external(name, str(lib))
            if expect is None or (f.n_in() == expect.n_in() and f.n_out() == expect.n_out()):
                return f
            why = "its inputs and outputs are not those of the function"
        except RuntimeError as exc:
            why = f"CasADi cannot load it ({' '.join(str(exc).split())[:120]})"
    notice(f"twinlift: compiled code {lib.name} in {lib.parent} is not usable ({why}); rebuilding it")
    LOG.rebuilt.append((name, why))
    return None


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
            checkpoint()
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


def _compile_objects(cc: str, flags: tuple, sources, tmp: Path, meanwhile=None) -> list[Path]:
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
            waiting()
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


def _codegen(f: ca.Function, folder: Path, stem: str) -> Path:
    gen = ca.CodeGenerator(f"{stem}.c", {"with_header": False})
    gen.add(f)
    gen.generate(str(folder) + os.sep)
    return folder / f"{stem}.c"


def _link(cc: str, objs: list[Path], out: Path, tmp: Path) -> None:
    jobs_ = _Jobs(tmp)
    try:
        jobs_.start([cc, "-shared", "-Wl,-Bsymbolic", *map(str, objs), "-o", str(out), "-lm"])
        jobs_.wait()
    finally:
        jobs_.end()


def _clear_stale_builds(folder: Path) -> None:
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


def _build(built, name: str, cc: str, flags: tuple, lib: Path, key: str, expand: bool = True,
           then: tuple | None = None, meanwhile=None) -> int | None:
    """Generate, compile and link `built` (a Function or Parts) into lib, with its record.
    meanwhile: work done while the first compiler runs (compile_cached).

    then: (lib, key, flags) of a second build of the same C sources, started in the
    background once lib is installed (tiered compile); returns its process id (None if it
    could not be started)."""
    lib.parent.mkdir(parents=True, exist_ok=True)
    _clear_stale_builds(lib.parent)
    with tempfile.TemporaryDirectory(dir=lib.parent, prefix=".build-") as tmp_s:
        tmp = Path(tmp_s)
        (tmp / ".owner").write_text(f"{os.getpid()}\n")
        sources: list[Path] = []
        if isinstance(built, Parts):
            part_fns = []

            def writer(part):
                def write():
                    checkpoint()
                    f = part() if callable(part) and not isinstance(part, ca.Function) else part
                    f = prepared(f) if expand else f
                    checkpoint()
                    part_fns.append(f)
                    sources.append(_codegen(f, tmp, f.name()))
                    return sources[-1]
                return write
            objs = _compile_objects(cc, flags, [writer(p) for p in built.parts], tmp, meanwhile)
            # the glue calls the parts as externals: each part linked alone, loaded for its
            # signature, then everything linked into one library
            exts = []
            for p, obj in zip(part_fns, objs):
                so = obj.with_suffix(".so")
                _link(cc, [obj], so, tmp)
                exts.append(ca.external(p.name(), str(so)))
            top = built.glue(exts)
            if top.name() != name:
                raise ValueError(f"glue made {top.name()!r}, expected {name!r}")
            glue_src = _codegen(top, tmp, f"{name}_glue")
            sources.append(glue_src)
            objs += _compile_objects(cc, flags, [glue_src], tmp)
        else:
            f = prepared(built) if expand else built
            sources.append(_codegen(f, tmp, name))
            objs = _compile_objects(cc, flags, sources, tmp, meanwhile)
        out = tmp / lib.name
        _link(cc, objs, out, tmp)
        _install_library(out, lib, name, key, flags)  # atomic: a half-written library is never picked up
        if then is not None:
            return _start_background(sources, name, cc, *then)
    return None


def _install(out: Path, entry: Path, name: str, key: str, **extra) -> None:
    """Move a finished file (a linked library, a serialized function) into the cache as
    `entry`, with its record (name, key, size, sha256 and `extra`; written beside `out` as
    ``<out>.json``, moved in last: an entry without its record is never loaded)."""
    record = {"name": name, "key": key, "size": out.stat().st_size, "sha256": _file_sha(out), **extra}
    rec_tmp = _record_path(out)
    rec_tmp.write_text(json.dumps(record))
    os.replace(out, entry)
    os.replace(rec_tmp, _record_path(entry))


def _install_library(out: Path, lib: Path, name: str, key: str, flags: tuple) -> None:
    _install(out, lib, name, key, casadi=ca.__version__, flags=list(flags), written=time.time())


def _start_background(sources: list[Path], name: str, cc: str, lib: Path, key: str, flags: tuple) -> int | None:
    """Move the C sources to a build folder of their own and start the detached process that
    compiles them into lib (``python -m twinlift.compiled``); its process id, or None."""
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


def _background_main(folder: Path) -> int:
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
        with _build_lock(lib):
            _wait_for_exit(int(spec["after_pid"]), float(spec["delay_s"]))
            if _verified(lib, spec["name"], spec["key"]) is None:
                return 0  # another process built it meanwhile
            flags = tuple(spec["flags"])
            objs = _compile_objects(spec["cc"], flags, [folder / n for n in spec["sources"]], folder)
            out = folder / lib.name
            _link(spec["cc"], objs, out, folder)
            _install_library(out, lib, spec["name"], spec["key"], flags)
        return 0
    except (OSError, ValueError, KeyError, TimeoutError, subprocess.CalledProcessError):
        return 1
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def tiering() -> bool:
    """Whether compile_cached(..., tiered=True) may build -O0 first (TWINLIFT_TIERED, default 1)."""
    return os.environ.get("TWINLIFT_TIERED", "1") != "0" and os.environ.get("TWINLIFT_CFLAGS") is None


def _open_lock(lib: Path) -> int | None:
    """A descriptor of lib's lock file (created if missing), or None if the cache cannot hold one."""
    try:
        return os.open(_lock_path(lib), os.O_RDWR | os.O_CREAT, 0o644)
    except OSError:
        return None


def _lock_busy(lib: Path) -> bool:
    """True if some process holds lib's build lock now."""
    fd = _open_lock(lib)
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
def _build_lock(lib: Path):
    """Hold the advisory lock of lib's build (``<lib>.lock``, left in the cache: removing a
    lock file another process may hold would let a third one build beside it). Waiting polls
    the lock and calls checkpoint(), so an interrupt is not held up by another process's
    compile. A cache that cannot hold a lock file builds unlocked."""
    lib.parent.mkdir(parents=True, exist_ok=True)
    fd = _open_lock(lib)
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
                    LOG_NOTICE.info(f"twinlift: waiting for another process compiling {lib.name}")
                checkpoint()
                time.sleep(0.05)
        yield
    finally:
        os.close(fd)  # releases the lock


def _expected_signature(built):
    return None if isinstance(built, Parts) else built


def library_path(name: str, recipe_key: str, cc: str, flags: tuple) -> tuple[Path, str]:
    """(the cache's library for compile_cached(name, recipe_key, ...), its key)."""
    key = _digest(name, recipe_key, source_key(), ca.__version__, cc, " ".join(flags), RECIPE, flags=flags)
    return cache_dir() / f"{name}_{key}.so", key


class _Once:
    """A zero-argument callable run at most once (compile_cached's `meanwhile`)."""

    def __init__(self, fn: Callable[[], None] | None):
        self.fn = fn
        self.error: BaseException | None = None  # what it raised: the caller's, not the build's

    def __call__(self) -> None:
        fn, self.fn = self.fn, None
        if fn is not None:
            try:
                fn()
            except BaseException as exc:
                self.error = exc
                raise


def compile_cached(name: str, recipe_key: str, build, flags=None, tiered: bool = False, meanwhile=None):
    """Like compiling build(), but keyed without building it: the key is recipe_key (what
    determines the function: its options and structure) with source_key(), so a cache hit
    loads the library and never builds the CasADi graph. build() (a Function or Parts) is
    called on a miss only. With no compiler it returns build() (CasADi's VM; for Parts, the
    glue over the parts as they are).

    tiered: on a miss, build at -O0 first and the default flags in the background (module
    docstring); a -O0 library already built is used until the other one is installed.

    meanwhile: other work of the caller (a zero-argument callable, e.g. the trim), done
    once in any case: on a miss while the first compiler runs (its time is then hidden in
    the compile's), else before returning. An exception it raises ends the build (its
    compilers and build folder) and propagates."""
    once = _Once(meanwhile)
    f = _compile_cached(name, recipe_key, build, flags, tiered, once)
    once()
    return f


def _compile_cached(name, recipe_key, build, flags, tiered, meanwhile):
    cc = compiler()
    if cc is None:
        reason = "no C compiler found (cc, gcc or clang)" if os.environ.get("TWINLIFT_JIT", "1") != "0" \
            else "TWINLIFT_JIT=0"
        notice(f"twinlift: {reason}: running CasADi's virtual machine instead of compiled code "
               "(same results, several times slower)")
        LOG.fallbacks.append((name, reason))
        built = build()
        return built.glue(built.functions()) if isinstance(built, Parts) else built
    flags = tuple(flags) if flags is not None else default_flags()
    lib, key = library_path(name, recipe_key, cc, flags)
    t0 = time.perf_counter()
    f = _load(lib, name, key)
    if f is not None:
        LOG.hits.append((name, time.perf_counter() - t0))
        return f
    if tiered and flags == FLAGS and tiering():
        return _tiered(name, recipe_key, build, cc, lib, key, t0, meanwhile)
    with _build_lock(lib):
        f = _load(lib, name, key)  # built by another process while this one waited
        if f is not None:
            LOG.hits.append((name, time.perf_counter() - t0))
            return f
        return _build_and_load(build, name, cc, flags, lib, key, t0, meanwhile=meanwhile)


def _tiered(name, recipe_key, build, cc, lib, key, t0, meanwhile):
    """compile_cached's first tier: the -O0 library (built now if missing), with the build
    of lib (the default flags) in the background unless one runs already."""
    lib0, key0 = library_path(name, recipe_key, cc, TIER0_FLAGS)
    with _build_lock(lib0):
        f = _load(lib0, name, key0)
        if f is None:
            return _build_and_load(build, name, cc, TIER0_FLAGS, lib0, key0, t0, then=(lib, key, FLAGS),
                                   meanwhile=meanwhile)
    # the -O0 library is there: the other one is being built, was installed meanwhile, or
    # its build was lost
    if _lock_busy(lib):
        notice(f"twinlift: {name}: flying on the quick -O0 build; the optimized build (-O1) is still "
               "running in the background for the next runs")
    else:
        f1 = _load(lib, name, key)
        if f1 is not None:
            f = f1
        else:
            restarted = lib0.with_name(lib0.name + ".restarted")
            if restarted.exists():  # lost twice: build it here, where a failure is reported
                with _build_lock(lib):
                    return _build_and_load(build, name, cc, FLAGS, lib, key, t0, meanwhile=meanwhile)
            try:
                restarted.touch()
            except OSError:
                pass
            built = build()
            checkpoint()
            pid = _sources_only(built, name, cc, lib, key)
            LOG.tier0.append((name, lib, pid))
    LOG.hits.append((name, time.perf_counter() - t0))
    return f


def _sources_only(built, name, cc, lib, key) -> int | None:
    """Start the background build of lib from freshly generated sources (a lost build)."""
    lib0 = lib.with_name(f".regen-{os.getpid()}-{lib.name}")
    try:
        return _build(built, name, cc, TIER0_FLAGS, lib0, "regenerated", then=(lib, key, FLAGS))
    except (OSError, subprocess.CalledProcessError):
        return None
    finally:
        lib0.unlink(missing_ok=True)
        _record_path(lib0).unlink(missing_ok=True)


def _build_and_load(build, name, cc, flags, lib, key, t0, then=None, meanwhile=None):
    built = build()
    checkpoint()
    try:
        pid = _build(built, name, cc, flags, lib, key, then=then, meanwhile=meanwhile)
    except (OSError, subprocess.CalledProcessError) as exc:
        if meanwhile is not None and exc is meanwhile.error:
            raise
        detail = getattr(exc, "stderr", b"") or b""
        text = " ".join(detail.decode(errors="replace").split())[:160] if isinstance(detail, bytes) else ""
        reason = f"compilation failed ({type(exc).__name__}{': ' + text if text else ''})"
        notice(f"twinlift: {name}: {reason}; running CasADi's virtual machine instead (slower)")
        LOG.fallbacks.append((name, reason))
        return built.glue(built.functions()) if isinstance(built, Parts) else built
    LOG.misses.append((name, time.perf_counter() - t0))
    if then is not None:
        LOG.tier0.append((name, then[0], pid))
        where = f"in the background (process {pid})" if pid else "by the next run (it could not be started now)"
        notice(f"twinlift: {name} compiled quickly (-O0, {time.perf_counter() - t0:.0f} s) for this run, "
               f"which flies slower; the optimized build (-O1) is done {where} for the next runs")
    f = _load(lib, name, key)
    if f is None:
        raise InstallationError(f"{lib}: the library just built cannot be loaded; remove {cache_dir()} "
                                "and retry")
    return f


def cached_function(name: str, recipe_key: str, build) -> ca.Function:
    """A CasADi function kept in the cache as its serialization (for functions that run in
    CasADi's VM, such as the trim's): built once, then loaded in milliseconds. The key holds
    the structure (never numbers) and a hash of every runtime source (a rebuild is cheap);
    a damaged entry is rebuilt."""
    key = _digest(name, recipe_key, source_key(everything=True), ca.__version__, "serialized")
    path = cache_dir() / f"{name}_{key}.casadi"
    if _verified(path, name, key) is None:
        try:
            return ca.Function.load(str(path))
        except RuntimeError:
            pass
    f = build()
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        f.save(str(tmp))
        _install(tmp, path, name, key)
    except OSError:
        pass  # a cache that cannot be written: the function is used as built
    finally:  # an interrupt (or a failure) leaves no temporary file; a lone entry is rebuilt
        tmp.unlink(missing_ok=True)
        _record_path(tmp).unlink(missing_ok=True)
    return f


def compile_function(f: ca.Function, flags=None, expand: bool = True) -> ca.Function:
    """Compiled (cached) version of f, or f itself when no C compiler can be used; keyed on
    f's serialization. expand=False generates the C of f as it is (for comparisons)."""
    recipe = hashlib.sha256(f.serialize().encode()).hexdigest()[:20] + ("" if expand else "-plain")
    if expand:
        return compile_cached(f.name(), recipe, lambda: f, flags)
    cc = compiler()
    if cc is None:
        notice("twinlift: no C compiler found (cc, gcc or clang) or TWINLIFT_JIT=0: running CasADi's virtual "
               "machine instead of compiled code (same results, several times slower)")
        return f
    fl = tuple(flags) if flags is not None else default_flags()
    key = _digest(f.name(), recipe, ca.__version__, cc, " ".join(fl), flags=fl)
    lib = cache_dir() / f"{f.name()}_{key}.so"
    g = _load(lib, f.name(), key)
    if g is None:
        with _build_lock(lib):
            g = _load(lib, f.name(), key)
            if g is None:
                _build(f, f.name(), cc, fl, lib, key, expand=False)
                g = _load(lib, f.name(), key)
    return g


if __name__ == "__main__":  # the background build of a tiered compile (_start_background)
    sys.exit(_background_main(Path(sys.argv[1])))
