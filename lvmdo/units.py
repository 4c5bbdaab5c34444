"""Quantities in study files: a bare number is SI, ``[value, "unit"]`` is converted to SI.

Conversion goes through OpenMDAO's unit system so study files and model variables share one
definition of every unit.
"""
from __future__ import annotations

import math
import re
from collections.abc import Sequence

from openmdao.utils.units import convert_units, is_compatible, valid_units


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


_UNIT_CHARS = re.compile(r"^[A-Za-z][A-Za-z0-9_*/()^.\- ]*$")


def _valid_unit(unit: str) -> bool:
    """A unit OpenMDAO knows; strings it would choke on (empty, odd characters) are invalid."""
    if not _UNIT_CHARS.match(unit):
        return False
    try:
        return bool(valid_units(unit))
    except Exception:  # OpenMDAO's parser evaluates the string; any failure means not a unit
        return False


def is_quantity_pair(value) -> bool:
    """True for ``[value, "unit"]`` (value a number or a list of numbers)."""
    return (
        isinstance(value, (list, tuple))
        and len(value) == 2
        and isinstance(value[1], str)
    )


def to_si(value, si_unit: str | None):
    """Convert a study-file value to ``si_unit``.

    Accepts a number, a list of numbers, or ``[number or list, "unit"]``. Raises ``ValueError``
    with a short message (the loader adds file and field) on a bad unit or a non-number.
    """
    unit = None
    if is_quantity_pair(value):
        value, unit = value
        if si_unit is None:
            if unit not in ("", "unitless", "-"):
                raise ValueError(f"unit '{unit}' given for a dimensionless value")
            unit = None
        else:
            if not _valid_unit(unit):
                raise ValueError(f"unknown unit '{unit}'")
            if not is_compatible(unit, si_unit):
                raise ValueError(f"unit '{unit}' is not compatible with '{si_unit}'")
    if _is_number(value):
        out = float(value) if unit is None else float(convert_units(float(value), unit, si_unit))
        if not math.isfinite(out):
            raise ValueError("value is not finite")
        return out
    if isinstance(value, Sequence) and not isinstance(value, str):
        items = list(value)
        if not all(_is_number(v) for v in items):
            raise ValueError("expected numbers")
        out = [float(v) if unit is None else float(convert_units(float(v), unit, si_unit)) for v in items]
        if not all(math.isfinite(v) for v in out):
            raise ValueError("value is not finite")
        return out
    raise ValueError(f"expected a number or [number, \"unit\"], got {type(value).__name__}")
