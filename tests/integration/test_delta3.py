"""Delta III GTO (thesis Sec 4.2) end to end through the CLI, against the published optima."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(tmp, *extra):
    env = dict(os.environ, OPENMDAO_USE_MPI="0")
    p = subprocess.run([sys.executable, "-m", "lvmdo", "run", "studies/delta3_gto.toml", "--json", "--quiet",
                        "--out", str(tmp), *extra], cwd=ROOT, capture_output=True, text=True, env=env, timeout=900)
    return p


@pytest.fixture(scope="module")
def delta3(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("delta3")
    p = _run(tmp)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout)


def test_final_mass_and_time_match_published_optima(delta3):
    assert delta3["status"] == "optimal"
    # Betts (SOCS) 7529.712 kg; PSOPT 7529.661 kg, t_f 924.1413 s (shared/data/public-data.md)
    assert delta3["final_mass"] == pytest.approx(7529.712, abs=0.5)
    assert delta3["final_time"] == pytest.approx(924.1413, abs=0.2)


def test_thesis_secondary_results(delta3):
    # thesis Sec 4.2.5: remaining fuel 886 kg, second-stage burn 663.1 s; Table 4.4: true anomaly 6.78 deg
    assert delta3["remaining_propellant"] == pytest.approx(886.0, abs=1.0)
    upper = delta3["phases"][-1]
    assert upper["tf"] - upper["t0"] == pytest.approx(663.1, abs=0.1)
    assert delta3["orbit"]["ta"] == pytest.approx(6.78, abs=0.01)


def test_orbit_elements_to_target(delta3):
    # Eqs 4.61-4.65 to 1e-6 relative (issue 4)
    o, t = delta3["orbit"], delta3["target"]
    for key in ("a", "e", "i", "raan", "argp"):
        assert o[key] == pytest.approx(t[key], rel=1e-6), key


def test_resimulation_agrees(delta3):
    err = delta3["resimulation_error"]
    assert err["success"]
    # the explicit re-integration of the optimal controls lands within 50 m / 0.5 m/s of the
    # collocation's final state (measured: 0.2 m, 6e-4 m/s on this mesh)
    assert err["position_error"] < 50.0
    assert err["velocity_error"] < 0.5
    assert abs(err["a_error"]) < 2.0e3


def test_run_directory_contents(delta3):
    run = Path(delta3["run_dir"])
    for name in ("summary.json", "report.md", "trajectory.csv", "cases.db"):
        assert (run / name).is_file(), name
    assert len(list((run / "plots").glob("*.png"))) >= 15
    # everything OpenMDAO wrote stays inside the run directory
    assert not list(ROOT.glob("*_out"))
    summary = json.loads((run / "summary.json").read_text())
    for key in ("status", "objective", "final_mass", "payload_mass", "glom", "final_time", "phases", "orbit", "nlp",
                "resimulation_error"):
        assert key in summary
    assert summary["glom"] == pytest.approx(301454.0, abs=1e-6)  # Eq 4.52 with Table 4.2 masses
    nlp = summary["nlp"]
    assert nlp["n_vars"] > 0 and nlp["n_cons"] > 0 and nlp["iterations"] > 0


def test_not_converged_exit_1(tmp_path, delta3):
    p = _run(tmp_path, "--set", "driver.max_iter=3")
    assert p.returncode == 1
    s = json.loads(p.stdout)
    assert s["status"] == "not_converged"
    # same model structure as the module's first run: its total coloring came from the cache
    assert s["nlp"]["coloring_cached"] is True
    report = (Path(s["run_dir"]) / "report.md").read_text()
    assert "NOT CONVERGED" in report.splitlines()[0]
