"""Plain file writers shared by every report: JSON summary, CSV tables, markdown tables, and
the ``.xlsx`` tables.

The ``.xlsx`` tables (``trajectory.xlsx``, a DOE's ``cases.xlsx``) are written by XlsxWriter:
sheets of rows of numbers, strings, booleans and empty cells, in the General number format (no
styles, formulas or column widths), which is what lvmdo's tables are.

Why XlsxWriter (it replaced a hand-written ECMA-376 writer on the standard library): it is a
write-only library without dependencies, and cheap to import. Measured with
``python -X importtime -c "import xlsxwriter"`` (Python 3.11, XlsxWriter 3.3.6, this machine):
41-70 ms cumulative in a fresh interpreter, of which ``decimal`` is 8 ms; 17-37 ms after numpy,
OpenMDAO and matplotlib are loaded, as they are when a report is written (openpyxl, the reader
the tests use, costs 170-360 ms). XlsxWriter is imported by :func:`write_xlsx` only, so that
the runs that write no workbook (``lvmdo staging``) do not pay for it.

What a reader sees, and what changed with the library: a number is written with 16 significant
digits (XlsxWriter's ``%.16G``; Excel shows 15), so a float reads back within 1 part in 10^15,
not bit for bit as the hand-written writer's ``repr`` did; strings go to the shared-strings part
(control characters as ``_xHHHH_`` escapes, longer than 32767 characters truncated, Excel's
limit); NaN, inf and None are empty cells.
"""
from __future__ import annotations

import csv
import json
import math
import numbers
from pathlib import Path

import numpy as np


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def to_json(summary: dict) -> str:
    return json.dumps(_jsonable(summary), indent=2, sort_keys=False)


def write_json(path: Path, summary: dict) -> Path:
    path.write_text(to_json(summary) + "\n", encoding="utf-8")
    return path


def write_csv(path: Path, columns: list[str], rows: list[list]) -> Path:
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for row in rows:
            w.writerow([_fmt_csv(v) for v in row])
    return path


def _fmt_csv(v):
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return v


def md_table(columns: list[str], rows: list[list], fmt: str = ".6g") -> str:
    def cell(v):
        if isinstance(v, (float, np.floating)):
            return format(float(v), fmt)
        return str(v)

    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def finite_number(x):
    """float(x) if x is a finite real number, else None (bools and None are not numbers)."""
    if isinstance(x, bool) or x is None:
        return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


# ----------------------------------------------------------------------------- xlsx
#: Excel's limit on a sheet name (characters)
MAX_SHEET_NAME = 31
_BAD_SHEET_CHARS = '[]:*?/\\'


def column_letter(k: int) -> str:
    """0 -> A, 25 -> Z, 26 -> AA (the column part of a cell reference)."""
    from xlsxwriter.utility import xl_col_to_name  # deferred: XlsxWriter's import time (see the module docstring)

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
    import xlsxwriter  # deferred: its import time, paid only by the runs that write a workbook (module docstring)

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
