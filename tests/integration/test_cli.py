"""The CLI end to end through subprocess: exit codes, files written, nothing written on bad input."""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from cli_helpers import coarse_delta3_doe

ROOT = Path(__file__).resolve().parents[2]


def lvmdo(*args, cwd=None, env_extra=None):
    env = dict(os.environ, OPENMDAO_USE_MPI="0", **(env_extra or {}))
    return subprocess.run([sys.executable, "-m", "lvmdo", *args], cwd=cwd or ROOT, capture_output=True,
                          text=True, env=env, timeout=600)


def test_staging_json_prints_table_3_2(tmp_path):
    out = tmp_path / "reports"
    p = lvmdo("staging", "studies/table3_2_2stage_150kg.toml", "--json", "--quiet", "--out", str(out))
    assert p.returncode == 0, p.stderr
    s = json.loads(p.stdout)
    # thesis Table 3.2, first column: GLOM 11508.4 kg, Lambda 3.82; 4.44, stage masses 9993; 1365 kg
    assert round(s["glom"], 1) == 11508.4
    assert [round(st["mass_ratio"], 2) for st in s["stages"]] == [3.82, 4.44]
    assert [int(st["stage_mass"]) for st in s["stages"]] == [9993, 1364]  # printed 9993 (truncated), 1365 (rounded)
    assert round(s["stages"][1]["stage_mass"]) == 1365
    run_dir = Path(s["run_dir"])
    assert run_dir.parent == out / "table3_2_2stage_150kg"
    for name in ("summary.json", "staging.csv", "report.md", "plots/glom_vs_stages.png"):
        assert (run_dir / name).is_file(), name
    assert json.loads((run_dir / "summary.json").read_text())["glom"] == s["glom"]


def test_second_run_does_not_overwrite(tmp_path):
    out = tmp_path / "r"
    a = json.loads(lvmdo("run", "studies/table3_2_3stage_150kg.toml", "--json", "--quiet", "--out", str(out)).stdout)
    b = json.loads(lvmdo("run", "studies/table3_2_3stage_150kg.toml", "--json", "--quiet", "--out", str(out)).stdout)
    assert a["run_dir"] != b["run_dir"]
    assert Path(a["run_dir"]).is_dir() and Path(b["run_dir"]).is_dir()


@pytest.mark.parametrize("override,field", [
    ("staging.isp=[0, 305]", "staging.isp[0]"),
    ("staging.structural_ratio=[0.15, 1.5]", "staging.structural_ratio[1]"),
    ("staging.payload_mass=-3", "staging.payload_mass"),
    ("staging.delta_v=20000", "staging.delta_v"),
    ("staging.bogus=1", "staging.bogus"),
])
def test_bad_input_exit_2_one_line_no_output(tmp_path, override, field):
    out = tmp_path / "reports"
    p = lvmdo("staging", "studies/table3_2_2stage_150kg.toml", "--set", override, "--out", str(out))
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: studies/table3_2_2stage_150kg.toml:{field}:"), p.stderr
    assert not out.exists()


def test_check_command():
    p = lvmdo("check", "studies/table3_3_gslv.toml")
    assert p.returncode == 0 and "ok" in p.stdout
    p = lvmdo("check", "studies/does_not_exist.toml")
    assert p.returncode == 2 and "file not found" in p.stderr


def test_study_name_typo_is_one_short_line():
    p = lvmdo("run", "vega_pe0", "--quiet")
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2 and len(lines) == 1, p.stderr
    assert lines[0].startswith("error: vega_pe0: file not found; closest examples: vega_peo")
    assert "run `lvmdo list` for all examples" in lines[0] and len(lines[0]) < 200


def test_staging_command_rejects_other_kind(tmp_path):
    p = lvmdo("staging", "studies/delta3_gto.toml", "--out", str(tmp_path / "x"))
    assert p.returncode == 2 and "study.kind" in p.stderr
    assert not (tmp_path / "x").exists()


def test_n2_written_in_run_directory(tmp_path):
    out = tmp_path / "r"
    p = lvmdo("n2", "studies/table3_3_gslv.toml", "--out", str(out))
    assert p.returncode == 0, p.stderr
    path = Path(p.stdout.strip().split("n2: ", 1)[1])
    assert path.is_file() and path.parent.parent == out / "table3_3_gslv"
    assert "<html" in path.read_text()[:2000].lower()


# --------------------------------------------------------------------------- issue 10
def test_unknown_driver_is_exit_2_one_line_before_any_run(tmp_path):
    out = tmp_path / "reports"
    for cmd in ("run", "check"):
        extra = ["--out", str(out)] if cmd == "run" else []
        p = lvmdo(cmd, "studies/delta3_gto.toml", "--set", 'driver.name="snopt_fake"', *extra)
        assert p.returncode == 2, p.stderr
        assert p.stderr.strip() == ("error: studies/delta3_gto.toml:driver.name: unknown driver 'snopt_fake' "
                                    "(allowed: ipopt, pyoptsparse:IPOPT, pyoptsparse:SNOPT, slsqp)")
    assert not out.exists()


def test_reversed_plsf_bounds_exit_2_before_any_run(tmp_path):
    out = tmp_path / "reports"
    p = lvmdo("run", "studies/vega_leto.toml", "--set", 'objective.kind="max_payload"',
              "--set", "objective.plsf_bounds=[3.0, 0.01]", "--out", str(out))
    assert p.returncode == 2
    assert p.stderr.strip().startswith("error: studies/vega_leto.toml:objective.plsf_bounds: lower bound 3 is above")
    assert not out.exists()


def test_decoupled_shaped_stage_exit_2_one_line_nothing_written(tmp_path):
    """Issue 18 item 3: the decoupled loop flies constant thrust (T = Isp g0 m_p / t_b, Sec 5.1.1);
    a shaped stage was accepted and flown with equal knots (exit 0). Now: exit 2, one line naming
    the field and what is allowed, no run directory."""
    out = tmp_path / "reports"
    p = lvmdo("run", "design_vega_peo_decoupled", "--set", 'design.stages.0.thrust_model="shaped"',
              "--set", "design.stages.0.segments=3", "--set", 'design.stages.0.thrust_max=[4000, "kN"]',
              "--set", "design.stages.0.thrust_ratio_max=1.5", "--out", str(out))
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), p.stderr
    assert lines[0].endswith("design_vega_peo_decoupled.toml:design.stages[0].thrust_model: 'shaped' is not flown "
                             "by the decoupled loop, which flies constant thrust (Sec 5.1.1) (allowed: constant "
                             "with approach = 'decoupled'; shaped thrust and free burn times need approach = "
                             "'coupled' (Sec 5.2))"), lines[0]
    assert not out.exists()


def test_example_study_by_name_from_any_directory(tmp_path):
    p = lvmdo("check", "taurus_sso", cwd=tmp_path)
    assert p.returncode == 0 and p.stdout.strip() == "taurus_sso: ok (trajectory study 'taurus_sso')", p.stderr
    p = lvmdo("check", "taurus_ss", cwd=tmp_path)
    assert p.returncode == 2 and "taurus_sso" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_list_and_version():
    from lvmdo import __version__, catalog

    p = lvmdo("list")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    # one line per entry, with its description from the file
    assert any(line.split()[:3] == ["P80FW", "solid", "Vega"] for line in lines)
    assert any(line.split()[:4] == ["vega_full", "d", "=", "3"] for line in lines)
    assert any(line.split()[:2] == ["taurus_sso", "trajectory"] and "Sec 4.4" in line for line in lines)
    listed = {line.split()[0] for line in lines if line.startswith("  ")}
    assert listed == set(catalog.motor_names()) | set(catalog.aero_names()) | set(catalog.study_names())
    p = lvmdo("--version")
    assert p.returncode == 0 and p.stdout.strip() == f"lvmdo {__version__}"


# what OpenMDAO prints when it computes a total coloring (openmdao/utils/coloring.py) and its
# deprecation warning for INF_BOUND, read by Dymos at import (openmdao/core/constants.py)
OPENMDAO_LINES = ("Jacobian shape", "FWD solves", "Coloring created on", "Time to compute", "INF_BOUND",
                  "Warning", "Dense total jacobian")
COARSE = [f"--set=phases.{k}.segments=2" for k in range(4)]  # Delta III, 4 phases x 2 segments


def test_quiet_staging_prints_nothing(tmp_path):
    p = lvmdo("run", "studies/table3_2_3stage_150kg.toml", "--quiet", "--out", str(tmp_path / "r"))
    assert p.returncode == 0 and p.stdout == "" and p.stderr == ""


@pytest.mark.slow
def test_quiet_trajectory_prints_nothing_and_default_shows_no_openmdao_internals(tmp_path):
    env = {"LVMDO_NO_COLORING_CACHE": "1"}  # the coloring is computed (and would be reported) each run
    p = lvmdo("run", "delta3_gto", "--quiet", "--out", str(tmp_path / "q"), *COARSE, env_extra=env)
    assert p.returncode == 0 and p.stdout == "" and p.stderr == "", p.stdout + p.stderr
    p = lvmdo("run", "delta3_gto", "--json", "--out", str(tmp_path / "d"), *COARSE, env_extra=env)
    assert p.returncode == 0, p.stderr
    for text in OPENMDAO_LINES:
        assert text not in p.stdout and text not in p.stderr, text
    s = json.loads(p.stdout)  # stdout is the summary alone
    # SOCS optimum 7529.712 kg (thesis Sec 4.2); 2 segments a phase stay within 0.1 %
    assert s["status"] == "optimal" and s["final_mass"] == pytest.approx(7529.712, rel=1e-3)
    assert "iter" in p.stderr and "status: OPTIMAL" in p.stderr  # lvmdo's own progress and table
    # OpenMDAO's coloring report is kept in the run directory
    assert "Coloring created on" in (Path(s["run_dir"]) / "run.log").read_text()


QUIET_DOE = coarse_delta3_doe("doe_quiet", (4164, 4300))


@pytest.mark.slow
def test_quiet_doe_prints_nothing_and_logs_what_openmdao_prints(tmp_path):
    # every case builds its own Problem named after the base study: OpenMDAO warns "The problem
    # name 'delta3_gto' already exists" from the second case on, and reports (or loads) the total
    # coloring of each; with --quiet all of it belongs in the DOE's run.log, not on the terminal
    study = tmp_path / "doe_quiet.toml"
    study.write_text(QUIET_DOE, encoding="utf-8")
    p = lvmdo("doe", str(study), "--quiet", "--out", str(tmp_path / "r"))
    assert p.returncode == 0, p.stderr
    assert p.stdout == "" and p.stderr == "", p.stdout + p.stderr
    (run_dir,) = (tmp_path / "r" / "doe_quiet").iterdir()
    log = (run_dir / "run.log").read_text()
    assert "coloring" in log and "The problem name 'delta3_gto' already exists" in log
    # the case solves did run: a Delta III from 4164 kg of payload is the thesis's 7529.7 kg
    # final mass (Sec 4.2); 2 segments a phase stay within 0.1 %
    with open(run_dir / "cases.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["status"] for r in rows] == ["optimal", "optimal"]
    assert float(rows[0]["final_mass"]) == pytest.approx(7529.712, rel=1e-3)


@pytest.mark.slow
def test_quiet_run_that_does_not_converge_says_so_in_one_line(tmp_path):
    p = lvmdo("run", "delta3_gto", "--quiet", "--out", str(tmp_path / "q"), *COARSE, "--set=driver.max_iter=2")
    assert p.returncode == 1 and p.stdout == ""
    (line,) = p.stderr.splitlines()
    assert line.startswith("delta3_gto: NOT CONVERGED, report: ") and Path(line.split("report: ")[1]).is_dir()
