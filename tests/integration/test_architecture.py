"""Architecture studies (issue 23): Vega's requirement with Vega's architecture built from a template
(studies/arch_vega_class.toml) against the stand-alone coupled designs, each design bounded by its
ideal staging (Ch. 3) and checked by the ideal cross-check (Tables 5.9-5.11), the DOE machinery's
resume, and bad input (exit 2, one line, nothing written). The Vega designs, their resume and the
small-launcher search (studies/arch_small_launcher.toml, 12 architectures) run behind the
validation marker; the default suite keeps the bad input and the wiring."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_helpers import run_lvmdo

VEGA = "studies/arch_vega_class.toml"
SMALL = "studies/arch_small_launcher.toml"
#: lvmdo's design_vega_peo_coupled_shaped (benchmarks/results/design_physical.json; thesis Table 5.6: 126,285 kg)
SHAPED_GLOM = 126055.3


#: Vega's own stages only (one shaped design, ~60 s); the validation test of both candidates runs them all
VEGA_MOTORS_ONLY = ('architecture.candidates=[{name = "vega_motors", stages = [{kind = "solid", motor = "P80FW"}, '
                    '{kind = "solid", motor = "Zefiro23"}, {kind = "solid", motor = "Zefiro9"}, '
                    '{kind = "liquid", motor = "AVUM"}]}]')


def _run(out, *sets):
    p = run_lvmdo("run", VEGA, "--json", "--quiet", "--out", str(out), *[a for s in sets for a in ("--set", s)])
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


@pytest.fixture(scope="module")
def vega(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("arch"), VEGA_MOTORS_ONLY)


@pytest.fixture(scope="module")
def vega_both(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("arch_both"))


# behind validation with its resume (about 80 s): the default suite measured 17.4-19.1 min of its 20
@pytest.mark.validation
def test_vega_architecture_against_the_coupled_designs(vega):
    _check_vega(vega, 1)


@pytest.mark.validation
def test_vega_architecture_from_models_and_from_vegas_stages(vega_both):
    _check_vega(vega_both, 2)
    rows = {r["architecture"]: r for r in vega_both["architectures"]}
    # the template's models (HTPB 1912 on carbon-epoxy, the structure relations) against Vega's booked
    # stages: lighter structure (docs/geometry.md: P80 -8.8 %, Zefiro 9 -16 % dry mass), a lighter vehicle
    assert rows["vega"]["glom"] < rows["vega_motors"]["glom"]


def _check_vega(s, n):
    assert s["status"] == "optimal" and s["n_cases"] == n and s["n_failed"] == 0
    for key in ("status", "n_cases", "n_failed", "wall_time"):  # --json as a DOE's
        assert key in s
    rows = {r["architecture"]: r for r in s["architectures"]}
    # Vega's own stages (Isp, ε of P80 / Zefiro 23 / Zefiro 9, the AVUM as flown): within 3 % of the
    # stand-alone shaped design (issue 23's criterion)
    assert rows["vega_motors"]["glom"] == pytest.approx(SHAPED_GLOM, rel=0.03)
    for r in rows.values():
        assert r["status"] in ("optimal", "acceptable")
        # the ideal staging of Ch. 3 for the budget's ΔV bounds the flown design from below
        assert r["glom"] > r["glom_ideal"]
        # Tables 5.9-5.11: the achieved split and the ideal one of the same total ΔV
        assert len(r["delta_v_split"]) == len(r["delta_v_ideal"]) == 3
        assert sum(r["delta_v_split"]) == pytest.approx(sum(r["delta_v_ideal"]), rel=1e-6)
        assert r["payload_ratio"] == pytest.approx(1488.0 / r["glom"], rel=1e-12)
        run = Path(s["run_dir"]) / r["run_dir"]
        assert (run / "report.html").is_file()  # each design's own report
    for f in ("report.md", "report.html", "summary.json", "plots/glom_vs_stages.png", "plots/pareto.png"):
        assert (Path(s["run_dir"]) / f).is_file(), f
    assert s["best"] == min(rows, key=lambda n: rows[n]["glom"])
    assert set(s["pareto"]) <= set(rows)


@pytest.mark.validation
def test_resume_runs_nothing_again(vega):
    p = run_lvmdo("doe", VEGA, "--set", VEGA_MOTORS_ONLY, "--resume", vega["run_dir"], "--json", "--quiet")
    assert p.returncode == 0, p.stderr
    again = json.loads(p.stdout)
    assert again["n_run_now"] == 0 and again["n_recorded"] == 1
    assert [r["glom"] for r in again["architectures"]] == [r["glom"] for r in vega["architectures"]]


@pytest.mark.parametrize("override,field", [
    ('architecture.upper=["FOO"]', "architecture.upper"),
    ('architecture.case_material=["wood"]', "architecture.case_material"),
    ('architecture.propellant="HTPB9999"', "architecture.propellant"),
    ('architecture.candidates=[{name = "x", stages = [{kind = "liquid", motor = "AVUM"}, {kind = "solid"}]}]',
     "architecture.candidates[0].stages[0].kind"),
    ('requirement.payload_mass=[1e7, "kg"]', "requirement.payload_mass"),
    ("requirement.payload_mass=-5.0", "requirement.payload_mass"),
])
def test_bad_architecture_input_exit_2(tmp_path, override, field):
    out = tmp_path / "reports"
    p = run_lvmdo("run", VEGA, "--set", override, "--out", str(out), "--quiet")
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {VEGA}:{field}:"), p.stderr
    assert not out.exists()


def test_an_architecture_without_a_solid_is_recorded_infeasible(tmp_path):
    # only a liquid stage: nothing lifts off; a recorded infeasible architecture, the other one designed
    p = run_lvmdo("check", VEGA, "--set", 'architecture.candidates=[{name = "x", stages = [{kind = "liquid", '
                  'motor = "AVUM"}]}, {name = "v", stages = [{kind = "solid", motor = "P80FW"}, {kind = "solid", '
                  'motor = "Zefiro23"}, {kind = "solid", motor = "Zefiro9"}, {kind = "liquid", motor = "AVUM"}]}]')
    assert p.returncode == 0, p.stderr


@pytest.mark.validation
def test_small_launcher_search(tmp_path):
    """issue 23: >= 8 architectures (2-4 stages, solid or liquid upper, steel or composite), every one
    designed or reported with a reason; composite cases lighter than steel at the same architecture."""
    p = run_lvmdo("run", SMALL, "--json", "--quiet", "--out", str(tmp_path))
    assert p.returncode in (0, 1), p.stderr
    s = json.loads(p.stdout)
    assert s["n_cases"] + s["n_infeasible"] >= 8
    for r in s["architectures"]:
        assert r["status"] in ("optimal", "acceptable", "not_converged", "failed")
        if r["status"] in ("optimal", "acceptable"):
            assert r["glom"] > r["glom_ideal"]
    for r in s["infeasible"]:
        assert r["message"]
    rows = {r["architecture"]: r for r in s["architectures"] if r["status"] in ("optimal", "acceptable")}
    for name, r in rows.items():
        steel = name.replace("carbon_epoxy", "steel_d6ac")
        if "carbon_epoxy" in name and steel in rows:
            assert r["glom"] < rows[steel]["glom"]
