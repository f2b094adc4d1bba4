"""Turn a pydantic ValidationError into the one line a file's author needs.

Story and scene files are validated against declared pydantic models. Each field says what
it expects in its `description` ("a number of seconds >= 0"); this module finds the field an
error is about and writes `FIELD: expected DESCRIPTION, got VALUE`, so the schema is the one
place that states both the rule and its message (a model that is an item of a list says
what it expects in its `EXPECTED` class variable). Validators that know better raise a
`pydantic_core.PydanticCustomError` of type `SCHEMA_MESSAGE`, whose text is used as is.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, get_args, get_origin

from pydantic import BaseModel, ValidationError

SCHEMA_MESSAGE = "schema_message"
_QUOTE_CHARS = 80


@dataclass(frozen=True)
class SchemaProblem:
    """Where (`loc`: keys and indexes into the data, `field`: `turns[0].after`) and what."""

    loc: tuple[str | int, ...]
    field: str
    message: str


def first_problem(error: ValidationError, model: type[BaseModel], root_field: str,
                  root_expected: str) -> SchemaProblem:
    """The first error of `error`, described at the deepest field that has a description.
    An unknown field is reported before anything else: a misspelt key is usually also the
    cause of the "missing" error pydantic lists first."""
    details = error.errors(include_url=False)
    detail = next((d for d in details if d["type"] == "extra_forbidden"), details[0])
    loc = tuple(detail["loc"])
    kind = detail["type"]
    if kind == "invalid_key":
        _, field, _, depth = _walk(model, loc[:-1])
        return SchemaProblem(loc[:depth], field or root_field,
                             f"field names must be strings, got {quote(loc[-1])}")
    if kind == "extra_forbidden":
        owner, field, _, _ = _walk(model, loc[:-1])
        key = loc[-1]
        if not (isinstance(key, str) and key.isprintable() and len(key) <= 40):
            key = quote(key, 40)  # a hostile key is shown, not echoed
        name = f"{field}.{key}" if field else str(key)
        allowed = ", ".join(f.alias or n for n, f in owner.model_fields.items()) if owner else ""
        return SchemaProblem(loc, name, f"unknown field; expected one of {allowed}")
    _, field, expected, depth = _walk(model, loc)
    loc = loc[:depth]
    field = field or root_field
    expected = expected or root_expected
    if kind == SCHEMA_MESSAGE:
        return SchemaProblem(loc, field, detail["msg"])
    if kind == "missing":
        return SchemaProblem(loc, field, f"missing: expected {expected}")
    at_field = depth == len(detail["loc"])  # else the error is inside the field's value
    got = f", got {quote(detail['input'])}" if at_field and "input" in detail else ""
    return SchemaProblem(loc, field, f"expected {expected}{got}")


def quote(value: Any, limit: int = _QUOTE_CHARS) -> str:
    """`repr(value)` cut to about `limit` characters (a bad value may be huge)."""
    if isinstance(value, (list, dict, tuple)) and len(value) > limit:
        return f"a {type(value).__name__} of {len(value)} items"
    try:
        text = repr(value)
    except RecursionError:
        return f"a deeply nested {type(value).__name__}"
    return text if len(text) <= limit else text[:limit] + "..."


def _inner_model(annotation: Any) -> tuple[type[BaseModel] | None, bool]:
    """(model class, is a list of it) for `Model`, `list[Model]`, `Model | None`."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation, False
    origin = get_origin(annotation)
    for arg in get_args(annotation):
        inner, _ = _inner_model(arg)
        if inner is not None:
            return inner, origin in (list, tuple)
    return None, False


def _walk(model: type[BaseModel], loc: tuple) -> tuple[type[BaseModel] | None, str, str, int]:
    """Follow `loc` through the models: (model owning the last key, dotted field name,
    description of the deepest described field, how many parts of `loc` were followed;
    the rest is inside a field, such as an item of a list of numbers)."""
    field = ""
    expected = ""
    current: type[BaseModel] | None = model
    in_list = False
    depth = 0
    for part in loc:
        if isinstance(part, int) and in_list:
            field += f"[{part}]"
            in_list = False
            expected = getattr(current, "EXPECTED", expected)
        elif isinstance(part, str) and current is not None and part in current.model_fields:
            info = current.model_fields[part]
            field = f"{field}.{part}" if field else part
            expected = info.description or expected
            current, in_list = _inner_model(info.annotation)
            if current is None and not in_list:
                return None, field, expected, depth + 1
        else:
            break
        depth += 1
    return current, field, expected, depth
