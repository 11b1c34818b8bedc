"""Compile CasADi functions to C, with a self-checking on-disk cache, falling back to CasADi's VM.

The package by job (docs/architecture.md section 6):

- ``keys``: what an entry's key is made of (the sources that build functions, the manifest,
  the layouts of the functions' vectors) and the record that vouches for each entry;
- ``build``: C generation, the compilers in parallel, build folders, the build locks;
- ``cache``: the look-ups (``compile_cached``, ``cached_function``, ``compile_function``),
  the fallback to CasADi's VM, the tiered compile of a single run, ``LOG``;
- ``background``: the detached -O1 build of a tiered compile (``python -m
  twinlift.compiled FOLDER``).

Notices and interrupt checkpoints go through twinlift.notices (``notice`` is re-exported
here). The cache folder is $TWINLIFT_CACHE, default ~/.cache/twinlift (``cache_dir()``).
"""

from __future__ import annotations

from ..notices import notice
from .background import tiering
from .build import FLAGS, TIER0_FLAGS, Parts, compiler, default_flags
from .cache import LOG, CompileLog, cached_function, compile_cached, compile_function, library_path
from .keys import cache_dir, layouts, source_key

__all__ = ["FLAGS", "LOG", "TIER0_FLAGS", "CompileLog", "Parts", "cache_dir", "cached_function", "compile_cached",
           "compile_function", "compiler", "default_flags", "layouts", "library_path", "notice", "source_key",
           "tiering"]
