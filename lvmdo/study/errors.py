"""Turn a pydantic ValidationError into lvmdo's one-line StudyError."""
from __future__ import annotations

import typing

from pydantic import BaseModel, ValidationError

from lvmdo.errors import StudyError
from lvmdo.study.fields import SIUnit

_RANGE_WORDS = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}


def _unwrap_model(annotation):
    """The BaseModel class inside an annotation (Optional[M], list[M], dict[str, M]), if any."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _unwrap_model(arg)
        if found is not None:
            return found
    return None


def _walk(model: type[BaseModel], loc: tuple):
    """Follow ``loc`` through nested models; return (owning model, FieldInfo or None)."""
    owner, info = model, None
    for part in loc:
        if isinstance(part, int) or owner is None:
            continue
        fields = owner.model_fields
        if part not in fields:
            return owner, None
        info = fields[part]
        owner = _unwrap_model(info.annotation)
    return owner, info


def _unit_of(info) -> str | None:
    if info is None:
        return None
    for meta in info.metadata:
        if isinstance(meta, SIUnit):
            return meta.unit
    return None


def _dotted(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _allowed_from_ctx(err: dict, unit: str | None) -> str | None:
    ctx = err.get("ctx") or {}
    parts = [f"{_RANGE_WORDS[k]} {ctx[k]}" for k in ("gt", "ge", "lt", "le") if k in ctx]
    if parts:
        return " and ".join(parts) + (f" {unit}" if unit else "")
    if "expected" in ctx:
        return str(ctx["expected"])
    if "min_length" in ctx:
        return f"at least {ctx['min_length']} item(s)"
    return None


def study_error_from_validation(exc: ValidationError, model: type[BaseModel], prefix: str = "") -> StudyError:
    """The first error of ``exc`` as a StudyError naming the dotted field."""
    err = exc.errors(include_url=False)[0]
    loc = tuple(p for p in err["loc"] if p not in ("function-after", "function-before"))
    # list item errors report loc (..., field, index); keep index in the name
    field = _dotted(loc)
    if prefix:
        field = f"{prefix}.{field}" if field else prefix
    etype = err["type"]
    if etype == "extra_forbidden":
        owner, _ = _walk(model, loc[:-1])
        names = sorted(owner.model_fields) if owner is not None else []
        return StudyError(field, "unknown field", ", ".join(names) or None)
    if etype == "missing":
        return StudyError(field, "missing required field")
    if etype == "literal_error":  # strategy, guess kind, atmosphere, ...: name the allowed values once
        expected = (err.get("ctx") or {}).get("expected", "")
        return StudyError(field, f"unknown value {err.get('input')!r}", expected.replace(" or ", ", ").replace("'", ""))
    # find the field info (skip trailing list indices)
    field_loc = loc
    while field_loc and isinstance(field_loc[-1], int):
        field_loc = field_loc[:-1]
    _, info = _walk(model, field_loc)
    unit = _unit_of(info)
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    allowed = _allowed_from_ctx(err, unit)
    if allowed is None and info is not None and info.description and etype in ("value_error", "assertion_error"):
        allowed = None
    return StudyError(field, msg[0].lower() + msg[1:] if msg else etype, allowed)
