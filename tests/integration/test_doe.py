"""DOE / trade studies (lvmdo.doe, ``lvmdo doe``): design expansion, recorded cases, failures as
data, resume after a kill, bad input, the staging trade study and one coarse trajectory case."""
import csv
import json
import math
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lvmdo.cli import main
from lvmdo.constants import G0
from lvmdo.staging import optimal_staging
from lvmdo.study import load_study

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "studies"


def write_doe(tmp_path, body: str, name: str = "doe_t") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(f'[study]\nname = "{name}"\nkind = "doe"\n\n' + body, encoding="utf-8")
    return path


def run(tmp_path, study_path, *extra, capsys=None):
    code = main(["doe", str(study_path), "--out", str(tmp_path / "reports"), "--quiet", "--json", *extra])
    out = capsys.readouterr() if capsys is not None else None
    return code, out


def table(path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def design_columns(rows):
    """The table without the columns that depend on the machine (wall time, case directory)."""
    return [{k: v for k, v in r.items() if k not in ("wall_time [s]", "run_dir")} for r in rows]


# Thesis Table 3.2, the four columns (GLOM printed): 2/3 stages, 150/2000 kg; Delta-V 8007.14 and
# 10633.98 m/s reproduce the printed digits (shared/data/public-data.md, "Staging tables").
TABLE_3_2_CASES = f'''
[doe]
base = "{STUDIES / 'table3_2_2stage_150kg.toml'}"
method = "list"
unset = ["staging.sweeps"]
[[doe.cases]]
"staging.isp" = [[270, 305], "s"]
"staging.structural_ratio" = [0.15, 0.14]
[[doe.cases]]
"staging.isp" = [[270, 305, 305], "s"]
"staging.structural_ratio" = [0.15, 0.14, 0.12]
[[doe.cases]]
"staging.isp" = [[360, 450], "s"]
"staging.structural_ratio" = [0.15, 0.12]
"staging.payload_mass" = [2, "t"]
"staging.delta_v" = [10633.98, "m/s"]
[[doe.cases]]
"staging.isp" = [[360, 450, 400], "s"]
"staging.structural_ratio" = [0.15, 0.12, 0.11]
"staging.payload_mass" = [2000, "kg"]
"staging.delta_v" = [10.63398, "km/s"]
'''
TABLE_3_2_GLOM = ["11508.4", "5356.81", "84676", "54777"]


def _unit_of_last_digit(text: str) -> float:
    return 10.0 ** -(len(text.split(".")[1]) if "." in text else 0)


def test_list_doe_reproduces_table_3_2(tmp_path, capsys):
    path = write_doe(tmp_path, TABLE_3_2_CASES)
    code, out = run(tmp_path, path, capsys=capsys)
    assert code == 0, out.err
    s = json.loads(out.out)
    assert (s["status"], s["n_cases"], s["n_failed"]) == ("optimal", 4, 0)
    assert s["wall_time"] > 0
    rows = table(s["case_table"])
    assert [r["status"] for r in rows] == ["optimal"] * 4
    for row, printed in zip(rows, TABLE_3_2_GLOM):  # thesis Table 3.2 GLOM, to the printed digit
        assert abs(float(row["glom"]) - float(printed)) <= _unit_of_last_digit(printed), (row["glom"], printed)
    assert Path(s["case_table_xlsx"]).is_file()
    # each case row carries the --set arguments that reproduce it with `lvmdo run BASE`
    assert "--set 'staging.payload_mass=[2, \"t\"]'" in rows[2]["overrides"]
    assert Path(s["run_dir"], "report.md").is_file() and Path(s["run_dir"], "doe.json").is_file()


def _identical_stages_glom(isp, eps, n, payload, dv):
    """Independent closed form for n identical stages (thesis Sec 3.1.2, equal mass ratios at the
    optimum of Eq 3.39): R = exp(dV / (n g0 Isp)), lambda = (1 - eps R) / (R - 1),
    GLOM = m_pl ((1 + lambda) / lambda)^n."""
    r = math.exp(dv / (n * G0 * isp))
    lam = (1.0 - eps * r) / (r - 1.0)
    return payload * ((1.0 + lam) / lam) ** n


def test_staging_trade_study(tmp_path, capsys):
    study = load_study(STUDIES / "doe_staging_trade.toml")
    assert len(study.doe._design.cases) == 11 * 11 * 3
    t0 = time.perf_counter()
    code, out = run(tmp_path, STUDIES / "doe_staging_trade.toml", capsys=capsys)
    wall = time.perf_counter() - t0
    assert code == 0, out.err
    s = json.loads(out.out)
    assert (s["n_cases"], s["n_failed"]) == (363, 0)
    assert wall < 120  # hundreds of cases in seconds (2.2 s measured; generous for a loaded machine)
    rows = {(float(r["staging.isp.* [s]"]), float(r["staging.structural_ratio.*"]), int(r["stages"])): r
            for r in table(s["case_table"])}
    # the table's GLOM against the closed form and against lvmdo.staging called directly
    for isp, eps, n in [(260, 0.16, 2), (300, 0.10, 3), (460, 0.06, 4), (340, 0.13, 2), (400, 0.08, 3)]:
        glom = float(rows[(isp, eps, n)]["glom"])
        assert glom == pytest.approx(_identical_stages_glom(isp, eps, n, 150.0, 8007.14), rel=1e-9)
        assert glom == pytest.approx(optimal_staging([isp] * n, [eps] * n, 150.0, 8007.14).glom, rel=1e-12)
    # the trade: a third stage saves mass, a fourth much less (thesis Fig 3.6, diminishing returns)
    g2, g3, g4 = (float(rows[(300, 0.1, n)]["glom"]) for n in (2, 3, 4))
    assert g2 > g3 > g4 and (g2 - g3) > 3 * (g3 - g4)
    assert Path(s["run_dir"], "plots", "glom_contours.png").is_file()


def _failing_hook(fail_at, exc):
    from lvmdo.approaches import staging_study

    calls = []

    def hook(case, study, run_dir):
        calls.append(case.index)
        if case.index == fail_at:
            raise exc
        return staging_study.solve(study, run_dir)

    return hook, calls


def test_failing_case_is_recorded_and_the_sweep_goes_on(tmp_path):
    from lvmdo.pipeline.doe import run_doe

    study = load_study(write_doe(tmp_path, TABLE_3_2_CASES))
    hook, calls = _failing_hook(1, RuntimeError("injected failure"))
    outcome = run_doe(study, tmp_path / "r", solve_hook=hook)
    assert calls == [0, 1, 2, 3]
    s = outcome.result.summary
    assert (s["status"], s["n_recorded"], s["n_failed"]) == ("not_converged", 4, 1)
    assert outcome.exit_code == 1
    rows = table(s["case_table"])
    assert [r["status"] for r in rows] == ["optimal", "failed", "optimal", "optimal"]
    assert "RuntimeError: injected failure" in rows[1]["message"]
    assert float(rows[0]["glom"]) == pytest.approx(11508.4, abs=0.1)  # thesis Table 3.2


def test_resume_after_interrupt_runs_only_the_missing_cases(tmp_path):
    from lvmdo.pipeline.doe import run_doe

    study = load_study(write_doe(tmp_path, TABLE_3_2_CASES))
    hook, calls = _failing_hook(2, KeyboardInterrupt())  # not a case failure: the run dies here
    with pytest.raises(KeyboardInterrupt):
        run_doe(study, tmp_path / "r", solve_hook=hook)
    partial = next((tmp_path / "r" / "doe_t").glob(".*.partial"))
    from lvmdo.doe.table import read_records

    assert sorted(read_records(partial)) == [0, 1]  # the finished cases survived, the one in flight did not
    hook2, calls2 = _failing_hook(-1, None)
    outcome = run_doe(study, tmp_path / "r", resume=True, solve_hook=hook2)
    assert calls2 == [2, 3]
    s = outcome.result.summary
    assert (s["status"], s["n_recorded"], s["n_run_now"]) == ("optimal", 4, 2)
    assert not outcome.run_dir.name.startswith(".")  # complete: renamed to its final name
    fresh = run_doe(study, tmp_path / "fresh")
    assert design_columns(table(s["case_table"])) == design_columns(table(fresh.result.summary["case_table"]))


def test_resume_runs_again_a_recorded_case_without_its_report_directory(tmp_path):
    """A case recorded while its report was still pending (a DOE with plot workers finishes case
    k's report during case k+1's solve) has no case directory when the run is killed in between:
    --resume runs that case again, and only that one."""
    from lvmdo.pipeline.doe import run_doe

    study = load_study(write_doe(tmp_path, TABLE_3_2_CASES.replace('method = "list"', 'method = "list"\ncase_reports = true')))
    first = run_doe(study, tmp_path / "r")
    rows = table(first.result.summary["case_table"])
    assert [r["run_dir"] for r in rows] == [f"cases/case_000{k}" for k in range(4)]
    shutil.rmtree(first.run_dir / "cases" / "case_0001")  # as if killed before the rename
    hook, calls = _failing_hook(-1, None)
    again = run_doe(study, tmp_path / "r", resume=first.run_dir, solve_hook=hook)
    assert calls == [1]
    assert (first.run_dir / "cases" / "case_0001" / "summary.json").is_file()
    assert design_columns(table(again.result.summary["case_table"])) == design_columns(rows)


def test_resume_after_sigkill(tmp_path):
    """A real kill -9 in the middle of a sweep: the recorded cases survive, --resume finishes."""
    path = write_doe(tmp_path, f'''
[doe]
base = "{STUDIES / 'table3_2_2stage_150kg.toml'}"
[doe.factors]
"staging.structural_ratio.1" = [{", ".join(str(round(0.08 + 0.002 * k, 3)) for k in range(40))}]
"staging.payload_mass" = [[100, 120, 140, 160, 180, 200, 220, 240, 260, 280], "kg"]
''', name="doe_kill")
    out = tmp_path / "reports"
    env = dict(os.environ, OPENMDAO_USE_MPI="0")
    proc = subprocess.Popen([sys.executable, "-m", "lvmdo", "doe", str(path), "--out", str(out), "--quiet"],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    n_seen, deadline = 0, time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        dbs = list(out.glob("doe_kill/.*.partial/records/*.db"))
        if dbs:
            try:
                with sqlite3.connect(f"file:{dbs[0]}?mode=ro", uri=True) as c:
                    n_seen = c.execute("SELECT COUNT(*) FROM driver_iterations").fetchone()[0]
            except sqlite3.Error:
                n_seen = 0
        if n_seen >= 20:
            break
        time.sleep(0.05)
    if proc.poll() is not None:
        pytest.fail("the sweep ended before it could be killed")
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert 20 <= n_seen < 400
    code = main(["doe", str(path), "--out", str(out), "--quiet", "--json", "--resume"])
    assert code == 0
    final = [p for p in (out / "doe_kill").iterdir() if not p.name.startswith(".")]
    assert len(final) == 1
    s = json.loads((final[0] / "summary.json").read_text())
    assert s["n_recorded"] == 400 and s["n_run_now"] <= 400 - 20
    rows = table(final[0] / "cases.csv")
    assert [int(r["case"]) for r in rows] == list(range(400))
    for r in rows[::37]:  # every recorded GLOM is the optimum of its case
        eps2, payload = float(r["staging.structural_ratio.1"]), float(r["staging.payload_mass [kg]"])
        assert float(r["glom"]) == pytest.approx(optimal_staging([270, 305], [0.15, eps2], payload, 8007.14).glom,
                                                 rel=1e-12)


# ------------------------------------------------------------------------------ bad input
BASE = f'base = "{STUDIES / "table3_2_2stage_150kg.toml"}"'


@pytest.mark.parametrize("body, expected", [
    (f'[doe]\n{BASE}\n[doe.factors]\n"staging.ispp.*" = [300, 320]\n', "staging.ispp"),
    (f'[doe]\n{BASE}\n[doe.factors]\n"staging.structural_ratoi" = [0.1]\n', "unknown field"),
    (f'[doe]\n{BASE}\n[doe.factors]\n"staging.structural_ratio.*" = [0.1, 1.5]\n',
     "doe case 1 (staging.structural_ratio.*=1.5)"),
    (f'[doe]\n{BASE}\n[doe.factors]\n', "empty design"),
    (f'[doe]\n{BASE}\nmethod = "lhs"\n', "empty design"),
    (f'[doe]\n{BASE}\nmethod = "list"\n', "empty design"),
    (f'[doe]\n{BASE}\n[doe.factors]\n"staging.payload_mass" = []\n', "no levels"),
    ('[doe]\nbase = "nowhere.toml"\n[doe.factors]\n"staging.payload_mass" = [1, 2]\n', "doe.base"),
    (f'[doe]\n{BASE}\nmethod = "sobol"\n', "doe.method"),
    (f'[doe]\n{BASE}\n[doe.factors]\n"staging.payload_mass" = [1, 2]\n[doe.plot]\nx = "payload"\n', "doe.plot.x"),
])
def test_bad_input_is_one_line_exit_2_nothing_written(tmp_path, capsys, body, expected):
    path = write_doe(tmp_path, body)
    code, out = run(tmp_path, path, capsys=capsys)
    assert code == 2
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}:") and expected in lines[0], out.err
    assert not (tmp_path / "reports").exists()


def test_resume_on_the_table_of_another_study_is_refused(tmp_path, capsys):
    path = write_doe(tmp_path, TABLE_3_2_CASES)
    code, out = run(tmp_path, path, capsys=capsys)
    assert code == 0
    other_dir = json.loads(out.out)["run_dir"]
    other = write_doe(tmp_path, TABLE_3_2_CASES.replace('"staging.isp" = [[270, 305], "s"]',
                                                        '"staging.isp" = [[280, 305], "s"]'))
    before = sorted(p.name for p in Path(other_dir, "records").iterdir())
    code, out = run(tmp_path, other, "--resume", other_dir, capsys=capsys)
    assert code == 2
    assert out.err.count("\n") == 1 and "another study" in out.err
    assert sorted(p.name for p in Path(other_dir, "records").iterdir()) == before


def test_lhs_design_is_seeded_and_within_ranges(tmp_path):
    body = f'''[doe]
{BASE}
method = "lhs"
samples = 12
seed = 7
[doe.ranges]
"staging.structural_ratio.1" = [0.10, 0.16]
"staging.payload_mass" = [[0.1, 0.3], "t"]
"staging.sweeps.points" = [10, 40]       # integer bounds: integer samples (the base's sweep ranges use them)
'''
    a = load_study(write_doe(tmp_path, body)).doe._design
    b = load_study(write_doe(tmp_path, body, name="doe_b")).doe._design
    assert [c.overrides for c in a.cases] == [c.overrides for c in b.cases]  # same seed, same cases
    eps = sorted(c.study.staging.structural_ratio[1] for c in a.cases)
    pays = sorted(c.study.staging.payload_mass for c in a.cases)  # kg (SI) from tonnes
    # Latin hypercube: exactly one sample in each of the 12 equal strata of every range
    assert [int((x - 0.10) / (0.06 / 12)) for x in eps] == list(range(12))
    assert [int((x - 100.0) / (200.0 / 12)) for x in pays] == list(range(12))
    assert all(isinstance(c.settings["staging.sweeps.points"], int) for c in a.cases)
    assert all(10 <= c.study.staging.sweeps.points <= 40 for c in a.cases)


COARSE_D3 = '''
[doe]
base = "delta3_gto.toml"     # the shipped example (lvmdo/data)
method = "list"
warm_start = WARM
case_reports = REPORTS
[doe.set]
"phases.0.segments" = 4
"phases.1.segments" = 4
"phases.2.segments" = 4
"phases.3.segments" = 6
CASES'''
CASE_4164 = '[[doe.cases]]\n"vehicle.payload_mass" = [4164, "kg"]\n'
CASE_4300 = '[[doe.cases]]\n"vehicle.payload_mass" = [4300, "kg"]\n'


def _coarse(tmp_path, name, warm, reports, cases):
    body = COARSE_D3.replace("WARM", warm).replace("REPORTS", reports).replace("CASES", cases)
    return write_doe(tmp_path, body, name=name)


@pytest.mark.slow
def test_trajectory_cases_on_a_coarse_mesh_with_a_warm_start(tmp_path, capsys):
    """Delta III (thesis Sec 4.2) on a coarse mesh: case 0 from the guess with its own full report,
    case 1 warm-started from case 0, and case 1 again from the guess alone."""
    import gc

    gc.collect()
    alive_before = sum(type(o).__name__ == "ControlInterpComp" for o in gc.get_objects())  # other tests'
    code, out = run(tmp_path, _coarse(tmp_path, "doe_d3", "true", "true", CASE_4164 + CASE_4300), capsys=capsys)
    assert code == 0, out.err
    s = json.loads(out.out)
    rows = table(s["case_table"])
    assert [r["status"] for r in rows] == ["optimal", "optimal"]
    # SOCS optimum 7529.712 kg (thesis Sec 4.2); the coarse mesh (18 segments) is within 1 kg
    assert float(rows[0]["final_mass"]) == pytest.approx(7529.712, abs=1.0)
    case_dir = Path(s["run_dir"], rows[0]["run_dir"])
    summary0 = json.loads((case_dir / "summary.json").read_text())
    assert summary0["status"] == "optimal" and "warm_start" not in summary0
    assert (case_dir / "report.md").is_file()
    warm = json.loads(Path(s["run_dir"], rows[1]["run_dir"], "summary.json").read_text())
    assert warm["warm_start"]["from_case"] == 0 and not warm["warm_start"]["fallback"]
    code, out = run(tmp_path, _coarse(tmp_path, "doe_d3_cold", "false", "false", CASE_4164 + CASE_4300),
                    capsys=capsys)
    assert code == 0, out.err
    lean, cold = table(json.loads(out.out)["case_table"])
    # a lean case (no report: no recorder, no re-simulation) runs the same NLP from the same guess
    # as the reported case 0: the same iterations and the same final mass to round-off
    assert lean["status"] == rows[0]["status"] and lean["iterations"] == rows[0]["iterations"]
    assert float(lean["final_mass"]) == pytest.approx(float(rows[0]["final_mass"]), abs=1e-6)
    # the warm start (no guess: the neighbour's r, v, u and the case's own masses) changes where
    # IPOPT starts, not the optimum it finds (tol 1e-6 on ~7.5e3 kg; goal of issue 13: 0.5 kg)
    assert float(rows[1]["final_mass"]) == pytest.approx(float(cold["final_mass"]), abs=0.05)
    # measured 26 -> 17 iterations (coarse mesh, +136 kg payload)
    assert float(rows[1]["iterations"]) < float(cold["iterations"])
    # memory flat across cases: no solved case's Dymos component outlives its case (Dymos's
    # lru_cache on ControlInterpComp methods kept 4 a case, +3.3 MB each; lvmdo.doe.cases.release_caches)
    gc.collect()
    assert sum(type(o).__name__ == "ControlInterpComp" for o in gc.get_objects()) <= alive_before


def test_lvmdo_run_dispatches_a_doe_study(tmp_path, capsys):
    """``lvmdo run DOE.toml`` goes through the pipeline (kind doe) into a renamed run directory."""
    path = write_doe(tmp_path, TABLE_3_2_CASES)
    code = main(["run", str(path), "--out", str(tmp_path / "reports"), "--quiet", "--json"])
    s = json.loads(capsys.readouterr().out)
    assert code == 0 and s["kind"] == "doe" and s["n_cases"] == 4
    run_dir = Path(s["run_dir"])
    assert not run_dir.name.startswith(".")
    rows = table(run_dir / s["case_table"])
    assert float(rows[1]["glom"]) == pytest.approx(5356.81, abs=0.01)  # thesis Table 3.2, 3 stages, 150 kg


def test_a_failed_pending_case_report_is_a_report_error_and_its_directory_is_kept(tmp_path):
    """finish_pending (lvmdo.doe.runner): the oldest pending reports first, until `keep` remain;
    a report whose finish() raises still gets its final directory, and one line in the errors."""
    from lvmdo.doe.cases import PendingCase
    from lvmdo.doe.runner import finish_pending

    class Report:
        def __init__(self, error=None):
            self.error, self.done = error, False

        def finish(self):
            self.done = True
            if self.error is not None:
                raise self.error

    pending, reports = [], [Report(), Report(RuntimeError("plots failed: injected")), Report()]
    for k, rep in enumerate(reports):
        (tmp_path / f".case_{k}.partial").mkdir()
        pending.append(PendingCase(k, rep, tmp_path / f".case_{k}.partial", tmp_path / f"case_{k}"))
    errors = []
    finish_pending(pending, errors, keep=1)
    assert [r.done for r in reports] == [True, True, False] and [p.index for p in pending] == [2]
    assert errors == ["case 1: RuntimeError: plots failed: injected"]
    assert (tmp_path / "case_1").is_dir() and not (tmp_path / ".case_1.partial").exists()
    finish_pending(pending, errors)
    assert pending == [] and (tmp_path / "case_2").is_dir()
