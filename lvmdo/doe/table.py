"""The case table, rebuilt from the recorded cases (OpenMDAO CaseReader over ``records/*.db``).

``cases.csv`` and ``cases.xlsx`` (one ``cases`` sheet, :mod:`lvmdo.writers`): one row per recorded case in case order, the
factor columns as written in the DOE file (a ``[value, "unit"]`` factor's column carries the
unit), status, the numbers of the case and the ``--set`` arguments that reproduce it. Both are
written to a temporary name and renamed, so a reader never sees half a table.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from lvmdo.study.doe_design import NUMERIC
from lvmdo.writers import write_csv, write_xlsx

RECORDS = "records"
#: columns whose values depend on the machine, not on the design (left out of comparisons)
TIMING_COLUMNS = ("wall_time [s]", "run_dir")


def record_files(doe_dir: Path) -> list[Path]:
    return sorted(p for p in (Path(doe_dir) / RECORDS).glob("*.db") if p.is_file())


def read_records(doe_dir: Path) -> dict[int, dict]:
    """case index -> record, from every database of every attempt and rank (later ones win)."""
    import openmdao.api as om  # deferred: openmdao.api (0.5 s) only to read the case databases

    out: dict[int, dict] = {}
    for path in record_files(doe_dir):
        try:
            reader = om.CaseReader(str(path))
        except Exception:  # noqa: BLE001 - a database killed before its first commit holds no case
            continue
        for name in reader.list_cases("driver", recurse=False, out_stream=None):
            case = reader.get_case(name)
            try:
                text = case["record"]
            except KeyError:
                continue
            if text:
                rec = json.loads(text)
                out[int(rec["case"])] = rec
    return dict(sorted(out.items()))


def _cell(value, unit):
    """The value in the column of ``unit`` (None when the case gives the key in another unit)."""
    pair = isinstance(value, list) and len(value) == 2 and isinstance(value[1], str)
    if unit is not None:
        return value[0] if pair and value[1] == unit else None
    if pair:
        return None
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return value


def table_rows(design, records: dict[int, dict]) -> tuple[list[str], list[list]]:
    factor_cols = design.columns()
    columns = ["case"] + [f"{k} [{u}]" if u else k for k, u in factor_cols] + ["status"]
    columns += list(NUMERIC) + ["wall_time [s]", "message", "run_dir", "overrides"]
    rows = []
    for index, rec in records.items():
        row = [index] + [_cell(rec["factors"].get(k), u) for k, u in factor_cols] + [rec["status"]]
        row += [rec.get(k) for k in NUMERIC]
        row += [rec.get("wall_time"), rec.get("message", ""), rec.get("run_dir") or "",
                " ".join(f"--set '{o}'" for o in rec.get("overrides", []))]
        rows.append(row)
    return columns, rows


def _replace_atomically(path: Path, write) -> Path:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    write(tmp)
    os.replace(tmp, path)
    return path


def write_table(design, records: dict[int, dict], doe_dir: Path) -> list[Path]:
    columns, rows = table_rows(design, records)
    doe_dir = Path(doe_dir)
    files = [_replace_atomically(doe_dir / "cases.csv", lambda p: write_csv(p, columns, rows))]
    files.append(_replace_atomically(doe_dir / "cases.xlsx",
                                     lambda p: write_xlsx(p, [("cases", [columns, *rows])])))
    return files
