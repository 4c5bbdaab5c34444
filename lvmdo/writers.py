"""Plain file writers shared by every report: JSON summary, CSV tables, markdown tables."""
from __future__ import annotations

import csv
import json
import math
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
