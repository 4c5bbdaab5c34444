"""Building blocks of the study schema: quantities with units, and a strict base model.

``Quantity("kg", gt=0)`` is a float field that accepts ``12.5`` (SI) or ``[12.5, "t"]`` and
stores kilograms; ``QuantityList("s", gt=0)`` is the list form (``[[270, 305], "s"]``).
The unit and range live in the field metadata so that errors can name them.

``OrderedPair("s", ge=0)`` is a ``[lower, upper]`` pair (``[[60, 900], "s"]`` or ``[60, 900]``),
checked as one field: exactly two values, each within the item range, and lower < upper
(``allow_equal=True``: lower <= upper). Every (lower, upper) pair of the schema uses it
(``objective.plsf_bounds``, ``phases[k].duration_bounds``, the staging sweep ranges); a new
bound pair (vehicle design bounds: burn time, thrust, ...) should too, so a reversed pair is
always the one-line error ``field: lower bound 3 is above the upper bound 0.01 (allowed: ...)``.

``ComponentRef("motor" | "aero")`` is a catalog reference (``"P80FW"``, a path to a ``.toml``)
resolved by :func:`lvmdo.catalog.resolve_component` and stored as the absolute path; a path
relative to the study file needs the loader's validation context ``{"study_dirs": [...]}``.

A validator that knows what would have been accepted raises :func:`allowed_error`, which
:mod:`lvmdo.study.errors` turns into ``field: problem (allowed: ...)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field
from pydantic_core import PydanticCustomError

from lvmdo.catalog import UnknownComponent, resolve_component
from lvmdo.drivers.names import DRIVER_NAMES, UnknownDriver, validate_driver_name
from lvmdo.units import to_si


@dataclass(frozen=True)
class SIUnit:
    """Marker in field metadata: the SI unit the field is stored in."""

    unit: str | None

    def __call__(self, value):  # used as the BeforeValidator function
        return to_si(value, self.unit)


def _scalar_converter(unit):
    marker = SIUnit(unit)

    def convert(value):
        out = marker(value)
        if isinstance(out, list):
            raise ValueError("expected a single number, got a list")
        return out

    return marker, convert


def Quantity(unit: str | None, **constraints) -> Any:
    """A scalar float in ``unit`` (None: dimensionless) with pydantic range ``constraints``."""
    marker, convert = _scalar_converter(unit)
    return Annotated[float, BeforeValidator(convert), marker, Field(**constraints)]


def QuantityList(unit: str | None, min_length: int = 1, **item_constraints) -> Any:
    """A list of floats in ``unit`` with per-item range constraints."""
    marker = SIUnit(unit)

    def convert(value):
        out = marker(value)
        return out if isinstance(out, list) else [out]

    item = Annotated[float, Field(**item_constraints)]
    return Annotated[list[item], BeforeValidator(convert), marker, Field(min_length=min_length)]


def allowed_error(problem: str, allowed: str) -> PydanticCustomError:
    """A validation error whose one-line form is ``field: problem (allowed: allowed)``."""
    return PydanticCustomError("lvmdo_value", "{problem}", {"problem": problem, "expected": allowed})


def _fmt(value: float, unit: str | None) -> str:
    return f"{value:g}" + (f" {unit}" if unit else "")


def OrderedPair(unit: str | None, allow_equal: bool = False, **item_constraints) -> Any:
    """A ``[lower, upper]`` pair of floats in ``unit``, item range ``item_constraints``, lower < upper."""
    marker = SIUnit(unit)
    relation = "<=" if allow_equal else "<"
    allowed = f"[lower, upper] with lower {relation} upper"

    def convert(value):
        out = marker(value)
        if not isinstance(out, list) or len(out) != 2:
            got = len(out) if isinstance(out, list) else 1
            raise allowed_error(f"needs two values, got {got}", allowed)
        return out

    def ordered(pair):
        lo, hi = pair
        if lo > hi or (lo == hi and not allow_equal):
            where = "above" if lo > hi else "equal to"
            raise allowed_error(f"lower bound {_fmt(lo, unit)} is {where} the upper bound {_fmt(hi, unit)}", allowed)
        return pair

    item = Annotated[float, Field(**item_constraints)]
    return Annotated[list[item], BeforeValidator(convert), AfterValidator(ordered), marker]


def ComponentRef(kind: str) -> Any:
    """A motor (``kind='motor'``) or C_D table (``'aero'``) reference, stored as its absolute path."""

    def resolve(value: str, info) -> str:
        dirs = (info.context or {}).get("study_dirs", ()) if info.context else ()
        try:
            return str(resolve_component(value, kind, dirs))
        except UnknownComponent as exc:
            raise allowed_error(exc.problem, exc.allowed) from None

    return Annotated[str, AfterValidator(resolve)]


def DriverName() -> Any:
    """An optimizer name :func:`lvmdo.drivers.make_driver` accepts (case-insensitive, aliases)."""

    def check(value: str) -> str:
        try:
            validate_driver_name(value)
        except UnknownDriver:
            raise allowed_error(f"unknown driver '{value}'", ", ".join(DRIVER_NAMES)) from None
        return value

    return Annotated[str, AfterValidator(check)]


class StrictModel(BaseModel):
    """Base of every study-file table: unknown keys are errors, values validated on assignment."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False)
