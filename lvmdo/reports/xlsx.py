"""A minimal ``.xlsx`` writer (Office Open XML spreadsheet, ECMA-376 Part 1) on the standard
library: sheets of rows of numbers, strings, booleans and empty cells, nothing else (no
styles, formulas or column widths), which is what lvmdo's tables are.

Why not openpyxl: importing it costs 0.2-1.0 s of CPU (about 300 modules) in every run, for a
file of a few thousand cells that this module writes in milliseconds.  The files open in
Excel, LibreOffice and openpyxl (tests/test_xlsx.py reads them back with openpyxl).

Package layout: ``[Content_Types].xml``, ``_rels/.rels``, ``xl/workbook.xml``,
``xl/_rels/workbook.xml.rels``, ``xl/styles.xml`` (the one default style) and one
``xl/worksheets/sheetN.xml`` per sheet; strings are inline (``t="inlineStr"``), so there is no
shared-strings part.
"""
from __future__ import annotations

import math
import zipfile
from pathlib import Path
from xml.sax.saxutils import escape

__all__ = ["write_xlsx", "column_letter", "MAX_SHEET_NAME"]

#: Excel's limit on a sheet name (characters)
MAX_SHEET_NAME = 31

_NS = "http://schemas.openxmlformats.org/spreadsheetml/2006/main"
_REL = "http://schemas.openxmlformats.org/officeDocument/2006/relationships"
_PKG_REL = "http://schemas.openxmlformats.org/package/2006/relationships"
_CT = "application/vnd.openxmlformats-officedocument.spreadsheetml"
_HEAD = '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'


def column_letter(k: int) -> str:
    """0 -> A, 25 -> Z, 26 -> AA (the column part of a cell reference)."""
    out = ""
    k += 1
    while k:
        k, r = divmod(k - 1, 26)
        out = chr(65 + r) + out
    return out


def _text(s: str) -> str:
    # XML 1.0 has no place for most control characters; a spreadsheet cell does not need them
    s = "".join(c for c in s if c >= " " or c in "\t\n\r")
    return escape(s, {'"': "&quot;"})


def _cell(ref: str, v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return f'<c r="{ref}" t="b"><v>{int(v)}</v></c>'
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        x = float(v)
        if not math.isfinite(x):  # no NaN/inf in a spreadsheet: an empty cell
            return ""
        return f'<c r="{ref}"><v>{v if isinstance(v, int) else repr(x)}</v></c>'
    return f'<c r="{ref}" t="inlineStr"><is><t xml:space="preserve">{_text(str(v))}</t></is></c>'


def _sheet_xml(rows) -> str:
    parts = [_HEAD, f'<worksheet xmlns="{_NS}"><sheetData>']
    letters: list[str] = []
    for i, row in enumerate(rows, start=1):
        row = list(row)
        while len(letters) < len(row):
            letters.append(column_letter(len(letters)))
        cells = "".join(_cell(f"{letters[k]}{i}", v) for k, v in enumerate(row))
        parts.append(f'<row r="{i}">{cells}</row>')
    parts.append("</sheetData></worksheet>")
    return "".join(parts)


def write_xlsx(path: str | Path, sheets) -> Path:
    """Write ``sheets`` (``[(name, rows), ...]``, rows = lists of cell values: int, float, str,
    bool or None for an empty cell; other values are written as their ``str``) to ``path``.

    Sheet names must be unique (case-insensitively), 1-31 characters, without ``[]:*?/\\``."""
    sheets = [(str(name), rows) for name, rows in sheets]
    if not sheets:
        raise ValueError("an xlsx workbook needs at least one sheet")
    seen = set()
    for name, _ in sheets:
        if not 1 <= len(name) <= MAX_SHEET_NAME or any(c in name for c in '[]:*?/\\') or name.lower() in seen:
            raise ValueError(f"invalid or repeated sheet name {name!r} (allowed: 1-31 characters, "
                             "unique, none of []:*?/\\)")
        seen.add(name.lower())
    n = len(sheets)
    content_types = (
        _HEAD + '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
        '<Default Extension="xml" ContentType="application/xml"/>'
        f'<Override PartName="/xl/workbook.xml" ContentType="{_CT}.sheet.main+xml"/>'
        f'<Override PartName="/xl/styles.xml" ContentType="{_CT}.styles+xml"/>'
        + "".join(f'<Override PartName="/xl/worksheets/sheet{k}.xml" ContentType="{_CT}.worksheet+xml"/>'
                  for k in range(1, n + 1))
        + "</Types>")
    root_rels = (_HEAD + f'<Relationships xmlns="{_PKG_REL}">'
                 f'<Relationship Id="rId1" Type="{_REL}/officeDocument" Target="xl/workbook.xml"/>'
                 "</Relationships>")
    workbook = (_HEAD + f'<workbook xmlns="{_NS}" xmlns:r="{_REL}"><sheets>'
                + "".join(f'<sheet name="{_text(name)}" sheetId="{k}" r:id="rId{k}"/>'
                          for k, (name, _) in enumerate(sheets, start=1))
                + "</sheets></workbook>")
    workbook_rels = (_HEAD + f'<Relationships xmlns="{_PKG_REL}">'
                     + "".join(f'<Relationship Id="rId{k}" Type="{_REL}/worksheet" Target="worksheets/sheet{k}.xml"/>'
                               for k in range(1, n + 1))
                     + f'<Relationship Id="rId{n + 1}" Type="{_REL}/styles" Target="styles.xml"/>'
                     "</Relationships>")
    styles = (_HEAD + f'<styleSheet xmlns="{_NS}">'
              '<fonts count="1"><font><sz val="11"/><name val="Calibri"/></font></fonts>'
              '<fills count="2"><fill><patternFill patternType="none"/></fill>'
              '<fill><patternFill patternType="gray125"/></fill></fills>'
              '<borders count="1"><border><left/><right/><top/><bottom/><diagonal/></border></borders>'
              '<cellStyleXfs count="1"><xf numFmtId="0" fontId="0" fillId="0" borderId="0"/></cellStyleXfs>'
              '<cellXfs count="1"><xf numFmtId="0" fontId="0" fillId="0" borderId="0" xfId="0"/></cellXfs>'
              '<cellStyles count="1"><cellStyle name="Normal" xfId="0" builtinId="0"/></cellStyles>'
              "</styleSheet>")
    path = Path(path)
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=6) as zf:
        zf.writestr("[Content_Types].xml", content_types)
        zf.writestr("_rels/.rels", root_rels)
        zf.writestr("xl/workbook.xml", workbook)
        zf.writestr("xl/_rels/workbook.xml.rels", workbook_rels)
        zf.writestr("xl/styles.xml", styles)
        for k, (_, rows) in enumerate(sheets, start=1):
            zf.writestr(f"xl/worksheets/sheet{k}.xml", _sheet_xml(rows))
    return path
