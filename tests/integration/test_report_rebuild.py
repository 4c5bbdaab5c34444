"""``lvmdo report RUN_DIR`` rebuilds report.md / report.html / plots from the recorded data:
the rebuilt markdown equals the one the run wrote (same numbers from summary.json + CSV)."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from lvmdo.reports.rebuild import rebuild_report
from lvmdo.reports.study_file import write_study_file
from lvmdo.reports.trajectory_figures import PLOT_NAMES
from lvmdo.reports.trajectory_report import write_report
from lvmdo.study import load_study

sys.path.insert(0, str(Path(__file__).parent))
from report_fixtures import ROOT, STUDY, synthetic_result  # noqa: E402


def lvmdo(*args):
    env = dict(os.environ, OPENMDAO_USE_MPI="0")
    return subprocess.run([sys.executable, "-m", "lvmdo", *args], cwd=ROOT, capture_output=True, text=True,
                          env=env, timeout=600)


def _drop_reports(run_dir: Path):
    for name in ("report.md", "report.html"):
        (run_dir / name).unlink()
    shutil.rmtree(run_dir / "plots", ignore_errors=True)


def test_staging_run_rebuilt_identically_by_the_cli(tmp_path):
    p = lvmdo("staging", "studies/table3_2_2stage_150kg.toml", "--json", "--quiet", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    run_dir = Path(json.loads(p.stdout)["run_dir"])
    assert (run_dir / "study.toml").is_file()
    md = (run_dir / "report.md").read_text()
    _drop_reports(run_dir)
    p = lvmdo("report", str(run_dir))
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == f"report: {run_dir / 'report.html'}"
    assert (run_dir / "report.md").read_text() == md
    for stem in ("glom_vs_stages", "glom_vs_delta_v", "glom_vs_payload"):  # thesis Figs 3.6-3.8
        assert (run_dir / "plots" / f"{stem}.png").stat().st_size > 1000
    assert md.count("![Fig 3.") == 3 and (run_dir / "report.html").read_text().count("data:image/png") == 3


def test_trajectory_report_rebuilt_from_csv_equals_the_original(tmp_path):
    """The solution read back from trajectory.csv (repr precision) gives the same report.md and the
    same figure set; the study comes from study.toml."""
    study = load_study(STUDY)
    write_study_file(study, tmp_path)
    result = synthetic_result()
    write_report(result, study, tmp_path)
    md = (tmp_path / "report.md").read_text()
    csv_before = (tmp_path / "trajectory.csv").read_text()
    _drop_reports(tmp_path)
    files = rebuild_report(tmp_path)
    assert (tmp_path / "report.md").read_text() == md
    assert (tmp_path / "trajectory.csv").read_text() == csv_before
    assert {p.stem for p in (tmp_path / "plots").glob("*.png")} == set(PLOT_NAMES)
    assert tmp_path / "report.html" in files


def test_rebuild_without_study_file_uses_the_recorded_launch_longitude(tmp_path):
    """An old run directory (no study.toml): the report is rebuilt without the inputs section,
    and the longitudes in trajectory.csv are the same as the run's (site longitude recovered
    from the CSV's two longitude columns)."""
    study = load_study(STUDY)
    write_report(synthetic_result(), study, tmp_path)
    csv_before = (tmp_path / "trajectory.csv").read_text()
    _drop_reports(tmp_path)
    rebuild_report(tmp_path)
    assert (tmp_path / "trajectory.csv").read_text() == csv_before
    md = (tmp_path / "report.md").read_text()
    assert "## Inputs" not in md and "### Target orbit vs achieved" in md


def test_report_of_a_directory_that_is_not_a_run_is_a_one_line_error(tmp_path):
    p = lvmdo("report", str(tmp_path))
    assert p.returncode == 2
    assert p.stderr.strip().splitlines() == [f"error: {tmp_path}: not a run directory (no summary.json) "
                                             "(allowed: a directory written by lvmdo run)"]
    p = lvmdo("report", str(tmp_path / "nope"))
    assert p.returncode == 2 and "no such run directory" in p.stderr
