"""lvmdo's ``.xlsx`` tables (``trajectory.xlsx``, a DOE's ``cases.xlsx``) written by XlsxWriter:
sheets of rows of numbers, strings, booleans and empty cells, in the General number format (no
styles, formulas or column widths), which is what lvmdo's tables are.

Why XlsxWriter (it replaced a hand-written ECMA-376 writer on the standard library): it is a
write-only library without dependencies, and cheap to import. Measured with
``python -X importtime -c "import xlsxwriter"`` (Python 3.11, XlsxWriter 3.3.6, this machine):
41-70 ms cumulative in a fresh interpreter, of which ``decimal`` is 8 ms; 17-37 ms after numpy,
OpenMDAO and matplotlib are loaded, as they are when a report is written (openpyxl, the reader
the tests use, costs 170-360 ms). This module is itself imported only where a table is written.

What a reader sees, and what changed with the library: a number is written with 16 significant
digits (XlsxWriter's ``%.16G``; Excel shows 15), so a float reads back within 1 part in 10^15,
not bit for bit as the hand-written writer's ``repr`` did; strings go to the shared-strings part
(control characters as ``_xHHHH_`` escapes, longer than 32767 characters truncated, Excel's
limit); NaN, inf and None are empty cells.
"""
from __future__ import annotations

import math
import numbers
from pathlib import Path

import xlsxwriter
from xlsxwriter.utility import xl_col_to_name

__all__ = ["write_xlsx", "column_letter", "MAX_SHEET_NAME"]

#: Excel's limit on a sheet name (characters)
MAX_SHEET_NAME = 31
_BAD_SHEET_CHARS = '[]:*?/\\'


def column_letter(k: int) -> str:
    """0 -> A, 25 -> Z, 26 -> AA (the column part of a cell reference)."""
    return xl_col_to_name(k)


def _check_sheet_names(names) -> None:
    if not names:
        raise ValueError("an xlsx workbook needs at least one sheet")
    seen = set()
    for name in names:
        if (not 1 <= len(name) <= MAX_SHEET_NAME or any(c in name for c in _BAD_SHEET_CHARS)
                or name.startswith("'") or name.endswith("'") or name.lower() in seen):
            raise ValueError(f"invalid or repeated sheet name {name!r} (allowed: 1-31 characters, "
                             "unique, none of []:*?/\\, not starting or ending with ')")
        seen.add(name.lower())


def _write_cell(ws, i: int, k: int, v) -> None:
    if v is None:
        return
    if isinstance(v, bool):
        ws.write_boolean(i, k, v)
    elif isinstance(v, numbers.Real):  # int, float and numpy's scalars
        if math.isfinite(v):  # no NaN/inf in a spreadsheet: an empty cell
            ws.write_number(i, k, float(v))
    else:  # write_string, not write: a text starting with "=" stays text, not a formula
        ws.write_string(i, k, str(v))


def write_xlsx(path: str | Path, sheets) -> Path:
    """Write ``sheets`` (``[(name, rows), ...]``, rows = lists of cell values: a real number
    (Python's or numpy's), str, bool or None for an empty cell; other values are written as their
    ``str``) to ``path``.

    Sheet names must be unique (case-insensitively), 1-31 characters, without ``[]:*?/\\``."""
    sheets = [(str(name), rows) for name, rows in sheets]
    _check_sheet_names([name for name, _ in sheets])
    path = Path(path)
    # in_memory: the parts are zipped from memory, no temporary files (several ranks may write)
    wb = xlsxwriter.Workbook(str(path), {"in_memory": True})
    for name, rows in sheets:
        ws = wb.add_worksheet(name)
        for i, row in enumerate(rows):
            for k, v in enumerate(row):
                _write_cell(ws, i, k, v)
    wb.close()
    return path
