"""A pydantic ValidationError as one line: "<file>: <key path>: expected <what>, got <value>".

The error reported is an unknown key if there is one (it often causes the others), else
the first. Unknown keys get the closest valid name; values are shown as the user wrote them,
cut to 60 characters; an override that touches the key is named as it was given ("(--set
NAME=VALUE)", or the Python call: config.overrides.Given).
"""

from __future__ import annotations

import re
from typing import Any, Literal, get_args, get_origin

import annotated_types
from pydantic import BaseModel, ValidationError

from ..errors import ConfigError, suggest
from .yamlio import show


class At(ValueError):
    """A validator's error at a sub-path of where it runs (a key of a mapping, a segment)."""

    def __init__(self, loc, message: str):
        super().__init__(message)
        self.loc = tuple(loc)


def _submodel(ann):
    for a in (ann, *get_args(ann)):
        if isinstance(a, type) and issubclass(a, BaseModel):
            return a
        for b in get_args(a):
            if isinstance(b, type) and issubclass(b, BaseModel):
                return b
    return None


def model_at(root, loc: tuple):
    """The (sub)model class at key path loc below the model class root, or None."""
    cur: Any = root
    for part in loc:
        if isinstance(part, int):
            continue
        if cur is None or part not in cur.model_fields:
            return None
        cur = _submodel(cur.model_fields[part].annotation)
    return cur


def describe(field) -> str:
    """What a field expects, in words."""
    ann = field.annotation
    if get_origin(ann) is Literal:
        opts = [repr(a) for a in get_args(ann)]
        return "one of " + (", ".join(opts[:-1]) + " or " + opts[-1] if len(opts) > 1 else opts[0])
    if ann is float:
        ops = {annotated_types.Gt: (">", "gt"), annotated_types.Ge: (">=", "ge"),
               annotated_types.Lt: ("<", "lt"), annotated_types.Le: ("<=", "le")}
        bounds = [f"{ops[type(m)][0]} {show(getattr(m, ops[type(m)][1]))}" for m in field.metadata
                  if type(m) in ops]
        return "a number" + (" " + " and ".join(bounds) if bounds else "")
    return {str: "a string", bool: "true or false"}.get(ann, "a value")


def key_path(loc) -> str:
    """('mission', 'segments', 1, 'target_ft') -> 'mission.segments[1].target_ft'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif isinstance(part, str) and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", part):
            out += f".{part}" if out else part
        else:
            out += f"[{show(part)}]"
    return out


_EXPECT = {
    "float_parsing": "a number", "float_type": "a number", "int_type": "an integer",
    "int_parsing": "an integer", "int_from_float": "an integer",
    "bool_type": "true or false", "bool_parsing": "true or false", "string_type": "a string",
    "list_type": "a list", "dict_type": "a mapping (key: value)", "tuple_type": "a list",
    "model_type": "a mapping (key: value)", "model_attributes_type": "a mapping (key: value)",
    "finite_number": "a finite number",
}
_OPS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}


def _pick(errors: list) -> dict:
    for e in errors:
        if e["type"] == "extra_forbidden":
            return e
    return errors[0]


def error_loc_and_text(err: ValidationError, root) -> tuple[tuple, str]:
    """(key path, 'expected ..., got ...') of the error to report."""
    e = _pick(err.errors(include_url=False))
    loc = tuple(x for x in e["loc"] if x != "__root__")
    typ = e["type"]
    exc = (e.get("ctx") or {}).get("error")
    if isinstance(exc, At):
        return loc + exc.loc, str(exc)
    if "[key]" in loc:
        i = loc.index("[key]")
        return loc[:i - 1], f"expected names (strings) as keys, got {show(loc[i - 1])}"
    if typ == "invalid_key":
        return loc[:-1], f"expected names (strings) as keys, got {show(e.get('input'))}"
    if typ == "extra_forbidden":
        valid = list(getattr(model_at(root, loc[:-1]), "model_fields", {}))
        hint = suggest(loc[-1], valid) if isinstance(loc[-1], str) else ""
        return loc, f"unknown key{hint}; valid keys here: {', '.join(valid)}"
    if typ == "literal_error":
        return loc, f"expected one of {e['ctx']['expected']}, got {show(e.get('input'))}"
    if typ in _OPS:
        bound = next(iter(e["ctx"].values()))
        return loc, f"expected a number {_OPS[typ]} {show(bound)}, got {show(e.get('input'))}"
    if typ in ("too_short", "too_long"):
        ctx = e.get("ctx", {})
        if typ == "too_long":
            return loc, (f"expected at most {ctx.get('max_length')} items, got "
                         f"{ctx.get('actual_length', 'more')}")
        return loc, f"expected {ctx.get('min_length')} items, got {ctx.get('actual_length', '?')}"
    if typ == "string_too_short":
        return loc, "expected a non-empty string, got ''"
    if typ == "string_too_long":
        return loc, f"expected a string of at most {e['ctx']['max_length']} characters, got a longer one"
    if typ == "missing":
        model = model_at(root, loc[:-1])
        field = getattr(model, "model_fields", {}).get(loc[-1]) if loc else None
        what = describe(field) if field is not None else "a value"
        return loc, f"missing (required); expected {what}"
    if typ == "value_error":
        msg = str(exc) if exc is not None else e["msg"]
        return loc, msg
    expected = _EXPECT.get(typ, e["msg"][:1].lower() + e["msg"][1:])
    return loc, f"expected {expected}, got {show(e.get('input'))}"


def format_error(err: ValidationError, source: str, root, overrides=()) -> str:
    """The error of a pydantic ValidationError as one line, naming the override it came from.

    overrides: (key path, how the override is named: "--set m4=800", or the Python call
    that gave it; config.overrides.Given) pairs."""
    loc, text = error_loc_and_text(err, root)
    hits = [label for path, label in overrides
            if tuple(path[:len(loc)]) == tuple(loc) or tuple(loc[:len(path)]) == tuple(path)]
    tag = " (" + ", ".join(hits) + ")" if hits else ""
    where = key_path(loc)
    return f"{source}{tag}: {where + ': ' if where else ''}{text}"


def show_item(item: str, limit: int = 80) -> str:
    """A --set item as it is echoed in messages: one line, at most `limit` characters."""
    from ..errors import one_line
    s = one_line(item)
    return s if len(s) <= limit else s[:limit - 3] + "..."


def validate(model, data: dict, source: str, overrides=()):
    """model.model_validate(data), or ConfigError with format_error's one line (a document
    nested beyond Python's recursion limit: "nested too deeply"). The one validation path of
    mission and campaign files."""
    try:
        return model.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_error(err, source, model, overrides)) from None
    except RecursionError:
        raise ConfigError(f"{source}: nested too deeply") from None
