"""lvmdo.writers: the XlsxWriter tables, read back by an independent reader (openpyxl, when
installed) and by parsing the package's XML directly (ECMA-376 Part 1, SpreadsheetML)."""
import math
import xml.etree.ElementTree as ET
import zipfile

import pytest

from lvmdo.writers import column_letter, write_xlsx

NS = {"m": "http://schemas.openxmlformats.org/spreadsheetml/2006/main"}
ROWS = [["key", "value", "flag"],
        ["final_mass", 7529.702985421534, True],
        ["iterations", 28, False],
        ["tiny", 1.0e-300, None],
        ["nan is empty", math.nan, "a <b> & \"c\""],
        [None, -0.1, "ünïcode θ"]]


def test_column_letters():
    # ECMA-376 cell references: bijective base 26
    assert [column_letter(k) for k in (0, 25, 26, 51, 52, 701, 702)] == ["A", "Z", "AA", "AZ", "BA", "ZZ", "AAA"]


def test_read_back_with_openpyxl(tmp_path):
    openpyxl = pytest.importorskip("openpyxl")
    path = write_xlsx(tmp_path / "t.xlsx", [("summary", ROWS), ("phase_2", [["t [s]"], [0.5], [1.5]])])
    wb = openpyxl.load_workbook(path)
    assert wb.sheetnames == ["summary", "phase_2"]
    got = [list(r) for r in wb["summary"].iter_rows(values_only=True)]
    want = [[None if isinstance(v, float) and math.isnan(v) else v for v in r] for r in ROWS]
    assert len(got) == len(want)
    for g_row, w_row in zip(got, want):
        assert len(g_row) == len(w_row)
        for g, w in zip(g_row, w_row):
            if isinstance(w, float):
                # XlsxWriter writes numbers as %.16G: 16 significant digits, a relative error
                # of at most 5e-16 (half a unit in the 16th digit) plus half an ulp (1.1e-16)
                # when the reader parses it back
                assert isinstance(g, float) and g == pytest.approx(w, rel=1e-15, abs=0.0)
            else:
                assert g == w and type(g) is type(w)  # booleans stay booleans, ints ints
    assert [r[0] for r in wb["phase_2"].iter_rows(values_only=True)] == ["t [s]", 0.5, 1.5]


def test_package_xml(tmp_path):
    path = write_xlsx(tmp_path / "t.xlsx", [("a", ROWS)])
    with zipfile.ZipFile(path) as zf:
        assert zf.testzip() is None
        sheet = ET.fromstring(zf.read("xl/worksheets/sheet1.xml"))
        wb = ET.fromstring(zf.read("xl/workbook.xml"))
        strings = [si.find("m:t", NS).text for si in ET.fromstring(zf.read("xl/sharedStrings.xml"))]
    assert [s.get("name") for s in wb.find("m:sheets", NS)] == ["a"]
    cells = {c.get("r"): c for c in sheet.iter(f"{{{NS['m']}}}c")}
    assert float(cells["B2"].find("m:v", NS).text) == 7529.702985421534  # 16 digits: exact
    assert cells["C2"].get("t") == "b" and cells["C2"].find("m:v", NS).text == "1"
    assert "C4" not in cells and "B5" not in cells  # None and NaN: no cell
    # a string cell (t="s") holds its index in the shared-strings part
    assert cells["C5"].get("t") == "s"
    assert strings[int(cells["C5"].find("m:v", NS).text)] == 'a <b> & "c"'
    assert strings[int(cells["C6"].find("m:v", NS).text)] == "ünïcode θ"
    # no number format on any cell (General, as the tables were before XlsxWriter)
    assert all(c.get("s") is None for c in cells.values())


def test_formula_like_text_stays_text(tmp_path):
    openpyxl = pytest.importorskip("openpyxl")
    path = write_xlsx(tmp_path / "t.xlsx", [("a", [["=1+1", "--set 'a=1'"]])])
    ws = openpyxl.load_workbook(path)["a"]
    assert [ws["A1"].value, ws["B1"].value] == ["=1+1", "--set 'a=1'"]
    assert ws["A1"].data_type == "s"  # a string, not a formula


def test_bad_sheet_names(tmp_path):
    for sheets in ([], [("a/b", [])], [("x" * 32, [])], [("s", []), ("S", [])], [("'q", [])]):
        with pytest.raises(ValueError):
            write_xlsx(tmp_path / "t.xlsx", sheets)
