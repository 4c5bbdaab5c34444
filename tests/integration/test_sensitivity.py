"""Post-optimality sensitivities (lvmdo.post.sensitivity, ``lvmdo sens``) against central finite
differences of re-optimizations: Delta III on a coarse mesh in the default run, Vega PEO
(studies/sens_vega_peo.toml) under ``-m validation``."""
import json
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import run_lvmdo, sens_parameter, sens_summary, set_args

ROOT = Path(__file__).resolve().parents[2]
DELTA3 = "studies/delta3_gto.toml"
#: coarse Delta III mesh (study: 10 segments per phase) with an ADDED dynamic-pressure limit of
#: 55 kPa in the first phase; unconstrained, this mesh's optimum reaches 61.4 kPa there
DELTA3_SENS = [f"phases.{k}.segments={n}" for k, n in enumerate((4, 4, 4, 6))] + [
    'phases.0.constraints.q_max=[55, "kPa"]',
    'sensitivity.parameters=["isp:upper", "q_max:boost6", "target.a", "structural_mass:stage2", "cd_scale"]',
    'sensitivity.check=["isp:upper", "q_max:boost6", "target.a"]',
    'sensitivity.steps={"q_max:boost6" = 200.0}',
]


def lvmdo(*args, timeout=900):
    return run_lvmdo(*args, timeout=timeout)


_sets = set_args


@pytest.fixture(scope="module")
def delta3_sens(tmp_path_factory):
    return sens_summary(DELTA3, tmp_path_factory.mktemp("sens"), DELTA3_SENS)


_param = sens_parameter


def test_kkt_residual_and_active_set(delta3_sens):
    k = delta3_sens["sensitivity"]["kkt"]
    # stationarity grad J = A^T lambda solved by least squares: measured residual 4.58e-8 (scaled,
    # relative; this tree 2026-12-18, lvmdo sens --check on DELTA3_SENS)
    assert k["residual"] < 5e-7
    assert k["sign_violations"] == 0
    assert k["active"]["inequality"] >= 1  # the added q limit touches at the first phase's max-q node


def test_isp_sensitivity_matches_reoptimizations(delta3_sens):
    p = _param(delta3_sens, "isp:upper")
    fd = p["fd"]
    assert fd["converged"]
    # measured (this tree): 18.173269 kg/s from the multipliers, 18.173280 by central FD of
    # re-optimizations (h = 0.467 s): 6.4e-7 relative
    assert p["derivative"] == pytest.approx(fd["derivative"], rel=7e-6)
    assert 15.0 < p["derivative"] < 25.0


def test_q_max_bound_sensitivity_sign_and_value(delta3_sens):
    p = _param(delta3_sens, "q_max:boost6")
    fd = p["fd"]
    assert fd["converged"]
    # raising an active upper limit of a maximised objective raises it: dJ*/dq_max = lambda >= 0;
    # measured (this tree) 1.63240e-3 kg/Pa (multiplier) vs 1.63273e-3 (central FD, h = 200 Pa):
    # 2.0e-4 relative
    assert p["derivative"] > 0
    assert p["derivative"] == pytest.approx(fd["derivative"], rel=2e-3)
    assert fd["plus"]["objective"] > delta3_sens["final_mass"] > fd["minus"]["objective"]


def test_multipliers_agree_with_ipopts_own(delta3_sens):
    # an independent value: IPOPT's multipliers of the terminal-orbit constraints (its convention
    # L = f_s + lam^T g_s in the driver's scaling, converted to dJ*/dc in physical units) against
    # the least-squares KKT solve from OpenMDAO totals
    # measured (this tree): 2.6e-7 (a), 3.0e-7 (e), 2.4e-6 (inc), 8.4e-6 (q) relative
    pairs = delta3_sens["sensitivity"]["driver_multipliers"]
    for name in ("orbit.a", "orbit.e", "orbit.inc", "traj.boost6.timeseries.q"):
        ours, ipopt = pairs[name]
        assert ours == pytest.approx(ipopt, rel=1e-4), name
    # and the target's against central FD of re-optimizations (1 km step): measured -4.108343e-4
    # vs -4.108452e-4 kg/m, 2.7e-5 relative
    p = _param(delta3_sens, "target.a")
    assert p["fd"]["converged"]
    assert p["derivative"] == pytest.approx(p["fd"]["derivative"], rel=3e-4)


def test_run_directory_files(delta3_sens):
    run = Path(delta3_sens["run_dir"])
    for name in ("summary.json", "report.md", "sensitivity.json", "sensitivity.csv", "tornado.png"):
        assert (run / name).is_file(), name
    s = json.loads((run / "sensitivity.json").read_text())
    assert [p["name"] for p in s["parameters"]] == ["isp:upper", "q_max:boost6", "target.a",
                                                    "structural_mass:stage2", "cd_scale"]
    rows = (run / "sensitivity.csv").read_text().splitlines()
    assert len(rows) == 6 and rows[0].startswith("parameter,unit,value")
    assert "Sensitivities of the optimum" in (run / "report.md").read_text()


def test_tornado_bars_order_and_size():
    from lvmdo.reports.sensitivity_plots import tornado_bars

    sens = {"swing": 0.01, "parameters": [
        {"name": "a", "unit": "s", "value": 400.0, "derivative": 2.0},     # ±8 kg
        {"name": "b", "unit": "kg", "value": 1000.0, "derivative": -0.1},  # ∓1 kg
    ]}
    bars = tornado_bars(sens)
    assert [b[0].split()[0] for b in bars] == ["b", "a"]  # largest last (top of the chart)
    assert bars[1][1:] == pytest.approx((-8.0, 8.0))  # dJ/dθ · 1 % · θ = 2 × 4
    assert bars[0][1:] == pytest.approx((1.0, -1.0))  # -0.1 × 10


@pytest.mark.parametrize("override,field", [
    ('sensitivity.parameters=["isp:nope"]', "sensitivity.parameters.0"),
    ('sensitivity.parameters=["q_max:boost6"]', "sensitivity.parameters.0"),  # no q_max in boost6
    ('sensitivity.parameters=["bogus"]', "sensitivity.parameters.0"),
    ('sensitivity.check=["isp:upper"]', "sensitivity.check"),  # not in parameters
])
def test_bad_sensitivity_input_exit_2(tmp_path, override, field):
    base = 'sensitivity.parameters=["target.a"]'
    p = lvmdo("sens", DELTA3, "--set", base, "--set", override, "--out", str(tmp_path / "r"))
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()
    assert len(line) == 1 and line[0].startswith(f"error: {DELTA3}:{field}:"), p.stderr
    assert not (tmp_path / "r").exists()


def test_sens_needs_a_sensitivity_table(tmp_path):
    p = lvmdo("sens", DELTA3, "--out", str(tmp_path / "r"))
    assert p.returncode == 2 and "sensitivity: missing section" in p.stderr
    assert not (tmp_path / "r").exists()


def test_not_converged_exit_1_and_no_checks(tmp_path):
    p = lvmdo("sens", DELTA3, "--check", "--json", "--quiet", "--out", str(tmp_path),
              *_sets([f"phases.{k}.segments={n}" for k, n in enumerate((4, 4, 4, 6))]
                     + ["driver.max_iter=3", 'sensitivity.parameters=["isp:upper"]']))
    assert p.returncode == 1, p.stderr[-2000:]
    s = json.loads(p.stdout)["sensitivity"]
    assert s["at_optimum"] is False
    assert "fd" not in s["parameters"][0]  # no re-optimizations around a point that is not an optimum
    assert "NOT CONVERGED" in (Path(json.loads(p.stdout)["run_dir"]) / "report.md").read_text()


@pytest.mark.validation
def test_vega_peo_sensitivities_vs_finite_differences(tmp_path):
    """studies/sens_vega_peo.toml: the payload's sensitivities; the checked ones (AVUM Isp, the
    added q_max of the P80 phase, the target altitude) agree with central FD of re-optimizations.

    Measured (this tree, 2026-12-18, lvmdo sens --check, optimal, 1496.62 kg): multipliers vs FD
    2.00935 vs 2.01129 kg/s (-9.7e-4), 2.80878e-3 vs 2.81620e-3 kg/Pa (-2.6e-3), -6.66687e-4 vs
    -6.67501e-4 kg/m (-1.2e-3); allowed about 10x each."""
    p = lvmdo("sens", "studies/sens_vega_peo.toml", "--check", "--json", "--quiet", "--out", str(tmp_path),
              timeout=5400)
    assert p.returncode == 0, p.stderr[-3000:]
    s = json.loads(p.stdout)
    k = s["sensitivity"]["kkt"]
    assert k["residual"] < 2e-4  # measured 6.3e-5 (active set at slack 1e-4)
    checked = [q for q in s["sensitivity"]["parameters"] if "fd" in q]
    assert {q["name"] for q in checked} == {"isp:AVUM", "q_max:p80", "target.altitude"}
    rel = {"isp:AVUM": 1e-2, "q_max:p80": 3e-2, "target.altitude": 1.2e-2}  # 10x measured, docstring
    for q in checked:
        assert q["fd"]["converged"], q["name"]
        assert q["derivative"] == pytest.approx(q["fd"]["derivative"], rel=rel[q["name"]]), q["name"]
    # signs a designer expects: more AVUM Isp, a looser q limit -> more payload; higher orbit -> less
    assert _param(s, "isp:AVUM")["derivative"] > 0
    assert _param(s, "q_max:p80")["derivative"] > 0
    assert _param(s, "target.altitude")["derivative"] < 0
    assert np.isfinite([q["derivative"] for q in s["sensitivity"]["parameters"]]).all()
