"""TOML text of Python values, written by tomlkit: the inline values of ``--set KEY=VALUE``
strings (DOE cases) and the documents of a run's recorded ``study.toml``
(lvmdo.reports.study_file).

Why tomlkit, not tomli-w (measured with ``python -X importtime``, Python 3.11, this machine):
tomli-w 1.2 imports in 1.8 ms and tomlkit 0.15 in 18-21 ms (6 ms once numpy, OpenMDAO, matplotlib
and pydantic are loaded, as in a trajectory, design or DOE run; a staging run, which loads no
OpenMDAO, pays the 18-21 ms, measured 31 ms at load 4 in its importtime), but tomli-w has no public writer of
an inline value, and it writes every array one element per line, so ``[5.4, "deg"]`` would become
four lines: a ``--set`` argument, a DOE case label and a DOE design's fingerprint need the value
on one line, and a recorded study's ``[value, "unit"]`` pairs and number tables read best the way
they are written in a study file. tomlkit writes both forms, and comments (the document header).

None values are left out (TOML has no null), in tables and in the inline tables of arrays.
"""
from __future__ import annotations

import tomlkit

__all__ = ["toml_value", "toml_document"]


def _without_none(value):
    """``value`` with None left out of every table (keys as strings), tuples as lists."""
    if isinstance(value, dict):
        return {str(k): _without_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [_without_none(v) for v in value]
    return value


def _inline(value):
    if isinstance(value, dict):
        table = tomlkit.inline_table()
        table.update({k: _inline(v) for k, v in value.items()})
        return table
    if isinstance(value, list):
        array = tomlkit.array()
        array.extend(_inline(v) for v in value)
        return array
    return tomlkit.item(value)


def toml_value(value) -> str:
    """``value`` as a TOML inline value on one line (what TOML, and ``--set KEY=<this>``, parse
    back to ``value``): bool, int, float (nan, inf), str, list/tuple, dict as an inline table."""
    try:
        return _inline(_without_none(value)).as_string()
    except (TypeError, ValueError) as exc:  # tomlkit's ConvertError is a TypeError and ValueError
        raise TypeError(f"cannot write {type(value).__name__} as a TOML value: {exc}") from None


def toml_document(data: dict, header: str = "") -> str:
    """A TOML document of ``data``: scalars and arrays as ``key = value``, dicts as ``[tables]``,
    non-empty lists of dicts as ``[[arrays of tables]]``; ``header`` as leading ``#`` comments."""
    doc = tomlkit.document()
    for line in header.splitlines():
        doc.add(tomlkit.comment(line) if line else tomlkit.comment(""))
    if header:
        doc.add(tomlkit.nl())
    doc.update(_without_none(data))
    return doc.as_string()
