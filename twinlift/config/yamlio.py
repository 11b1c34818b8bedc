"""Reading mission files: a strict, bounded YAML loader.

Differences from PyYAML's safe loader, each to avoid a silently wrong or a hung run:
- the YAML 1.2 core schema for plain scalars: true/false (not yes/no/on/off), decimal
  integers and floats (1e6 is a number; 0x10, 0o17, 1:30 and 1_000 stay strings, so the
  schema refuses them instead of reading 16 or 90);
- a key given twice in one mapping is an error (not the last one silently winning);
- bounded: the file at most MAX_FILE_BYTES, the document at most MAX_NODES nodes once
  its aliases are expanded (a 465-byte "alias bomb" expands to billions), at most
  MAX_DEPTH levels deep; each refused in constant memory, before anything is built.
  The nodes are counted on the parser's event stream before any node is composed
  (_count_events), with libyaml's parser when PyYAML has it (yaml.__with_libyaml__): a
  file under the size cap with too many values is refused in well under a second instead
  of after composing them (issue 27 item 10: 199,000 numbers took 17 s and 220 MB).
  libyaml also composes; its wording of a syntax error differs from PyYAML's, so a file
  it refuses is parsed again by the pure-Python parser for the message (files up to
  _PY_MESSAGE_BYTES; a larger one gets libyaml's message).
"""

from __future__ import annotations

import os
import re
import select
import stat
import time
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError

MAX_FILE_BYTES = 1_000_000      # a mission file is a few kB; 1 MB leaves room for long routes
#: how long a pipe given as the file (a FIFO, a shell's <(...)) may stay silent (s): engineering
#: choice, far longer than a generator needs to start, short enough not to look hung
PIPE_SILENCE_S = 10.0
MAX_NODES = 200_000             # nodes of the document after alias expansion
MAX_DEPTH = 50                  # nesting levels
_PY_MESSAGE_BYTES = 200_000     # engineering choice: the pure-Python re-parse for a message stays under ~2 s

try:  # libyaml's parser (C): an order of magnitude faster than PyYAML's Python one
    from yaml._yaml import CParser as _CParser
except ImportError:  # PyYAML built without libyaml: the Python parser, same results
    _CParser = None


class _Resolver(yaml.resolver.BaseResolver):
    """Plain-scalar resolution of the YAML 1.2 core schema (decimal numbers only)."""


_Resolver.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                                list("tTfF"))
_Resolver.add_implicit_resolver("tag:yaml.org,2002:int", re.compile(r"^[-+]?[0-9]+$"), list("-+0123456789"))
_Resolver.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
               r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))
_Resolver.add_implicit_resolver("tag:yaml.org,2002:null", re.compile(r"^(?:~|null|Null|NULL|)$"),
                                ["~", "n", "N", ""])


class _Constructor(yaml.constructor.SafeConstructor):
    def construct_yaml_int(self, node):
        return int(self.construct_scalar(node))

    def construct_yaml_float(self, node):
        v = self.construct_scalar(node).lower()
        if v.endswith("inf"):
            return float("-inf") if v.startswith("-") else float("inf")
        if v.endswith("nan"):
            return float("nan")
        return float(v)

    def construct_yaml_bool(self, node):
        return self.construct_scalar(node).lower() == "true"

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.get(key)
            except TypeError:
                continue  # unhashable: the base class reports it
            if first is not None:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {show(key)} (first given at line {first.line + 1})",
                    key_node.start_mark)
            seen[key] = key_node.start_mark
        return super().construct_mapping(node, deep=deep)


_Constructor.add_constructor("tag:yaml.org,2002:int", _Constructor.construct_yaml_int)
_Constructor.add_constructor("tag:yaml.org,2002:float", _Constructor.construct_yaml_float)
_Constructor.add_constructor("tag:yaml.org,2002:bool", _Constructor.construct_yaml_bool)


class _Loader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser, yaml.composer.Composer,
              _Constructor, _Resolver):
    def __init__(self, stream):
        yaml.reader.Reader.__init__(self, stream)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)
        yaml.composer.Composer.__init__(self)
        _Constructor.__init__(self)
        _Resolver.__init__(self)


if _CParser is not None:
    class _CLoader(_CParser, _Constructor, _Resolver):
        def __init__(self, stream):
            _CParser.__init__(self, stream)
            _Constructor.__init__(self)
            _Resolver.__init__(self)
else:
    _CLoader = None


def _count_events(loader_cls, text: str, source: str) -> bool:
    """Count the document's nodes and nesting on the parser's events, before composing any
    node; ConfigError beyond MAX_NODES or MAX_DEPTH. True when the document uses aliases
    (then _check_size counts their expansion on the composed graph)."""
    loader = loader_cls(text)
    nodes = depth = 0
    aliases = False
    starts = (yaml.MappingStartEvent, yaml.SequenceStartEvent)
    ends = (yaml.MappingEndEvent, yaml.SequenceEndEvent)
    try:
        while loader.check_event():
            ev = loader.get_event()
            if isinstance(ev, yaml.ScalarEvent):
                nodes += 1
            elif isinstance(ev, starts):
                nodes += 1
                depth += 1
                if depth > MAX_DEPTH:
                    raise ConfigError(f"{source}: YAML error: nested more than {MAX_DEPTH} levels deep")
            elif isinstance(ev, ends):
                depth -= 1
            elif isinstance(ev, yaml.AliasEvent):
                nodes += 1
                aliases = True
            if nodes > MAX_NODES:
                raise ConfigError(f"{source}: YAML error: the document has more than {MAX_NODES:,} values "
                                  f"(numbers, strings, lists and mappings); a mission file needs far fewer")
    finally:
        loader.dispose()
    return aliases


def show(v, limit: int = 60) -> str:
    """A value as the user wrote it (YAML words for null and booleans), at most `limit`
    characters, computed without formatting more than that (a huge value is cut first)."""
    import math
    import reprlib
    if v is None:
        s = "null"
    elif isinstance(v, bool):
        s = "true" if v else "false"
    elif isinstance(v, float):
        s = f"{v:g}" if math.isfinite(v) and float(f"{v:g}") == v else repr(v)
    else:
        r = reprlib.Repr()
        r.maxstring, r.maxother, r.maxlist, r.maxdict, r.maxlevel = limit, limit, 6, 6, 3
        try:
            s = r.repr(v)
        except Exception:  # noqa: BLE001 - a value that cannot show itself
            s = f"<{type(v).__name__}>"
    from ..errors import one_line
    s = one_line(s)
    return s if len(s) <= limit else s[:limit - 3] + "..."


def _check_size(node, source: str) -> None:
    """Refuse a document whose alias-expanded size or depth is beyond the bounds, counting
    each shared node once per use without expanding it (memoised on the node graph)."""
    memo: dict[int, int] = {}
    active: set[int] = set()

    def size(n, depth):
        if depth > MAX_DEPTH:
            raise ConfigError(f"{source}: YAML error: nested more than {MAX_DEPTH} levels deep")
        key = id(n)
        if key in memo:
            return memo[key]
        if key in active:
            raise ConfigError(f"{source}: YAML error: a recursive alias (a value that contains itself)")
        active.add(key)
        total = 1
        if isinstance(n, yaml.MappingNode):
            for k, v in n.value:
                total += size(k, depth + 1) + size(v, depth + 1)
                if total > MAX_NODES:
                    break
        elif isinstance(n, yaml.SequenceNode):
            for v in n.value:
                total += size(v, depth + 1)
                if total > MAX_NODES:
                    break
        active.discard(key)
        memo[key] = total
        if total > MAX_NODES:
            raise ConfigError(f"{source}: YAML error: the document expands to more than {MAX_NODES:,} "
                              "values (aliases repeated inside aliases); a mission file needs far fewer")
        return total

    size(node, 0)


def yaml_value(text: str, source: str = "--set") -> Any:
    """Parse YAML text the way mission files are read (ConfigError beyond the bounds;
    yaml.YAMLError on a syntax error)."""
    if _CLoader is not None:
        try:
            return _load(_CLoader, text, source)
        except yaml.YAMLError:
            if len(text) > _PY_MESSAGE_BYTES:
                raise
        # the pure-Python parser's message (line, column and wording as PyYAML gives them)
    return _load(_Loader, text, source)


def _load(loader_cls, text: str, source: str) -> Any:
    aliases = _count_events(loader_cls, text, source)
    loader = loader_cls(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if aliases:
            _check_size(node, source)
        return loader.construct_document(node)
    finally:
        loader.dispose()


def read_yaml(path) -> Any:
    """The YAML document of a mission (or campaign) file, or ConfigError naming the file."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    if path.is_dir():
        raise ConfigError(f"{path}: is a folder, expected a mission file (YAML)")
    mode = path.stat().st_mode
    if stat.S_ISFIFO(mode):
        return _parse(_read_pipe(path), path)
    if not stat.S_ISREG(mode):
        raise ConfigError(f"{path}: is not a regular file (a device or a socket), expected a mission file (YAML)")
    if size > MAX_FILE_BYTES:
        raise ConfigError(f"{path}: {size:,} bytes, more than a mission file may have "
                          f"({MAX_FILE_BYTES:,} bytes)")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:  # a file that grew, or a device
            raise ConfigError(f"{path}: more than {MAX_FILE_BYTES:,} bytes, more than a mission file may have")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    return _parse(raw, path)


def _read_pipe(path: Path) -> bytes:
    """The bytes a pipe (FIFO) gives until its writer closes it, at most MAX_FILE_BYTES + 1;
    ConfigError when it stays silent for PIPE_SILENCE_S (a FIFO no one writes to would
    otherwise block for ever)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    chunks, n, last = [], 0, time.monotonic()
    try:
        while n <= MAX_FILE_BYTES:
            ready, _, _ = select.select([fd], [], [], 0.2)
            if ready:
                try:
                    b = os.read(fd, 65536)
                except BlockingIOError:
                    b = None
                if b == b"" and n > 0:
                    break                         # the writer closed it: the whole document
                if b:
                    chunks.append(b)
                    n += len(b)
                    last = time.monotonic()
                    continue
                time.sleep(0.05)                  # no writer (yet): EOF at once on a FIFO
            if time.monotonic() - last > PIPE_SILENCE_S:
                raise ConfigError(f"{path}: a pipe that gave {'nothing' if n == 0 else f'{n:,} bytes and then nothing'} "
                                  f"for {PIPE_SILENCE_S:g} s; expected a mission file (YAML), or a pipe whose writer "
                                  "sends it and closes")
    finally:
        os.close(fd)
    raw = b"".join(chunks)
    if len(raw) > MAX_FILE_BYTES:
        raise ConfigError(f"{path}: more than {MAX_FILE_BYTES:,} bytes, more than a mission file may have")
    return raw


def _parse(raw: bytes, path: Path) -> Any:
    """read_yaml's document of the bytes read from path."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: expected a text file (UTF-8), got undecodable bytes at "
                          f"position {exc.start}") from None
    try:
        return yaml_value(text, str(path))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f": line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        ctx, cmark = getattr(exc, "context", None), getattr(exc, "context_mark", None)
        if ctx and cmark is not None and mark is not None and cmark.line != mark.line:
            problem += f" ({ctx} at line {cmark.line + 1})"
        kind = "YAML error" if isinstance(exc, yaml.constructor.ConstructorError) else "YAML syntax error"
        raise ConfigError(f"{path}{where}: {kind}: {problem}") from None
    except RecursionError:
        raise ConfigError(f"{path}: YAML error: nested too deeply") from None
