"""Vehicle design studies (thesis Ch. 5): validation, the coupled constant-thrust Vega design on a
coarse mesh, the designed separations and GLOM bookkeeping, and the mass-linkage component."""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.catalog import read_study_dict
from lvmdo.constants import G0
from lvmdo.errors import StudyError
from lvmdo.mass.separation import SeparationMassComp
from lvmdo.study.loader import validate_study

STUDIES = Path(__file__).resolve().parents[2] / "studies"
CONST = STUDIES / "design_vega_peo_coupled_const.toml"
#: coarse mesh of the default test run (the study uses 8 / 6 / 6 / 8 segments)
COARSE = {0: 5, 1: 4, 2: 4, 3: 5}


def _data(path=CONST):
    return read_study_dict(path)


def _validate(data):
    return validate_study(copy.deepcopy(data))


def test_design_studies_validate():
    for name in ("design_vega_peo_coupled_const", "design_vega_peo_coupled_shaped",
                 "design_vega_peo_coupled_shaped_unconstrained", "design_vega_peo_decoupled"):
        study = _validate(_data(STUDIES / f"{name}.toml"))
        assert study.study.kind == "design" and study.design is not None


@pytest.mark.parametrize("edit, field", [
    # T/W < 1 at lift-off for the largest allowed first-stage thrust (GLOM ~127 t needs > 1.25 MN)
    (lambda d: d["design"]["stages"][0].update(thrust_bounds=[[500, 1000], "kN"]), "design.stages"),
    # reversed burn-time bounds
    (lambda d: d["design"]["stages"][0].update(burn_time=None, burn_time_bounds=[[120, 60], "s"]) or
     d["design"]["stages"][0].pop("burn_time"), "design.stages[0].burn_time_bounds"),
    # reversed thrust bounds
    (lambda d: d["design"]["stages"][1].update(thrust_bounds=[[1500, 200], "kN"]), "design.stages[1].thrust_bounds"),
    # a designed stage that is not a stage of the vehicle
    (lambda d: d["design"]["stages"][2].update(name="Z7"), "design.stages[2].name"),
    # a designed stage that no phase burns
    (lambda d: d["phases"][2]["burn"].clear() or d["phases"][2].update(duration=[10, "s"]),
     "design.stages[2].name"),
    # TR < 1 (Eq 5.3 needs T_max/T_min <= TR with TR >= 1)
    (lambda d: d["design"]["stages"][0].update(thrust_model="shaped", segments=3, thrust_max=[4000, "kN"],
                                               thrust_ratio_max=0.8), "design.stages[0].thrust_ratio_max"),
])
def test_design_bad_input_is_one_line(edit, field):
    data = _data()
    edit(data)
    with pytest.raises(StudyError) as err:
        _validate(data)
    text = err.value.one_line()
    assert "\n" not in text and "allowed" in text
    assert text.startswith(field), text


def test_separation_mass_partials():
    prob = om.Problem()
    prob.model.add_subsystem("c", SeparationMassComp(separations=[("a", 540.0, ["S1"]), ("b", 0.0, ["S2", "S3"])],
                                                     stages=["S1", "S2", "S3"]))
    prob.setup(force_alloc_complex=True)
    for k, v in {"c.m_final:a": 5e4, "c.m_initial:a": 3e4, "c.m_s:S1": 7e3, "c.m_s:S2": 2e3, "c.m_s:S3": 8e2,
                 "c.m_final:b": 2e4, "c.m_initial:b": 1.5e4, "c.m_liftoff": 1.2e5, "c.glom": 1.19e5}.items():
        prob.set_val(k, v)
    prob.run_model()
    # independent: c = m_f - m_0 - drop (Eqs 4.70-4.72 with the designed dry masses)
    assert prob.get_val("c.c:a")[0] == pytest.approx(5e4 - 3e4 - 540.0 - 7e3)
    assert prob.get_val("c.c:b")[0] == pytest.approx(2e4 - 1.5e4 - 2e3 - 8e2)
    assert prob.get_val("c.liftoff")[0] == pytest.approx(1e3)
    assert_partials(prob, method="cs", atol=1e-10, rtol=1e-10)


@pytest.fixture(scope="module")
def coupled_const(tmp_path_factory):
    from lvmdo.pipeline import run_study

    overrides = [f"phases.{k}.segments={n}" for k, n in COARSE.items()]
    from lvmdo.study.loader import apply_overrides

    study = validate_study(apply_overrides(_data(), overrides))
    return run_study(study, tmp_path_factory.mktemp("design"))


def test_coupled_constant_thrust_vega(coupled_const):
    """Thesis Table 5.5 (coupled, constant thrust, t_b = 90 s): GLOM 127,245 kg. lvmdo on the
    coarse mesh: optimal, GLOM within the 2 % goal (measured 127,007.5 kg, -0.19 %, this tree
    2026-12-18; the study's mesh: 126,998 kg). The mass linkages below are exact up to roundoff
    (measured: lift-off 1.5e-11 kg, separation drops <= 7.3e-12 kg, burnt propellant 1.1e-15
    relative); allowed 1e-6 kg / 1e-9: how close an IPOPT iterate is to its constraints depends on
    its path, which round-off moves between machines, so the bound leaves room for the solver's
    feasibility at convergence (these are linear constraints, met to round-off after a full step),
    not only this machine's digits."""
    res = coupled_const.result
    assert res.status == "optimal"
    d = res.summary["design"]
    assert d["glom"] == pytest.approx(127245.0, rel=0.02)
    # bookkeeping of Table 5.12: GLOM = m1 + m2 + m3 + 1265 kg (AVUM 577 + 688) + 540 kg fairing + 1488 kg
    assert d["fixed_items"] == pytest.approx({"AVUM": 1265.0, "fairing": 540.0, "payload": 1488.0})
    assert d["glom"] == pytest.approx(sum(s["m_stage"] for s in d["stages"]) + 1265.0 + 540.0 + 1488.0, abs=1e-6)
    # the trajectory starts at the GLOM (the lift-off constraint)
    assert res.summary["phases"][0]["m0"] == pytest.approx(d["glom"], abs=1e-6)
    isp = {"P80": 280.0, "Z23": 287.5, "Z9": 295.9}  # motor files (thesis Table 4.5)
    eps = {"P80": 8533.0 / 96243.0, "Z23": 2486.0 / 26300.0, "Z9": 1433.0 / 12000.0}
    for s in d["stages"]:
        assert s["t_b"] == pytest.approx(90.0)
        # Eqs 5.1-5.2: m_p = T t_b / (Isp g0) with constant thrust
        assert s["m_p"] == pytest.approx(s["T_avg"] * 90.0 / (isp[s["name"]] * G0), rel=1e-9)
        # Eq 3.12: m_s = eps / (1 - eps) m_p
        assert s["m_s"] == pytest.approx(eps[s["name"]] / (1 - eps[s["name"]]) * s["m_p"], rel=1e-9)
    # the mass dropped at each separation is the designed dry mass (+ the fairing with stage 2):
    # m_f(k) - m_0(k+1), from the solved trajectory
    ph = res.summary["phases"]
    drops = {"P80": ph[0]["mf"] - ph[1]["m0"], "Z23": ph[1]["mf"] - ph[2]["m0"], "Z9": ph[2]["mf"] - ph[3]["m0"]}
    ms = {s["name"]: s["m_s"] for s in d["stages"]}
    assert drops["P80"] == pytest.approx(ms["P80"], abs=1e-6)
    assert drops["Z23"] == pytest.approx(ms["Z23"] + 540.0, abs=1e-6)
    assert drops["Z9"] == pytest.approx(ms["Z9"], abs=1e-6)
    # each solid stage burns its whole propellant in its phase: m_0 - m_f = m_p
    for k, name in enumerate(("P80", "Z23", "Z9")):
        m_p = next(s["m_p"] for s in d["stages"] if s["name"] == name)
        assert ph[k]["m0"] - ph[k]["mf"] == pytest.approx(m_p, rel=1e-9)


def test_coupled_report_files(coupled_const):
    run_dir = coupled_const.run_dir
    assert (run_dir / "design.csv").is_file()
    text = (run_dir / "report.md").read_text()
    assert "## Designed vehicle (coupled)" in text and "GLOM" in text
    import json

    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["kind"] == "design" and math.isfinite(summary["glom"])
    assert len(summary["design"]["stages"]) == 3 and all(len(s["knots"]) == 2 for s in summary["design"]["stages"])
    assert np.isfinite(summary["resimulation_error"]["position_error"])


def test_small_decoupled_loop(tmp_path):
    """The decoupled loop of Fig 5.1 on Delta III's serial equivalent (Sec 5.1.2), coarse mesh,
    started near the root (reference dV 11,200 m/s; the thesis's optimum is the Lagrange staging
    at 11,172.7 m/s, Table 5.2) with a 25 kg payload tolerance: the loop ends on a vehicle whose
    maximum payload is the desired 4164 kg, every inner optimization optimal, and the staging of
    the final dV is the vehicle flown (Eq 3.39 independently: lvmdo.staging.optimal_staging).
    Measured (this tree, 2026-12-18): 3 loop iterations, payload 4163.90 kg, GLOM 213,647 kg
    (+0.07 % of the thesis's; the 2 % is the design goal)."""
    from lvmdo.pipeline import run_study
    from lvmdo.staging import optimal_staging
    from lvmdo.study.loader import apply_overrides

    data = read_study_dict(STUDIES / "design_delta3_2slv_decoupled.toml")
    over = [f"phases.{k}.segments=4" for k in range(4)] + ["design.reference_delta_v=11200",
                                                           "design.decoupled.payload_tolerance=25"]
    study = validate_study(apply_overrides(data, over))
    res = run_study(study, tmp_path).result
    d = res.summary["design"]
    assert res.status == "optimal"
    assert abs(d["payload_max"] - 4164.0) <= 25.0
    assert 2 <= len(d["loop"]) <= 6 and all(e["status"] == "optimal" for e in d["loop"])
    # Table 5.1's 4SLV technology: Isp 287.2 / 289.8 / 301.7 / 467.2 s, eps 0.096 / 0.080 / 0.179 / 0.129
    isp = [s["isp"] for s in d["stages"]]
    assert isp == pytest.approx([287.2, 289.8, 301.7, 467.2], abs=0.06)
    stag = optimal_staging(isp, [s["structural_ratio"] for s in d["stages"]], 4164.0, d["delta_v"])
    assert [s["m_p"] for s in d["stages"]] == pytest.approx(list(stag.propellant_mass), rel=1e-9)
    # within 2 % of the thesis's 2SLV (Table 5.2: 209,328 kg + 4,164 kg payload)
    assert d["glom"] == pytest.approx(213492.0, rel=0.02)
    assert d["parallel"]["glom"] == pytest.approx(d["glom"], rel=1e-9)
    assert (tmp_path / study.study.name).exists()


def test_design_n2_shows_the_disciplines(tmp_path):
    """``lvmdo n2`` of a coupled design: the design group (per stage design variables and thrust
    shape, propellant, sizing, GLOM) feeds the trajectory, whose end states feed the separation
    and lift-off constraints; of a decoupled design: staging → inner trajectory → balance."""
    from lvmdo.reports.n2 import build_model, write_n2

    study = _validate(_data())
    prob = build_model(study)
    top = [s.name for s in prob.model._subsystems_myproc]  # (after _auto_ivc)
    assert top.index("design") < top.index("traj") < top.index("separation")
    design = [s.name for s in prob.model.design._subsystems_myproc]
    assert design == ["P80", "Z23", "Z9", "propellant", "mass", "glom"]
    conns = prob.model._conn_global_abs_in2out
    assert conns["traj.phases.p80.param_comp.parameters:thrust_knots"] == "design.P80.shape.knots"
    assert conns["traj.phases.z23.time.t_duration"] == "design.Z23.dv.burn_time"
    outer = build_model(_validate(_data(STUDIES / "design_vega_peo_decoupled.toml")))
    assert [s.name for s in outer.model._subsystems_myproc if s.name != "_auto_ivc"] == ["staging", "inner", "balance"]
    path = write_n2(study, tmp_path)
    assert path.is_file() and path.stat().st_size > 10_000


def test_decoupled_payload_out_of_reach_is_one_line_exit_2(tmp_path):
    """A desired payload the decoupled loop cannot reach inside its dV limits: one line naming
    design.payload_mass with the bracket and the largest payload found, exit 2, nothing written."""
    import subprocess
    import sys

    out = tmp_path / "reports"
    over = [f"phases.{k}.segments=3" for k in range(4)] + [
        "design.payload_mass=[6000, \"kg\"]", "design.reference_delta_v=11000",
        "design.decoupled.delta_v_bracket=[10900, 11100]", "design.decoupled.max_iter=3"]
    cmd = [sys.executable, "-m", "lvmdo", "run", str(STUDIES / "design_delta3_2slv_decoupled.toml"), "--quiet",
           "--out", str(out)] + [a for o in over for a in ("--set", o)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "design_delta3_2slv_decoupled.toml:design.payload_mass" in lines[0], lines
    assert "largest payload found" in lines[0] and "[10900.0, 11100.0] m/s" in lines[0], lines
    assert not any(out.rglob("summary.json"))
