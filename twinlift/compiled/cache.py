"""The compile cache: compiled libraries and serialized functions, looked up by key,
built on a miss, checked before use; the tiered compile of a single run.

``compile_cached(name, recipe_key, build)`` returns a loaded ``casadi.external`` for the
function ``build()`` would make, without building it when the cache holds it (its key:
twinlift.compiled.keys). ``cached_function`` keeps a function that runs in CasADi's VM as
its serialization. ``compile_function(f)`` compiles f keyed on its serialization. With no
C compiler (or TWINLIFT_JIT=0) functions run in CasADi's virtual machine (same results,
several times slower), and twinlift says so once (twinlift.notices).

An entry is used only once its record checks (keys.verified); a library that fails the
check or cannot be loaded is rebuilt with a one-line notice (loading a truncated library
crashes the process).

Tiered compile (``tiered=True``: a single run, not a campaign): on a miss the library is
first built at -O0 (a quarter of the -O1 compile time; the flight about 1.7x slower),
used at once, and the same C sources are compiled at the default flags by a detached
process (twinlift.compiled.background) that installs the library for the next runs.
TWINLIFT_TIERED=0, explicit flags or TWINLIFT_CFLAGS turn it off. Both tiers do the same
IEEE operations (no fused multiply-adds), so their results agree to the bit.

``meanwhile=fn``: the caller's own work (the trim) done once the first compiler has
started, so that its time hides in the compile's; called once in any case.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import casadi as ca

from .. import notices
from ..errors import InstallationError
from . import background
from .build import FLAGS, RECIPE, TIER0_FLAGS, Parts, build_library, build_lock, compiler, default_flags, lock_busy
from .keys import cache_dir, digest, install, record_path, source_key, usable_entry, verified


@dataclass
class CompileLog:
    """What the compile cache did in this process (read by the benchmark and the tests)."""

    hits: list = field(default_factory=list)       # (name, seconds to check + load)
    misses: list = field(default_factory=list)     # (name, seconds to generate + compile)
    fallbacks: list = field(default_factory=list)  # (name, reason)
    rebuilt: list = field(default_factory=list)    # (name, why the cached entry was refused)
    tier0: list = field(default_factory=list)      # (name, the library built later, pid or None)


LOG = CompileLog()


def _load(lib: Path, name: str, key: str, expect: ca.Function | None = None):
    """The verified external at lib, or None (with a notice) if the entry is bad."""
    why = verified(lib, name, key)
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
    notices.notice(f"twinlift: compiled code {lib.name} in {lib.parent} is not usable ({why}); rebuilding it")
    LOG.rebuilt.append((name, why))
    return None


def library_path(name: str, recipe_key: str, cc: str, flags: tuple) -> tuple[Path, str]:
    """(the cache's library for compile_cached(name, recipe_key, ...), its key)."""
    key = digest(name, recipe_key, source_key(), ca.__version__, cc, " ".join(flags), RECIPE, flags=flags)
    return usable_entry(cache_dir() / f"{name}_{key}.so"), key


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
        notices.notice(f"twinlift: {reason}: running CasADi's virtual machine instead of compiled code "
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
    if tiered and flags == FLAGS and background.tiering():
        return _tiered(name, recipe_key, build, cc, lib, key, t0, meanwhile)
    with build_lock(lib):
        f = _load(lib, name, key)  # built by another process while this one waited
        if f is not None:
            LOG.hits.append((name, time.perf_counter() - t0))
            return f
        return _build_and_load(build, name, cc, flags, lib, key, t0, meanwhile=meanwhile)


def _tiered(name, recipe_key, build, cc, lib, key, t0, meanwhile):
    """compile_cached's first tier: the -O0 library (built now if missing), with the build
    of lib (the default flags) in the background unless one runs already."""
    lib0, key0 = library_path(name, recipe_key, cc, TIER0_FLAGS)
    with build_lock(lib0):
        f = _load(lib0, name, key0)
        if f is None:
            return _build_and_load(build, name, cc, TIER0_FLAGS, lib0, key0, t0, then=(lib, key),
                                   meanwhile=meanwhile)
    # the -O0 library is there: the other one is being built, was installed meanwhile, or
    # its build was lost
    if lock_busy(lib):
        notices.notice(f"twinlift: {name}: flying on the quick -O0 build; the optimized build (-O1) is still "
                       "running in the background for the next runs")
    else:
        f1 = _load(lib, name, key)
        if f1 is not None:
            f = f1
        else:
            restarted = lib0.with_name(lib0.name + ".restarted")
            if restarted.exists():  # lost twice: build it here, where a failure is reported
                with build_lock(lib):
                    return _build_and_load(build, name, cc, FLAGS, lib, key, t0, meanwhile=meanwhile)
            try:
                restarted.touch()
            except OSError:
                pass
            built = build()
            notices.checkpoint()
            pid = _sources_only(built, name, cc, lib, key)
            LOG.tier0.append((name, lib, pid))
    LOG.hits.append((name, time.perf_counter() - t0))
    return f


def _sources_only(built, name, cc, lib, key) -> int | None:
    """Start the background build of lib from freshly generated sources (a lost build)."""
    lib0 = lib.with_name(f".regen-{os.getpid()}-{lib.name}")
    try:
        return build_library(built, name, cc, TIER0_FLAGS, lib0, "regenerated", then=_background(name, cc, lib, key))
    except (OSError, subprocess.CalledProcessError):
        return None
    finally:
        lib0.unlink(missing_ok=True)
        record_path(lib0).unlink(missing_ok=True)


def _background(name: str, cc: str, lib: Path, key: str):
    """then(sources) of a -O0 build: the background build of lib at the default flags."""
    return lambda sources: background.start(sources, name, cc, lib, key, FLAGS)


def _build_and_load(build, name, cc, flags, lib, key, t0, then=None, meanwhile=None):
    """Build lib (the cache's lock held) and load it, or CasADi's VM if the build fails;
    then: (lib, key) of the -O1 library to build in the background (a -O0 build)."""
    built = build()
    notices.checkpoint()
    try:
        pid = build_library(built, name, cc, flags, lib, key, meanwhile=meanwhile,
                            then=None if then is None else _background(name, cc, *then))
    except (OSError, subprocess.CalledProcessError) as exc:
        if meanwhile is not None and exc is meanwhile.error:
            raise
        detail = getattr(exc, "stderr", b"") or b""
        text = " ".join(detail.decode(errors="replace").split())[:160] if isinstance(detail, bytes) else ""
        reason = f"compilation failed ({type(exc).__name__}{': ' + text if text else ''})"
        notices.notice(f"twinlift: {name}: {reason}; running CasADi's virtual machine instead (slower)")
        LOG.fallbacks.append((name, reason))
        return built.glue(built.functions()) if isinstance(built, Parts) else built
    LOG.misses.append((name, time.perf_counter() - t0))
    if then is not None:
        LOG.tier0.append((name, then[0], pid))
        where = f"in the background (process {pid})" if pid else "by the next run (it could not be started now)"
        notices.notice(f"twinlift: {name} compiled quickly (-O0, {time.perf_counter() - t0:.0f} s) for this run, "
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
    key = digest(name, recipe_key, source_key(everything=True), ca.__version__, "serialized")
    path = usable_entry(cache_dir() / f"{name}_{key}.casadi")
    if verified(path, name, key) is None:
        try:
            return ca.Function.load(str(path))
        except RuntimeError:
            pass
    f = build()
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        f.save(str(tmp))
        install(tmp, path, name, key)
    except OSError:
        pass  # a cache that cannot be written: the function is used as built
    finally:  # an interrupt (or a failure) leaves no temporary file; a lone entry is rebuilt
        tmp.unlink(missing_ok=True)
        record_path(tmp).unlink(missing_ok=True)
    return f


def compile_function(f: ca.Function, flags=None, expand: bool = True) -> ca.Function:
    """Compiled (cached) version of f, or f itself when no C compiler can be used; keyed on
    f's serialization. expand=False generates the C of f as it is (for comparisons)."""
    recipe = hashlib.sha256(f.serialize().encode()).hexdigest()[:20] + ("" if expand else "-plain")
    if expand:
        return compile_cached(f.name(), recipe, lambda: f, flags)
    cc = compiler()
    if cc is None:
        notices.notice("twinlift: no C compiler found (cc, gcc or clang) or TWINLIFT_JIT=0: running CasADi's virtual "
                       "machine instead of compiled code (same results, several times slower)")
        return f
    fl = tuple(flags) if flags is not None else default_flags()
    key = digest(f.name(), recipe, ca.__version__, cc, " ".join(fl), flags=fl)
    lib = usable_entry(cache_dir() / f"{f.name()}_{key}.so")
    g = _load(lib, f.name(), key)
    if g is None:
        with build_lock(lib):
            g = _load(lib, f.name(), key)
            if g is None:
                build_library(f, f.name(), cc, fl, lib, key, expand=False)
                g = _load(lib, f.name(), key)
    return g


