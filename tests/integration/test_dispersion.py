"""Dispersion studies (issue 24) on the Taurus SSO mission (studies/taurus_sso.toml, ~6 s a solve):
the Monte Carlo machinery against closed forms, resume, bad input; the linear (KKT) check, the
reproducibility on 2 MPI ranks and the shipped mc_vega_peo run behind the validation marker."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from cli_helpers import run_lvmdo

ROOT = Path(__file__).resolve().parents[2]
#: the last stage's dry mass (components/motors/Orion38.toml, stage structural mass)
ORION38_DRY = 356.5

STRUCT = '''[study]
name = "mc_struct"
kind = "dispersion"

[dispersion]
base = "taurus_sso"
samples = 3
seed = 2
quantities = [{{ name = "structural_mass:orion38", distribution = "uniform", bounds = [0.009, 0.011] }}{extra}]
'''


def _write(tmp_path, text, name="mc.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _run(path, out, *args):
    p = run_lvmdo("run", str(path), "--json", "--quiet", "--out", str(out), *args)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def _table(s):
    return list(csv.DictReader(open(Path(s["run_dir"]) / s["case_table"], encoding="utf-8")))


@pytest.fixture(scope="module")
def struct(tmp_path_factory):
    d = tmp_path_factory.mktemp("mc")
    return _run(_write(d, STRUCT.format(extra="")), d / "r")


def test_last_stage_dry_mass_trades_one_for_one_with_payload(struct):
    """The dry mass of the stage that reaches the orbit is carried to the end: every sample's
    re-optimized payload is the nominal's less δ m_s (dJ/dm_s = -1), and flown open loop with the
    nominal controls the same solids burn the same impulse, so the final mass is the nominal's
    plus δ m_s (lvmdo.post.open_loop's mass bookkeeping)."""
    s = struct
    assert s["status"] == "optimal" and s["n_cases"] == 3 and s["n_failed"] == 0 and s["warm_started"] == 3
    for key in ("status", "n_cases", "n_failed", "wall_time"):  # --json as a DOE's
        assert key in s
    nominal = s["nominal"]["objective"]
    assert nominal == pytest.approx(804.07, abs=0.05)  # benchmarks/results/missions_warm.json (Table 4.21: 787)
    rows = _table(s)
    for r in rows:
        delta = float(r["structural_mass:orion38"])
        assert 0.009 <= delta <= 0.011
        assert float(r["objective"]) - nominal == pytest.approx(-ORION38_DRY * delta, abs=0.01)
    fm = s["open_loop"]["final_mass_error"]
    deltas = sorted(float(r["structural_mass:orion38"]) * ORION38_DRY for r in rows)
    assert fm["min"] == pytest.approx(deltas[0], abs=1e-3) and fm["max"] == pytest.approx(deltas[-1], abs=1e-3)
    # the KKT sensitivity of the same quantity (lvmdo sens) is the -1 of the closed form
    item = s["linear_check"]["items"][0]
    assert item["derivative"] == pytest.approx(-1.0, abs=1e-6) and item["value"] == pytest.approx(ORION38_DRY)
    # the reserve: nominal less the lowest payload (3 samples: the 0.3 % quantile is the minimum)
    assert s["reserve"]["value"] == pytest.approx(nominal - min(float(r["objective"]) for r in rows), rel=1e-12)
    for ip in s["open_loop"]["impact_ellipses"]:
        assert ip["n"] == 3 and ip["semi_major_km"] >= ip["semi_minor_km"] >= 0
    run = Path(s["run_dir"])
    for f in ("report.md", "report.html", "summary.json", "cases.csv", "plots/histogram.png", "plots/impacts.png"):
        assert (run / f).is_file(), f
    worst = s["worst"][0]
    assert worst["set"][0].startswith("vehicle.stages.3.structural_mass=")


def test_resume_runs_no_sample_again(struct, tmp_path):
    study = Path(struct["run_dir"]) / "study.toml"
    p = run_lvmdo("doe", str(study), "--resume", struct["run_dir"], "--json", "--quiet")
    assert p.returncode == 0, p.stderr
    again = json.loads(p.stdout)
    assert again["n_run_now"] == 0 and again["n_recorded"] == 3
    assert [r["objective"] for r in again["samples"]] == [r["objective"] for r in struct["samples"]]


@pytest.mark.parametrize("override,field", [
    ("dispersion.quantities.0.sigma=-0.01", "dispersion.quantities[0].sigma"),
    ('dispersion.quantities.0.name="thrust:nope"', "dispersion.quantities[0].name"),
    ('dispersion.quantities.0.name="wobble"', "dispersion.quantities[0].name"),
    ("dispersion.quantities.0.bounds=[0.011, 0.009]", "dispersion.quantities[0].bounds"),
    ("dispersion.samples=0", "dispersion.samples"),
    ('dispersion.quantities.0.distribution="normal"', "dispersion.quantities[0].sigma"),
    ('dispersion.base="motor_p80"', "dispersion.base"),
])
def test_bad_dispersion_input_exit_2(tmp_path, override, field):
    path = _write(tmp_path, STRUCT.format(extra=""))
    out = tmp_path / "reports"
    p = run_lvmdo("run", str(path), "--set", override, "--out", str(out), "--quiet")
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}:{field}"), p.stderr
    assert not out.exists()


@pytest.mark.validation
def test_linear_check_small_dispersions(tmp_path):
    """issue 24: for small dispersions the KKT variance Σ (∂J/∂θ_i θ_i σ_i)² and the Monte Carlo
    variance agree within 10 % (every stage's dry mass 1 %, C_D 2 %: the quantities lvmdo sens
    knows; 64 Sobol' samples)."""
    text = '''[study]
name = "mc_linear"
kind = "dispersion"

[dispersion]
base = "taurus_sso"
samples = 64
seed = 3
open_loop = false
quantities = [
  { name = "structural_mass:castor120", sigma = 0.01 },
  { name = "structural_mass:orion50sg", sigma = 0.01 },
  { name = "structural_mass:orion50", sigma = 0.01 },
  { name = "structural_mass:orion38", sigma = 0.01 },
  { name = "cd_scale", sigma = 0.02 },
]
'''
    s = _run(_write(tmp_path, text), tmp_path / "r")
    lc = s["linear_check"]
    assert lc["complete"] and s["n_failed"] == 0
    # 0.913 when this was written: the variance of 64 samples' variance is itself ~18 %
    assert lc["variance_ratio"] == pytest.approx(1.0, abs=0.10)
    # with the covariance of the deviations drawn, only the response's nonlinearity remains
    assert lc["variance_ratio_realized"] == pytest.approx(1.0, abs=0.02)
    assert s["sensitivity"]["r2"] > 0.95  # a linear response: the regression explains it


@pytest.mark.validation
def test_same_table_on_two_ranks(struct, tmp_path):
    """issue 24: the same seed gives the same table serially and on 2 MPI ranks (each sample starts
    from the nominal, not from what its rank solved before)."""
    mpirun = Path(sys.executable).parent / "mpirun"
    if not mpirun.is_file():
        pytest.skip("mpirun not installed")
    study = Path(struct["run_dir"]) / "study.toml"
    env = {**os.environ, "OPENMDAO_USE_MPI": "0", "OMP_NUM_THREADS": "1",
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    flags = ["--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    p = subprocess.run([str(mpirun), *flags, "-n", "2", sys.executable, "-m", "lvmdo", "doe", str(study),
                        "--out", str(tmp_path / "mpi"), "--json", "--quiet"], capture_output=True, text=True,
                       env=env, cwd=ROOT, timeout=900)
    assert p.returncode == 0, p.stderr
    mpi = json.loads(p.stdout)
    assert mpi["ranks"] == 2
    for a, b in zip(mpi["samples"], struct["samples"]):
        assert a["objective"] == pytest.approx(b["objective"], rel=1e-9)


@pytest.mark.validation
def test_design_base_reserve_costs_glom(tmp_path):
    """studies/mc_design_vega_const.toml with 4 samples: the design's vehicle flown for maximum
    payload carries the design's payload (the design is optimal: its vehicle lifts 1488 kg and no
    more, 0.5 %), and the design solved again with the reserve weighs more."""
    s = _run(ROOT / "studies" / "mc_design_vega_const.toml", tmp_path / "r", "--set", "dispersion.samples=4")
    d = s["design"]
    assert d["status"] in ("optimal", "acceptable") and d["status_with_reserve"] in ("optimal", "acceptable")
    assert d["vehicle_payload"] == pytest.approx(1488.0, rel=0.005)
    assert d["reserve"] > 0 and d["glom_with_reserve"] > d["glom"]
    assert d["glom_added"] == pytest.approx(d["glom_with_reserve"] - d["glom"], rel=1e-12)
