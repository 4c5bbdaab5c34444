"""report.html of a DOE (lvmdo.reports.doe_report.write_doe_html): one self-contained page with the
trade plots, the factors and the case table (failed cases highlighted, links to case reports),
rendered by headless Chromium; ``lvmdo report DOE_RUN_DIR`` rebuilds it from the records."""
import base64
import json
import re
import sys
from pathlib import Path

import pytest

from lvmdo.cli import main
from lvmdo.study import load_study

sys.path.insert(0, str(Path(__file__).parent))
from report_fixtures import PROBE, ROOT, have_chromium, page_errors, run_chromium  # noqa: E402,F401
from test_doe import TABLE_3_2_CASES, _failing_hook, write_doe  # noqa: E402

TRADE = ROOT / "studies" / "doe_staging_trade.toml"   # 11 x 11 x 3 = 363 staging optima


@pytest.fixture(scope="module")
def trade_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("doe_html")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["doe", str(TRADE), "--out", str(out), "--quiet", "--json"])
    assert code == 0
    return Path(json.loads(buf.getvalue())["run_dir"])


def _case_rows(page: str) -> list[str]:
    body = page[page.index('<table id="case-table">'):]
    body = body[:body.index("</table>")]
    return re.findall(r"<tr(?: class=\"failed\")?><td>", body)


def test_trade_report_html_is_self_contained(trade_run):
    page = (trade_run / "report.html").read_text()
    imgs = re.findall(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    pngs = {p.read_bytes() for p in (trade_run / "plots").glob("*.png")}
    assert len(imgs) == len(pngs) == 1  # the GLOM contours over (Isp, eps), one panel per stage count
    assert {base64.b64decode(b) for b in imgs} == pngs
    assert not re.search(r'<img src="(?!data:)', page)
    for title in ("Solver status", "Design", "Plots", "Factors", "Case table", "Study inputs"):
        assert f"<h2>{title}</h2>" in page, title
    assert len(_case_rows(page)) == 363 and 'class="failed"' not in page.split('<table id="case-table">')[1]
    # the factors with their levels (11 Isp, 11 eps, 3 stage counts) and every case's status
    assert re.search(r"<th>staging.isp.\*</th><td>11</td>", page)
    assert re.search(r"<th>stages</th><td>3</td>", page)
    assert page.count("<td>optimal</td>") >= 363
    # a number of the table, thesis Table 3.2-type optimum: 2 stages, Isp 300 s, eps 0.1 recomputed by
    # the Lagrange staging of the same mission (150 kg, 8007.14 m/s)
    from lvmdo.staging import optimal_staging

    g = 150.0 + float(sum(optimal_staging([300.0, 300.0], [0.1, 0.1], 150.0, 8007.14).stage_mass))
    import csv

    with open(trade_run / "cases.csv", newline="", encoding="utf-8") as fh:
        row = next(r for r in csv.DictReader(fh) if (float(r["staging.isp.* [s]"]), float(r["staging.structural_ratio.*"]),
                                                     r["stages"]) == (300.0, 0.1, "2"))
    glom = float(row["glom"])
    assert glom == pytest.approx(g, rel=1e-9)
    assert f"{glom:.6g}" in page


def test_report_command_rebuilds_the_doe_page(trade_run, capsys):
    before = (trade_run / "report.html").read_text()
    for name in ("report.html", "report.md"):
        (trade_run / name).unlink()
    for p in (trade_run / "plots").glob("*.png"):
        p.unlink()
    assert main(["report", str(trade_run)]) == 0
    assert "report.html" in capsys.readouterr().out
    after = (trade_run / "report.html").read_text()
    strip = lambda t: re.sub(r"base64,[A-Za-z0-9+/=]+", "", t)  # noqa: E731 - PNG bytes may differ
    assert strip(after) == strip(before)
    assert len(re.findall(r'<img src="data:image/png', after)) == 1


def test_report_command_refuses_an_edited_design(trade_run, tmp_path, capsys):
    manifest = json.loads((trade_run / "doe.json").read_text())
    run = tmp_path / "copy"
    import shutil

    shutil.copytree(trade_run, run)
    (run / "doe.json").write_text(json.dumps(dict(manifest, fingerprint="0" * 24)))
    assert main(["report", str(run)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "doe.json" in err[0] and "differs" in err[0]


def test_failed_case_highlighted_and_case_reports_linked(tmp_path):
    from lvmdo.pipeline.doe import run_doe

    body = TABLE_3_2_CASES.replace('unset = ["staging.sweeps"]', 'unset = ["staging.sweeps"]\ncase_reports = true')
    body = body[:body.index("[[doe.cases]]\n\"staging.isp\" = [[360, 450, 400]")]  # the first 3 cases
    study = load_study(write_doe(tmp_path, body))
    hook, _ = _failing_hook(1, RuntimeError("injected failure"))
    outcome = run_doe(study, tmp_path / "r", solve_hook=hook)
    run = outcome.run_dir
    page = (run / "report.html").read_text()
    table = page.split('<table id="case-table">')[1].split("</table>")[0]
    failed = re.findall(r'<tr class="failed">(.*?)</tr>', table)
    assert len(failed) == 1 and "<td>1</td>" in failed[0] and "injected failure" in failed[0]
    assert "NOT CONVERGED" in page  # the DOE banner: one case failed
    links = re.findall(r'href="(cases/case_\d{4}/report.html)"', table)
    assert links == ["cases/case_0000/report.html", "cases/case_0002/report.html"]
    assert all((run / link).is_file() for link in links)


def test_chromium_renders_the_doe_report(trade_run, tmp_path, have_chromium):  # noqa: F811 (have_chromium: a pytest fixture)
    page = trade_run / "report.html"
    probe = trade_run / "probe.html"
    probe.write_text(page.read_text().replace("</body>", PROBE + "</body>"))
    try:
        p = run_chromium(probe, dump_dom=True)
    finally:
        probe.unlink()
    assert p.returncode == 0, p.stderr[-3000:]
    m = re.search(r'data-probe="([^"]+)"', p.stdout)
    assert m, p.stdout[:2000]
    info = json.loads(m.group(1).replace("&quot;", '"'))
    assert info["n"] == 1 and info["complete"] and info["missing"] == 0
    assert all(w >= 600 and h >= 300 for w, h in info["sizes"]), info["sizes"]  # the contour figure decoded
    assert not page_errors(p.stderr), page_errors(p.stderr)
    shot = tmp_path / "doe_report.png"
    p = run_chromium(page, screenshot=shot, size=(1200, 3000))
    assert p.returncode == 0 and shot.is_file(), p.stderr[-3000:]
    from PIL import Image

    colours = Image.open(shot).convert("RGB").getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 500  # the contour plot's colours, not a blank page
