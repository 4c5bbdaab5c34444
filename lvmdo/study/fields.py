"""Building blocks of the study schema: quantities with units, and a strict base model.

``Quantity("kg", gt=0)`` is a float field that accepts ``12.5`` (SI) or ``[12.5, "t"]`` and
stores kilograms; ``QuantityList("s", gt=0)`` is the list form (``[[270, 305], "s"]``).
The unit and range live in the field metadata so that errors can name them.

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


def ComponentRef(kind: str) -> Any:
    """A motor (``kind='motor'``) or C_D table (``'aero'``) reference, stored as its absolute path."""

    def resolve(value: str, info) -> str:
        from lvmdo.catalog import UnknownComponent, resolve_component

        dirs = (info.context or {}).get("study_dirs", ()) if info.context else ()
        try:
            return str(resolve_component(value, kind, dirs))
        except UnknownComponent as exc:
            raise allowed_error(exc.problem, exc.allowed) from None

    return Annotated[str, AfterValidator(resolve)]


class StrictModel(BaseModel):
    """Base of every study-file table: unknown keys are errors, values validated on assignment."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False)
