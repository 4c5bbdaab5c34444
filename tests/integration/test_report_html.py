"""report.html (lvmdo.reports.html): self-contained, status banner, study inputs, N2 link, and
rendered by headless Chromium without errors and with its figures; study.toml round trip."""
import base64
import json
import re
import sys
from pathlib import Path

import pytest

from lvmdo.reports.html import Section, status_section, table_section, write_html_report
from lvmdo.reports.study_file import dumps_toml, read_study_file, write_study_file
from lvmdo.reports.trajectory_figures import PLOT_NAMES
from lvmdo.reports.trajectory_report import write_report
from lvmdo.study import load_study

sys.path.insert(0, str(Path(__file__).parent))
from report_fixtures import PROBE, ROOT, STUDY, have_chromium, page_errors, run_chromium, synthetic_result  # noqa: E402,F401


@pytest.mark.parametrize("path", sorted((ROOT / "studies").glob("*.toml")), ids=lambda p: p.stem)
def test_recorded_study_reads_back_equal(path, tmp_path):
    """study.toml is the resolved study: loading it gives the same validated Study (SI values)."""
    study = load_study(path)
    write_study_file(study, tmp_path)
    assert read_study_file(tmp_path) == study


def test_recorded_study_keeps_overrides(tmp_path):
    study = load_study(STUDY, ["vehicle.payload_mass=[4.5, \"t\"]", "phases.3.segments=12"])
    write_study_file(study, tmp_path)
    again = read_study_file(tmp_path)
    assert again.vehicle.payload_mass == 4500.0 and again.phases[3].segments == 12


def test_toml_writer_quotes_keys_and_nests_tables():
    import tomllib

    doc = {"a": 1.5, "s": "x\"y", "t": {"k.dot": [1, 2], "inner": {"b": True}}, "arr": [{"n": 1}, {"n": 2, "m": {}}],
           "none": None, "inf": float("inf")}
    back = tomllib.loads(dumps_toml(doc, "header"))
    assert back == {"a": 1.5, "s": "x\"y", "t": {"k.dot": [1, 2], "inner": {"b": True}},
                    "arr": [{"n": 1}, {"n": 2, "m": {}}], "inf": float("inf")}


def _converged_report(tmp_path):
    study = load_study(STUDY)
    write_study_file(study, tmp_path)
    (tmp_path / "delta3_gto_out" / "reports").mkdir(parents=True)
    (tmp_path / "delta3_gto_out" / "reports" / "n2.html").write_text("<html><body>n2</body></html>")
    write_report(synthetic_result(), study, tmp_path)
    return tmp_path / "report.html"


def test_html_is_self_contained_with_every_figure(tmp_path):
    page = _converged_report(tmp_path).read_text()
    imgs = re.findall(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert len(imgs) == len(PLOT_NAMES) == len(list((tmp_path / "plots").glob("*.png")))
    pngs = {p.read_bytes() for p in (tmp_path / "plots").glob("*.png")}
    assert {base64.b64decode(b) for b in imgs} == pngs  # the files themselves, embedded
    assert not re.search(r'<img src="(?!data:)', page)  # nothing loaded from outside the page
    assert "OPTIMAL" in page and "NOT CONVERGED" not in page
    assert 'href="delta3_gto_out/reports/n2.html"' in page
    assert "Study inputs" in page and "payload_mass = 4164.0" in page  # the recorded study.toml
    assert "<table>" in page and "Target orbit vs achieved" in page


def test_html_not_converged_banner_has_status_and_violation(tmp_path):
    write_report(synthetic_result(status="not_converged"), load_study(STUDY), tmp_path)
    page = (tmp_path / "report.html").read_text()
    m = re.search(r'<div class="banner bad" id="status-banner">([^<]*)</div>', page)
    assert m and m.group(1) == "NOT CONVERGED — status not_converged"
    assert "<th>max constraint violation</th><td>0.0325</td>" in page
    assert "Maximum Number of Iterations Exceeded." in page
    assert "no N2 diagram in this run" in page and "This run directory has no <code>study.toml</code>" in page


def test_extra_sections_for_other_kinds(tmp_path):
    """A later kind (design, doe) adds what its markdown lacks through extra_sections."""
    (tmp_path / "report.md").write_text("# DOE `x`\n\n## Cases\n\n| case | GLOM |\n|---|---|\n| 1 | 2 |\n")
    extra = [table_section("Case table", ["case", "status"], [[1, "optimal"], [2, "failed"]]),
             Section("Notes", "<p>free html</p>")]
    page = write_html_report(tmp_path, {"status": "optimal", "kind": "doe", "study": "x"}, extra).read_text()
    order = [page.index(f'<h2>{t}</h2>') for t in ("Solver status", "Cases", "Case table", "Notes", "Study inputs",
                                                  "Run directory")]
    assert order == sorted(order)
    assert "<td>failed</td>" in page and "<title>lvmdo doe study x</title>" in page
    assert status_section({"status": "failed"}).html.count("FAILED") == 1


def test_chromium_renders_report_with_figures(tmp_path, have_chromium):  # noqa: F811 (have_chromium: a pytest fixture)
    page = _converged_report(tmp_path)
    # the page as written, with a probe script that records what the browser loaded
    probe = tmp_path / "probe.html"
    probe.write_text(page.read_text().replace("</body>", PROBE + "</body>"))
    p = run_chromium(probe, dump_dom=True)
    assert p.returncode == 0, p.stderr[-3000:]
    m = re.search(r'data-probe="([^"]+)"', p.stdout)
    assert m, p.stdout[:2000]
    info = json.loads(m.group(1).replace("&quot;", '"'))
    assert info["n"] == len(PLOT_NAMES) and info["complete"] and info["missing"] == 0
    # every figure decoded at the size it was drawn (700 x 420 px single plots, 1100 x 540 grid)
    assert all(w >= 600 and h >= 400 for w, h in info["sizes"]), info["sizes"]
    # no page error: nothing failed to load, no script error
    errors = page_errors(p.stderr)
    assert not errors, errors

    shot = tmp_path / "report.png"
    p = run_chromium(page, screenshot=shot, size=(1200, 6000))
    assert p.returncode == 0 and shot.is_file(), p.stderr[-3000:]
    from PIL import Image

    img = Image.open(shot).convert("RGB")
    assert img.size == (1200, 6000)
    # not blank: the page's figures put many colours on it (a blank or text-only page has few)
    colours = img.getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 500


def test_bad_input_found_by_the_solve_leaves_no_run_directory(tmp_path, monkeypatch):
    """study.toml is written before the solve; a StudyError from the solve (exit 2) must still
    leave nothing behind (the project's rule for bad input)."""
    from lvmdo.approaches import staging_study
    from lvmdo.errors import StudyError
    from lvmdo.pipeline import run_study

    def bad(study, run_dir, progress=None):
        assert (run_dir / "study.toml").is_file()
        raise StudyError("staging.parallel", "injected")

    monkeypatch.setattr(staging_study, "solve", bad)
    with pytest.raises(StudyError):
        run_study(load_study(ROOT / "studies" / "table3_2_3stage_150kg.toml"), tmp_path)
    assert list(tmp_path.rglob("*")) in ([], [tmp_path / "table3_2_3stage_150kg"])
