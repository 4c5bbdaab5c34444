"""``lvmdo compare`` end to end (thesis Table 5.12, Tables 5.9-5.11): two coarse coupled
constant-thrust Vega designs (Table 5.5's study; the second with the first stage's thrust capped at
2500 kN, below its free optimum, so the cap is an active bound) and a copy of the first run that
carries Table 5.3's published values, compared by the CLI. Every number of the comparison is
recomputed here from the runs' own summary.json / trajectory.csv, the ideal-rocket section with
the rocket equation and lvmdo.staging.optimal_staging, the reference columns from the study
files' [reference] tables. Also: the design report's limits, active bounds and split tables of
these runs, and a directory without summary.json (one line, exit 2, nothing written)."""
from __future__ import annotations

import copy
import csv
import json
import math
import shutil
from pathlib import Path

import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.constants import G0
from lvmdo.study.loader import apply_overrides, validate_study

STUDIES = Path(__file__).resolve().parents[2] / "studies"
CONST = STUDIES / "design_vega_peo_coupled_const.toml"
DECOUPLED = STUDIES / "design_vega_peo_decoupled.toml"
#: coarse mesh (the study: 8 / 6 / 6 / 8 segments); the comparison, not the optimum, is tested
COARSE = ["phases.0.segments=4", "phases.1.segments=3", "phases.2.segments=3", "phases.3.segments=4"]
CAP = 2500e3  # N, first-stage thrust cap of the second run (its free optimum is ~2.68 MN, Table 5.5: 2758 kN)
AVUM, FAIRING, PAYLOAD = 1265.0, 540.0, 1488.0  # kg, the fixed items of the study (Tables 4.5, 5.12)


def _run(root: Path, overrides):
    from lvmdo.pipeline import run_study

    study = validate_study(apply_overrides(copy.deepcopy(read_study_dict(CONST)), COARSE + overrides))
    return run_study(study, root).run_dir


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Three run directories: the coarse design, the capped one, a copy of the first with the
    decoupled study's [reference] (Table 5.3) and another name."""
    from lvmdo.study import load_study

    root = tmp_path_factory.mktemp("compare")
    a = _run(root, [])
    b = _run(root, [f'design.stages.0.thrust_bounds=[[1500, {CAP / 1e3:g}], "kN"]', 'study.name="capped"'])
    c = root / "copy"
    shutil.copytree(a, c)
    s = json.loads((c / "summary.json").read_text())
    s["study"] = "table_5_3_refs"
    s["reference"] = {k: r.model_dump() for k, r in load_study(DECOUPLED).reference.items()}
    (c / "summary.json").write_text(json.dumps(s))
    return [a, b, c]


@pytest.fixture(scope="module")
def compared(runs, tmp_path_factory):
    """``lvmdo compare A B C --json``: (exit code, the printed JSON, the compare directory)."""
    import contextlib
    import io

    from lvmdo.cli import main

    out = tmp_path_factory.mktemp("compare_out")
    buf, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
        code = main(["compare", *map(str, runs), "--json", "--out", str(out)])
    data = json.loads(buf.getvalue())
    line = err.getvalue().strip().splitlines()[-1]
    return code, data, Path(line.split("compare: ", 1)[1]).parent


def _summary(path) -> dict:
    return json.loads((Path(path) / "summary.json").read_text())


def _csv_max(path, column) -> float:
    with open(Path(path) / "trajectory.csv", newline="") as f:
        return max(abs(float(r[column])) for r in csv.DictReader(f))


def test_compare_table_5_12_rows(runs, compared):
    """Each Table 5.12 row of each run against its own files: m_k = m_p + m_s (+ the 540 kg
    fairing with stage 2, Table 5.12's m2), GLOM = Σ m_k + AVUM 1265 + payload 1488 kg, T_avg,
    t_b, a_max / q_max / (q α)_max = max |column| of trajectory.csv, run time = the design's
    wall time. Exact up to the 1e-9 relative of float sums."""
    code, data, _ = compared
    assert code == 0
    assert data["labels"] == ["design_vega_peo_coupled_const", "capped", "table_5_3_refs"]
    table = {name: (unit, values) for name, unit, values in data["table"]}
    for i, run in enumerate(runs):
        s = _summary(run)
        st = s["design"]["stages"]
        m = [x["m_p"] + x["m_s"] + (FAIRING if k == 1 else 0.0) for k, x in enumerate(st)]
        for k in range(3):
            assert table[f"m{k + 1}"][1][i] == pytest.approx(m[k], rel=1e-12)
            assert table[f"m_p,{k + 1}"][1][i] == pytest.approx(st[k]["m_p"], rel=1e-12)
            assert table[f"T_avg,{k + 1}"][1][i] == pytest.approx(st[k]["T_avg"] / 1e3, rel=1e-12)
            assert table[f"t_b,{k + 1}"][1][i] == pytest.approx(90.0, rel=1e-12)  # burn_time = 90 s (Table 5.5)
        assert table["m_pl"][1][i] == pytest.approx(PAYLOAD)
        assert table["GLOM"][1][i] == pytest.approx(sum(m) + AVUM + PAYLOAD, rel=1e-9)
        assert table["a_max"][1][i] == pytest.approx(_csv_max(run, "axial acceleration [m/s^2]"), rel=1e-12)
        assert table["q_max"][1][i] == pytest.approx(_csv_max(run, "dynamic pressure [Pa]") / 1e3, rel=1e-12)
        assert table["(q alpha)_max"][1][i] == pytest.approx(_csv_max(run, "q alpha [Pa deg]") / 1e3, rel=1e-12)
        assert table["status"][1][i] == "optimal"
        assert table["run time"][1][i] == pytest.approx(s["design"]["wall_time"], rel=1e-12)
    assert table["T_avg,1"][0] == "kN" and table["q_max"][0] == "kPa"
    # the cap holds in the capped run and costs mass (the free optimum is above it)
    assert table["T_avg,1"][1][1] == pytest.approx(CAP / 1e3, rel=1e-6)
    assert table["GLOM"][1][1] > table["GLOM"][1][0]


def test_compare_ideal_rocket_section(runs, compared):
    """Tables 5.9-5.11 by hand: ΔV_k = Isp_k g0 ln(m_0,k / (m_0,k - m_p,k)) on the serial stack
    above AVUM + payload (2753 kg), the fairing dropping with stage 2 (Eq 3.4); the ideal vehicle
    is optimal_staging(Isp, ε, 2753 kg, Σ ΔV) (Eqs 3.28-3.49) with the same fairing dropping with its
    stage 2 (drop_mass); deviation (ideal - actual)/ideal."""
    from lvmdo.staging import optimal_staging

    _, data, _ = compared
    for label, run in zip(data["labels"], runs):
        st = _summary(run)["design"]["stages"]
        chk = data["ideal"][label]
        upper = AVUM + PAYLOAD
        above = upper
        dv = [0.0] * 3
        for k in (2, 1, 0):
            m0 = above + st[k]["m_p"] + st[k]["m_s"] + (FAIRING if k == 1 else 0.0)
            dv[k] = st[k]["isp"] * G0 * math.log(m0 / (m0 - st[k]["m_p"]))
            above = m0
        assert chk["delta_v"] == pytest.approx(dv, rel=1e-10)
        assert chk["total_delta_v"] == pytest.approx(sum(dv), rel=1e-10)
        ideal = optimal_staging([x["isp"] for x in st], [x["structural_ratio"] for x in st], upper, sum(dv),
                                drop_mass=[0.0, FAIRING, 0.0])
        assert chk["delta_v_ideal"] == pytest.approx(list(ideal.delta_v_split), rel=1e-9)
        assert chk["stage_mass_ideal"] == pytest.approx(list(ideal.stage_mass), rel=1e-9)
        assert chk["glom_ideal"] == pytest.approx(float(ideal.glom), rel=1e-9)
        pct = [(i - a) / i * 100 for i, a in zip(ideal.delta_v_split, dv)]
        assert chk["delta_v_deviation_pct"] == pytest.approx(pct, rel=1e-8, abs=1e-9)
        assert chk["stage_mass"] == pytest.approx([x["m_p"] + x["m_s"] for x in st], rel=1e-12)


def test_compare_reference_columns(runs, compared):
    """One published column per distinct [reference] table, beside its first run: the first two
    runs carry Table 5.5's (study file), the copy Table 5.3's; values as the study files give them,
    in the rows' units (kN, kPa)."""
    from lvmdo.study import load_study

    _, data, out = compared
    cols = data["reference_columns"]
    assert [c["runs"] for c in cols] == [["design_vega_peo_coupled_const", "capped"], ["table_5_3_refs"]]
    assert [c["after"] for c in cols] == [0, 2]
    names = [n for n, _, _ in data["table"]]
    for col, path in zip(cols, (CONST, DECOUPLED)):
        ref = load_study(path).reference
        got = dict(zip(names, col["values"]))
        assert got["GLOM"] == ref["glom"].value
        for k in range(3):
            assert got[f"m_p,{k + 1}"] == ref[f"design.stages.{k}.m_p"].value
            assert got[f"T_avg,{k + 1}"] == pytest.approx(ref[f"design.stages.{k}.T_avg"].value / 1e3, rel=1e-12)
            assert got[f"t_b,{k + 1}"] == ref[f"design.stages.{k}.t_b"].value
            assert got[f"m{k + 1}"] == ref[f"design.stages.{k}.m_stage_table_5_12"].value
        assert got["a_max"] == ref["path_extremes.max_axial_accel"].value
        assert got["q_max"] == pytest.approx(ref["path_extremes.max_q"].value / 1e3, rel=1e-12)
        assert math.isnan(got["run time"]) and math.isnan(got["m_pl"])
    # Table 5.5 / 5.3 as printed (kN, kg): the columns are the thesis's numbers
    assert dict(zip(names, cols[0]["values"]))["T_avg,2"] == pytest.approx(531.7)
    assert dict(zip(names, cols[1]["values"]))["m_p,3"] == pytest.approx(6016.0)
    with open(out / "compare.csv", newline="") as f:
        head = next(csv.reader(f))
    assert head == ["quantity", "unit", "design_vega_peo_coupled_const", "design_vega_peo_coupled_const (published)",
                    "capped", "table_5_3_refs", "table_5_3_refs (published)"]
    md = (out / "compare.md").read_text()
    assert "| GLOM | kg | " in md and "127,245.0" in md and "128,013.0" in md
    assert "thesis Table 5.3 (decoupled)" in md and "thesis Table 5.5 (coupled, constant thrust)" in md


def test_compare_files(compared):
    _, data, out = compared
    assert json.loads((out / "compare.json").read_text())["table"] == data["table"]
    md = (out / "compare.md").read_text()
    assert md.count("## Ideal-rocket cross-check") == 3
    assert sorted(p.name for p in (out / "plots").glob("thrust_*.png")) == ["thrust_P80.png", "thrust_Z23.png",
                                                                            "thrust_Z9.png"]


def test_design_report_limits_and_split(runs):
    """The capped run's first stage sits on its given upper bound (T = 2500 kN, within the 1e-6
    relative tolerance; measured gap below 1e-8), the free run on none; the reports say so. The
    split table's deviation is (lvmdo - Table 5.5)/Table 5.5."""
    a, b = _summary(runs[0]), _summary(runs[1])
    for s in a["design"]["stages"]:
        assert s["active_bounds"] == []
        assert s["limits"]["thrust"]["source"] == "thrust_bounds (given)"
        assert s["limits"]["burn_time"] == {"value": 90.0, "unit": "s", "source": "burn_time (given), fixed"}
    (top,) = b["design"]["stages"][0]["active_bounds"]
    assert top["bound"] == "thrust_upper" and top["value"] == CAP and top["gap"] < 1e-6
    assert all(s["active_bounds"] == [] for s in b["design"]["stages"][1:])
    md_b = (runs[1] / "report.md").read_text()
    assert "| P80 | T at its upper bound 2500 kN |" in md_b and "| Z23 | none |" in md_b
    assert "T at its upper bound 2500 kN" in (runs[1] / "report.html").read_text()
    md = (runs[0] / "report.md").read_text()
    p80 = a["design"]["stages"][0]
    dev = (p80["m_p"] - 90409.0) / 90409.0 * 100  # Table 5.5: m_p,1 = 90,409 kg
    assert f"| P80 | {p80['m_p']:.1f} | 90409.0 | {dev:+.2f} |" in md
    # "Comparison with published values" resolves design.stages.<k>.<key>
    row = next(x for x in md.splitlines() if x.startswith("| design.stages.0.m_p |"))
    assert float(row.split("|")[2]) == pytest.approx(p80["m_p"], rel=1e-7)


def test_compare_without_summary_is_one_line_exit_2(tmp_path):
    import contextlib
    import io

    from lvmdo.cli import main

    empty = tmp_path / "not_a_run"
    empty.mkdir()
    out = tmp_path / "out"
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main(["compare", str(empty), "--out", str(out)])
    lines = err.getvalue().strip().splitlines()
    assert code == 2 and len(lines) == 1, lines
    assert lines[0].startswith(f"error: {empty}: is neither a study file nor a run directory") and "allowed" in lines[0]
    assert not out.exists()


@pytest.mark.parametrize("name, table", [
    ("design_vega_peo_coupled_const", "Table 5.5"), ("design_vega_peo_decoupled", "Table 5.3"),
    ("design_vega_peo_coupled_shaped", "Table 5.6"), ("design_vega_peo_coupled_shaped_unconstrained", "Table 5.7"),
    ("design_taurus_sso_coupled", "Table 5.13"), ("design_delta3_2slv_decoupled", "Table 5.2")])
def test_design_study_references_cite_their_table(name, table):
    """Each design study's per-stage split comes from its own thesis table: [reference] tables merge
    key by key over a base study's, so a key left out would carry the base's number."""
    from lvmdo.study import load_study

    study = load_study(STUDIES / f"{name}.toml")
    n = len(study.design.stages)
    split = {k: r for k, r in study.reference.items() if k.startswith("design.stages.") and k.split(".")[3] == "m_p"}
    assert sorted(split) == [f"design.stages.{k}.m_p" for k in range(n)]
    assert all(table in r.source for r in split.values()), {k: r.source for k, r in split.items()}
    assert all(table in study.reference[f"design.stages.{k}.t_b"].source for k in range(n))
