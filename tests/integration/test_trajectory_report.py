"""Trajectory report: CSV/xlsx tables, PNG plots and report.md on a small synthetic solution."""
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from lvmdo.post.derived import derive
from lvmdo.reports.tables import history_table, write_trajectory_csv, write_trajectory_xlsx
from lvmdo.reports.trajectory_report import orbit_rows, write_report
from lvmdo.result import Result

sys.path.insert(0, str(Path(__file__).parent))
from test_post_derived import GTO, keplerian_solution  # noqa: E402

DEG = math.pi / 180.0
STUDY = Path(__file__).resolve().parents[2] / "studies" / "delta3_gto.toml"


def _summary(sol, status="optimal"):
    last = sol.phases[-1]
    return {
        "status": status, "objective": float(last["m"][-1]), "final_mass": float(last["m"][-1]),
        "payload_mass": sol.payload_mass, "glom": 9000.0, "final_time": float(last["time"][-1]),
        "phases": [{"name": p.name, "t0": float(p["time"][0]), "tf": float(p["time"][-1])} for p in sol.phases],
        "orbit": {"a": GTO["a"], "e": GTO["e"], "i": 28.5, "raan": 269.8, "argp": 130.5, "ta": 20.0},
        "nlp": {"driver": "ipopt", "iterations": 7, "n_vars": 100, "n_cons": 80,
                "max_violation": 1e-10, "wall_time": 0.5},
        "resimulation_error": {"position_error": 3.5},
        "reference": {"final_mass": {"value": 5001.0, "source": "made-up test value", "unit": "kg"}},
    }


@pytest.fixture(scope="module")
def synthetic():
    sol, _ = keplerian_solution(n=21)
    return sol, derive(sol, -80.6 * DEG)


def test_csv_has_units_in_headers_and_one_row_per_node(synthetic, tmp_path):
    sol, d = synthetic
    path = write_trajectory_csv(d, tmp_path / "trajectory.csv")
    with path.open() as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    assert header[:3] == ["phase", "time [s]", "r_x [m]"]
    for col in ("mass [kg]", "geodetic altitude [m]", "downrange [m]", "longitude [deg]",
                "geodetic latitude [deg]", "inertial speed [m/s]", "relative speed [m/s]",
                "flight path angle [deg]", "heading [deg]", "a [m]", "i [deg]", "true anomaly [deg]",
                "perigee altitude [m]", "dynamic pressure [Pa]", "heat flux [W/m^2]"):
        assert col in header, col
    assert all("[" in h for h in header[1:])  # every numeric column states its unit
    assert len(body) == len(d["time"]) == sum(len(p["time"]) for p in sol.phases)
    assert [r[0] for r in body] == list(d.phase)
    ti = header.index("time [s]")
    assert np.allclose([float(r[ti]) for r in body], d["time"], rtol=1e-15)
    ii = header.index("i [deg]")
    assert np.allclose([float(r[ii]) for r in body], 28.5, atol=1e-7)


def test_xlsx_sheets_per_phase_and_summary(synthetic, tmp_path):
    openpyxl = pytest.importorskip("openpyxl")
    sol, d = synthetic
    path = write_trajectory_xlsx(d, tmp_path / "trajectory.xlsx", {"final_mass": 5000.0, "orbit": {"a": 1.0}})
    wb = openpyxl.load_workbook(path, read_only=True)
    assert wb.sheetnames == ["summary", "burn", "coast"]
    summary = {r[0]: r[1] for r in wb["summary"].iter_rows(min_row=2, values_only=True)}
    assert summary == {"final_mass": 5000.0, "orbit.a": 1.0}
    coast = list(wb["coast"].iter_rows(values_only=True))
    headers, matrix = history_table(d, "coast")
    assert list(coast[0]) == headers and len(coast) - 1 == matrix.shape[0]
    assert coast[1][0] == pytest.approx(d.phase_data("coast")["time"][0])


def test_xlsx_written_without_openpyxl(synthetic, tmp_path, monkeypatch):
    # lvmdo.writers writes the workbook with XlsxWriter: no openpyxl needed
    monkeypatch.setitem(sys.modules, "openpyxl", None)  # import raises ImportError
    path = write_trajectory_xlsx(synthetic[1], tmp_path / "t.xlsx")
    import zipfile

    with zipfile.ZipFile(path) as zf:
        names = set(zf.namelist())
    assert {"xl/workbook.xml", "xl/worksheets/sheet1.xml", "xl/worksheets/sheet3.xml"} <= names


def test_converged_report_writes_everything(synthetic, tmp_path):
    from lvmdo.study import load_study

    sol, _ = synthetic
    result = Result("trajectory", "optimal", _summary(sol),
                    {"solution": sol, "resimulation": {"success": True, "position_error": 3.5,
                                                       "final_state": {"m": 5000.0}}})
    files = write_report(result, load_study(STUDY), tmp_path)
    names = {p.relative_to(tmp_path).as_posix() for p in files}
    assert {"summary.json", "trajectory.csv", "report.md"} <= names
    pngs = sorted(tmp_path.glob("plots/*.png"))
    expected = {"position", "velocity", "controls", "mass", "altitude", "speeds", "flight_path_angle",
                "heading", "acceleration", "dynamic_pressure", "heat_flux", "angle_of_attack",
                "orbit_elements", "ground_track", "altitude_downrange"}
    assert expected <= {p.stem for p in pngs}
    for p in pngs:
        assert p.stat().st_size > 1000 and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((tmp_path / "summary.json").read_text())["final_mass"] == 5000.0
    md = (tmp_path / "report.md").read_text()
    assert "NOT CONVERGED" not in md
    assert md.startswith("# Trajectory study `delta3_gto`")
    for text in ("### Vehicle", "booster", "Radau", "### Target orbit vs achieved", "free",
                 "remaining propellant", "2000", "made-up test value", "position_error",
                 "![ground track](plots/ground_track.png)"):
        assert text in md, text
    # remaining propellant = final mass - payload - final dry mass = 5000 - 1000 - 2000
    assert "| remaining propellant = final − payload − dry | 2000 | kg |" in md
    titles = [t[0] for t in result.data["tables"]]
    assert titles == ["Trajectory result", "Target orbit (thesis Table 4.4)"]


def test_failed_report_has_banner_first_and_no_solution_needed(tmp_path):
    summary = {"status": "not_converged", "final_mass": 4000.0, "payload_mass": 1000.0,
               "nlp": {"driver": "ipopt", "iterations": 500, "message": "Maximum iterations"}}
    result = Result("trajectory", "not_converged", summary, {})
    files = write_report(result, None, tmp_path)
    assert [p.name for p in files] == ["summary.json", "report.md", "report.html"]
    md = (tmp_path / "report.md").read_text()
    assert md.splitlines()[0].startswith("> **NOT CONVERGED** — status `not_converged`")
    assert "Maximum iterations" in md and "No trajectory solution available" in md
    assert not (tmp_path / "plots").exists()


def test_orbit_rows_target_vs_achieved_wraps_angles():
    summary = {"orbit": {"a": 2.0e7, "e": 0.5, "i": 28.5, "raan": 359.9, "argp": 10.0, "ta": 5.0},
               "target": {"a": 2.0e7 + 1.0, "raan": 0.1}}
    rows = {r[0].split()[0]: r for r in orbit_rows(summary)}
    assert rows["semi-major"][4] == pytest.approx(-1.0)
    assert rows["RAAN"][4] == pytest.approx(-0.2)
    assert rows["eccentricity"][2] == "free" and rows["true"][2] == "free"
    # a near-circular target with the tolerances of Eqs 4.101-4.102 (Vega PEO)
    summary["target"] = {"a": 7078137.0, "a_tolerance": 2000.0, "e_max": 1e-4}
    rows = {r[0].split()[0]: r for r in orbit_rows(summary)}
    assert rows["semi-major"][2] == "7078137 ± 2000" and rows["eccentricity"][2] == "≤ 0.0001"
    assert rows["semi-major"][4] == pytest.approx(2.0e7 - 7078137.0)


def _ballistic_impacts():
    """Two real vacuum descents (lvmdo.post.impact) from sub-orbital states above the launch
    meridian, in the summary format of lvmdo.post.stage_impacts.stage_impacts."""
    from lvmdo.constants import R_EQUATOR
    from lvmdo.post.impact import impact_point
    from lvmdo.post.stage_impacts import _track

    lat0, lon0 = 28.5 * DEG, -80.6 * DEG
    out = []
    for stage, (h, v) in {"booster": (60e3, (200.0, 1500.0, 300.0)),
                          "stage1": (150e3, (600.0, 3500.0, 900.0))}.items():
        r = (R_EQUATOR + h) * np.array([math.cos(lat0), 0.0, math.sin(lat0)])
        ip = impact_point(r, np.array(v), 1000.0, t_sep=100.0, launch_lat=lat0, launch_lon=lon0,
                          keep_history=True)
        out.append({"stage": stage, "impact": True, "lat": math.degrees(ip.lat), "lon": math.degrees(ip.lon),
                    "downrange": ip.downrange / 1e3, "t_impact": ip.t, "track": _track(ip, lon0)})
    return out


def test_ground_track_carries_impact_points_and_descents(synthetic, tmp_path):
    """Thesis Figs 4.40 / 4.58: the separated stages' impact points on the ground track. The
    plotted marker coordinates are the summary's lon/lat exactly, each descent track ends at its
    impact point, and the altitude-downrange descent ends at the geodesic distance of the impact
    from the plot's reference point (geographiclib's WGS-84 inverse, independent of lvmdo)."""
    from geographiclib.geodesic import Geodesic

    from lvmdo.reports.trajectory_plots import _altitude_downrange, _ground_track, _Plotter

    sol, d = synthetic
    pts = _ballistic_impacts()
    p = _Plotter(d, tmp_path)
    try:
        _ground_track(p, pts)
        ax = p.fig.axes[0]
        marks = [ln for ln in ax.get_lines() if ln.get_gid() == "impact_points"]
        assert len(marks) == 1
        assert list(marks[0].get_xdata()) == [ip["lon"] for ip in pts]  # exact: the summary's values
        assert list(marks[0].get_ydata()) == [ip["lat"] for ip in pts]
        assert [t.get_text() for t in ax.texts] == ["booster", "stage1"]
        tracks = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
        assert len(tracks) == 2
        for ln, ip in zip(tracks, pts):  # each descent ends at its impact point (same integration)
            assert ln.get_xdata()[-1] == pytest.approx(ip["lon"], abs=1e-9)
            assert ln.get_ydata()[-1] == pytest.approx(ip["lat"], abs=1e-9)
        assert (tmp_path / "ground_track.png").is_file()

        _altitude_downrange(p, pts)
        ax = p.fig.axes[0]
        descents = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
        lat0, lon0 = (math.degrees(d.launch[k]) for k in ("latitude", "longitude"))
        for ln, ip in zip(descents, pts):
            s12 = Geodesic.WGS84.Inverse(lat0, lon0, ip["lat"], ip["lon"])["s12"]
            assert ln.get_xdata()[-1] == pytest.approx(s12 / 1e3, rel=1e-9)
            # the descent starts at the separation altitude (spherical, as the ascent curve)
            assert ln.get_ydata()[0] == pytest.approx({"booster": 60.0, "stage1": 150.0}[ip["stage"]], rel=1e-9)
    finally:
        import matplotlib.pyplot as plt

        plt.close(p.fig)


def test_report_has_mesh_refinement_table(synthetic, tmp_path):
    """report.md shows the refinement record (lvmdo.trajectory.refine format) as a table: the
    numbers are those of the record (here the Delta III pass of tests/integration/test_refine.py)."""
    sol, _ = synthetic
    summary = _summary(sol)
    summary["refinement"] = [
        {"pass": 0, "nlp": {"status": "optimal", "iterations": 23},
         "phases": [{"phase": "burn", "segments": 3, "nodes": 12, "max_error": 2.12e-3, "tolerance": 1e-7,
                     "tolerance_met": False}]},
        {"pass": 2, "nlp": {"status": "optimal", "iterations": 22},
         "phases": [{"phase": "burn", "segments": 5, "nodes": 35, "max_error": 6.48e-8, "tolerance": 1e-7,
                     "tolerance_met": True}]}]
    res = Result("trajectory", "optimal", summary, {"solution": sol})
    write_report(res, None, tmp_path)
    text = (tmp_path / "report.md").read_text()
    assert "### Mesh refinement" in text
    row = next(line for line in text.splitlines() if line.startswith("| burn") and "→" in line)
    assert "3 → 5" in row and "12 → 35" in row and "0.00212" in row and "6.48e-08" in row and "yes" in row
    assert json.loads((tmp_path / "summary.json").read_text())["refinement"][1]["phases"][0]["segments"] == 5


def test_early_plots_are_collected_not_drawn_again(synthetic, tmp_path, monkeypatch):
    """EarlyPlots (the pipeline's on_solution hook) submits the figure set once; write_report
    with ``early`` collects those jobs: the same report, no second drawing."""
    from lvmdo import pipeline
    from lvmdo.approaches import design_study, trajectory_study
    from lvmdo.reports import design_report, render, trajectory_report
    from lvmdo.study import load_study

    calls = []
    submit = render.submit
    monkeypatch.setattr(render, "submit", lambda *a, **k: calls.append(a[0]) or submit(*a, **k))
    sol, _ = synthetic
    study = load_study(STUDY)
    early = pipeline._early_plots(trajectory_study, trajectory_report, study, tmp_path)
    assert isinstance(early, trajectory_report.EarlyPlots)
    assert pipeline._early_plots(design_study, design_report, study, tmp_path) is None  # no hook there
    summary = _summary(sol)
    early(sol, summary)
    assert len(calls) == 1 and len(list(tmp_path.glob("plots/*.png"))) >= 15  # no pool: drawn at once
    result = Result("trajectory", "optimal", summary, {"solution": sol})
    files = write_report(result, study, tmp_path, early=early)
    assert len(calls) == 1  # collected, not submitted again
    assert {p.stem for p in files if p.suffix == ".png"} == {p.stem for p in tmp_path.glob("plots/*.png")}
    assert "![ground track](plots/ground_track.png)" in (tmp_path / "report.md").read_text()
    other = Result("trajectory", "optimal", summary, {"solution": keplerian_solution(n=21)[0]})
    write_report(other, study, tmp_path / "other", early=early)  # another solution: drawn anew
    assert len(calls) == 2
