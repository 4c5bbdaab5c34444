"""The study-file reference, read from the pydantic schema itself (no Sphinx needed here).

:func:`sections` walks :class:`lvmdo.study.schema.Study` depth-first through ``model_fields``
and returns one :class:`Section` per TOML table (``[vehicle]``, ``[[vehicle.stages]]``,
``[design.decoupled]``, ``[reference.<key>]``, ...), each with one :class:`FieldRow` per field:
its type, SI unit (from the :class:`lvmdo.study.fields.SIUnit` marker of ``Quantity``,
``QuantityList`` and ``OrderedPair``), allowed range (pydantic's ``gt/ge/lt/le``, lengths,
patterns, ``Literal`` choices), default and description. The Sphinx extension
``lvmdo_studyref`` renders them; ``tests/unit/test_docs_reference.py`` checks that every field of
every schema model is covered, so the reference cannot drift from the code.
"""
from __future__ import annotations

import inspect
import math
import types
import typing
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal, Union, get_args, get_origin

import annotated_types as at
from pydantic import BaseModel
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined

from lvmdo.study.fields import SIUnit


@dataclass(frozen=True)
class FieldRow:
    """One field of one study-file table."""

    name: str
    type: str
    unit: str          # SI unit of a quantity, "1" dimensionless, "" not a quantity
    allowed: str       # range, length, pattern or choices ("" when anything of the type goes)
    default: str       # "required", "absent" (None) or the default value
    description: str
    table: str = ""    # the sub-table this field opens ("" for a value)


@dataclass
class Section:
    """One TOML table: its dotted path, its header as written in a study file, its fields."""

    path: str
    header: str
    model: type
    doc: str
    rows: list[FieldRow] = field(default_factory=list)


@dataclass
class _Info:
    unit: str | None = None
    quantity: bool = False
    allowed: list[str] = field(default_factory=list)
    description: str = ""
    special: str = ""     # 'pair', 'component', 'driver'


def _num(value: float, unit: str | None) -> str:
    text = f"{value:g}"
    if unit == "rad" and value != 0:
        text += f" ({math.degrees(value):g}°)"
    return text


_BOUNDS = ((at.Gt, "gt", ">"), (at.Ge, "ge", "≥"), (at.Lt, "lt", "<"), (at.Le, "le", "≤"))


def _constraint(meta, info: _Info, each: bool) -> None:
    prefix = "each item " if each else ""
    for cls, attr, sign in _BOUNDS:
        if isinstance(meta, cls):
            info.allowed.append(f"{prefix}{sign} {_num(getattr(meta, attr), info.unit)}")
            return
    if isinstance(meta, at.MinLen):
        info.allowed.append(f"at least {meta.min_length} item{'s' if meta.min_length != 1 else ''}"
                            if not each else "each item non-empty")
    elif isinstance(meta, at.MaxLen):
        info.allowed.append(f"at most {meta.max_length} items")
    elif hasattr(meta, "pattern") and isinstance(getattr(meta, "pattern"), str):
        info.allowed.append(f"matches {meta.pattern}")


def _meta(meta, info: _Info, each: bool) -> None:
    if isinstance(meta, SIUnit):
        info.unit, info.quantity = meta.unit, True
    elif isinstance(meta, FieldInfo):
        if meta.description and not info.description:
            info.description = meta.description
        for inner in meta.metadata:
            _constraint(inner, info, each)
    else:
        func = getattr(meta, "func", None)
        owner = getattr(func, "__qualname__", "").split(".<locals>")[0]
        if owner == "OrderedPair":
            info.special = "pair"
            closure = inspect.getclosurevars(func).nonlocals
            if "allow_equal" in closure:  # the ordering check (AfterValidator), not the converter
                info.allowed.insert(0, "lower ≤ upper" if closure["allow_equal"] else "lower < upper")
        elif owner == "ComponentRef":
            info.special = "component"
        elif owner == "DriverName":
            info.special = "driver"
        else:
            _constraint(meta, info, each)


_PRIMITIVE = {float: "number", int: "integer", str: "string", bool: "boolean", object: "any value"}


def _type(tp, info: _Info, each: bool = False) -> tuple[str, type | None, str]:
    """(type text, sub-model, container '' | 'list' | 'dict') of an annotation."""
    origin = get_origin(tp)
    if origin is Annotated:
        base, *metadata = get_args(tp)
        # units first: the constraints' text (degrees) depends on it
        for meta in sorted(metadata, key=lambda m: not isinstance(m, SIUnit)):
            _meta(meta, info, each)
        return _type(base, info, each)
    if origin in (Union, types.UnionType):
        args = [a for a in get_args(tp) if a is not type(None)]
        if len(args) == 1:
            return _type(args[0], info, each)
        parts = [_type(a, info, each) for a in args]
        model = next((p[1] for p in parts if p[1] is not None), None)
        return " or ".join(p[0] for p in parts), model, ""
    if origin is Literal:
        return "one of " + ", ".join(f'"{a}"' if isinstance(a, str) else repr(a) for a in get_args(tp)), None, ""
    if origin in (list, typing.List):
        (item,) = get_args(tp) or (Any,)
        text, model, _ = _type(item, info, each=True)
        if model is not None:
            return "array of tables", model, "list"
        if info.special == "pair":
            return "[lower, upper]", None, ""
        if info.quantity:
            return "list of quantities", None, ""
        return f"list of {text}s" if not text.startswith(("[", "list", "table")) else f"list of {text}", None, ""
    if origin is tuple:
        return "[" + ", ".join(_type(a, _Info())[0] for a in get_args(tp)) + "]", None, ""
    if origin in (dict, typing.Dict):
        key, value = get_args(tp)
        text, model, _ = _type(value, _Info())
        if model is not None:
            return f"table of {_type(key, _Info())[0]} → table", model, "dict"
        return f"table of {_type(key, _Info())[0]} → {text}", None, ""
    if inspect.isclass(tp) and issubclass(tp, BaseModel):
        return "table", tp, ""
    if tp is float and info.quantity:
        return "quantity", None, ""
    if tp is str and info.special == "component":
        return "catalog name or .toml path", None, ""
    if tp is str and info.special == "driver":
        return "driver name", None, ""
    if tp is Any:
        return "any value", None, ""
    return _PRIMITIVE.get(tp, getattr(tp, "__name__", str(tp))), None, ""


def _default(finfo: FieldInfo, unit: str | None) -> str:
    if finfo.is_required():
        return "required"
    if finfo.default_factory is not None:
        value = finfo.default_factory()
    else:
        value = finfo.default
    if value is None or value is PydanticUndefined:
        return "absent"
    if isinstance(value, BaseModel):
        return "the table's defaults"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return _num(value, unit)
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (list, dict)) and not value:
        return "[]" if isinstance(value, list) else "{}"
    return repr(value)


def _doc(model: type) -> str:
    doc = model.__dict__.get("__doc__")
    return inspect.cleandoc(doc) if doc else ""


def row(name: str, finfo: FieldInfo) -> tuple[FieldRow, type | None, str]:
    """The reference row of one field, with the sub-model it opens and how ('', 'list', 'dict')."""
    info = _Info()
    for meta in sorted(finfo.metadata, key=lambda m: not isinstance(m, SIUnit)):
        _meta(meta, info, False)
    text, model, container = _type(finfo.annotation, info)
    if info.special == "pair" and text == "list of quantities":
        text = "[lower, upper]"
    description = finfo.description or info.description
    if text == "string":  # a string's min_length is a length, not a number of items
        info.allowed = ["non-empty" if a == "at least 1 item" else a for a in info.allowed]
    unit = "" if not info.quantity else (info.unit or "1")
    return FieldRow(name=name, type=text, unit=unit, allowed="; ".join(dict.fromkeys(info.allowed)),
                    default=_default(finfo, info.unit), description=description or ""), model, container


def sections(root: type | None = None) -> list[Section]:
    """Every table of a study file, depth-first in field order, starting at ``root`` (Study)."""
    if root is None:
        from lvmdo.study.schema import Study as root  # noqa: N813  (the default root)
    out: list[Section] = []

    def walk(model: type, path: str, header: str) -> None:
        section = Section(path=path, header=header, model=model, doc=_doc(model))
        out.append(section)
        children = []
        for name, finfo in model.model_fields.items():
            r, sub, container = row(name, finfo)
            if sub is not None:
                child = f"{path}.{name}" if path else name
                if container == "list":
                    child_header = f"[[{child}]]"
                elif container == "dict":
                    child, child_header = f"{child}.<key>", f"[{child}.<key>]"
                else:
                    child_header = f"[{child}]"
                r = FieldRow(**{**r.__dict__, "table": child_header})
                children.append((sub, child, child_header))
            section.rows.append(r)
        for sub, child, child_header in children:
            walk(sub, child, child_header)

    walk(root, "", "(top level)")
    return out
