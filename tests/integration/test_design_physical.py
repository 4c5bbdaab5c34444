"""Motors, geometry, drag and structure designed with the trajectory (issue 22 item 4):
studies/design_vega_peo_coupled_physical.toml solved from its default guess; the stack's lengths,
each stage's structure and ε recomputed here by hand from the optimum's geometry (the relations of
docs/geometry.md written out, not lvmdo.geometry); the drag of each phase is the build-up of its
own, designed body (its sections and reference area); the model's connections (what the N2 draws); bad geometry is exit 2.
The solve and what reads it are validation tests (46 s: the default suite keeps its time under 20 min);
the model's connections and the bad input run by default."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from cli_helpers import run_lvmdo

STUDY = "studies/design_vega_peo_coupled_physical.toml"


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    out = tmp_path_factory.mktemp("physical")
    p = run_lvmdo("run", STUDY, "--json", "--quiet", "--out", str(out))
    assert p.returncode == 0, p.stderr
    run_dir = json.loads(p.stdout)["run_dir"]
    with open(f"{run_dir}/summary.json") as f:
        summary = json.load(f)
    summary["_run_dir"] = run_dir
    return summary


def _frustum(d1, d2, length):  # lateral area of a conical frustum
    return math.pi * 0.5 * (d1 + d2) * math.hypot(length, 0.5 * (d1 - d2))


@pytest.mark.validation
def test_physical_design_is_optimal_and_its_structure_follows_its_geometry(solved):
    s = solved
    assert s["status"] == "optimal"
    assert [st["status"] for st in s["design"]["strategy_steps"]] == ["optimal", "optimal"]
    stages = s["design"]["stages"]
    vg = s["design"]["vehicle_geometry"]
    d_up = [stages[1]["geometry"]["diameter"], stages[2]["geometry"]["diameter"], 1.9]  # the AVUM on top
    p_up = [stages[1]["geometry"]["protrusion"], stages[2]["geometry"]["protrusion"], 0.0]
    for k, st in enumerate(stages):
        g, m = st["geometry"], st["motor"]
        # the case: 2 r_case, the grain's length (BATES segments); the 80 % bell past the aft dome
        assert g["diameter"] == pytest.approx(2 * m["r_case"], rel=1e-12)
        assert g["case_length"] == pytest.approx(m["segments"] * m["length"], rel=1e-12)
        r_e = math.sqrt(m["eps"] * m["throat_area"] / math.pi)
        assert g["protrusion"] == pytest.approx(0.8 * (r_e - r_e / math.sqrt(m["eps"])) / math.tan(math.radians(15)),
                                                rel=1e-10)
        # interstage R_lo/2 + R_up/2 + p_up + 0.10 m clearance, aluminium 13.3 kg/m^2 (docs/geometry.md)
        lis = 0.25 * g["diameter"] + 0.25 * d_up[k] + p_up[k] + 0.10
        assert g["interstage_length"] == pytest.approx(lis, rel=1e-10)
        assert g["interstage_mass"] == pytest.approx(13.3 * _frustum(g["diameter"], d_up[k], lis), rel=1e-10)
        skirt = 13.3 * math.pi * g["diameter"] * (0.25 * g["diameter"] + g["protrusion"]) if k == 0 else 0.0
        assert g["aft_skirt_mass"] == pytest.approx(skirt, rel=1e-10, abs=1e-9)
        # TVC 237.8 (T/p_c)^0.9375 at the average thrust and the MEOP, wiring 1.058 sqrt(M0) L^0.25 (Akin's MERs)
        thrust = m["impulse_vac"] / m["burn_time"]
        assert g["tvc_mass"] == pytest.approx(237.8 * (thrust / m["meop"]) ** 0.9375, rel=1e-9)
        length = g["protrusion"] + 0.25 * g["diameter"] + g["case_length"] + lis
        assert g["stage_length"] == pytest.approx(length, rel=1e-10)
        inert = sum(m["inert_mass"].values())
        assert g["wiring_mass"] == pytest.approx(1.058 * math.sqrt(st["m_p"] + inert) * length ** 0.25, rel=1e-9)
        # the stage's m_s is the motor and the structure from its geometry; eps an output of the design
        dry = inert + g["interstage_mass"] + g["aft_skirt_mass"] + g["tvc_mass"] + g["wiring_mass"]
        assert st["m_s"] == pytest.approx(dry, rel=1e-9)
        assert st["structural_ratio"] == pytest.approx(dry / (dry + st["m_p"]), rel=1e-9)
        # the limits of the geometry: stage length <= 15 m (the study's), nozzle exit within 0.9 of the diameter
        assert g["stage_length"] <= 15.0 * (1 + 1e-6)
        assert g["exit_diameter"] <= 0.9 * g["diameter"] * (1 + 1e-6)
    # the vehicle: p_1 + R_1/2 + sum of cases and interstages + fairing (7.18 m)
    g0 = stages[0]["geometry"]
    total = (g0["protrusion"] + 0.25 * g0["diameter"] + sum(st["geometry"]["case_length"] + st["geometry"]["interstage_length"]
                                                             for st in stages) + 3.608 + 3.572)
    assert vg["total_length"] == pytest.approx(total, rel=1e-10)
    assert vg["bodies"]["p80"]["length"] == pytest.approx(total, rel=1e-10)
    # the upper composite's body ends at the Z23's aft dome: the P80 stage and its 1/2 interstage are gone
    upper = total - (g0["protrusion"] + 0.25 * g0["diameter"] + g0["case_length"] + g0["interstage_length"]) \
        + 0.25 * stages[1]["geometry"]["diameter"]
    assert vg["bodies"]["z23"]["length"] == pytest.approx(upper, rel=1e-10)
    d = s["design"]
    assert d["glom"] == pytest.approx(sum(x["m_stage"] for x in d["stages"]) + sum(d["fixed_items"].values()), rel=1e-12)


@pytest.mark.validation
def test_each_phase_flies_the_drag_of_its_designed_body(solved):
    """The P80 phase's body is a valid build-up geometry (BodyGeometry checks: positive lengths, the cones
    change the diameter, the nose first) made here from the summary's sections; its reference area is the
    largest diameter's; the drag losses fall where the bodies fly."""
    from lvmdo.aero.buildup import BodyGeometry, Section

    body = solved["design"]["vehicle_geometry"]["bodies"]["p80"]
    secs = tuple(Section(x["name"], x["kind"], x["length"], x["diameter"], "cone" if x["kind"] == "nose" else "ogive")
                 for x in body["sections"])
    geom = BodyGeometry(secs)
    d_max = max(x["diameter"] for x in body["sections"] if x["diameter"])
    assert body["reference_area"] == pytest.approx(math.pi * d_max ** 2 / 4, rel=1e-12)
    losses = {p["name"]: p for p in solved["losses"]}
    # drag losses: the P80 phase flies most of them, the Z23 phase little, the vacuum phases none
    assert losses["p80"]["drag_loss"] > 5 * losses["z23"]["drag_loss"] > 0
    assert losses["z9"]["drag_loss"] == losses["avum1"]["drag_loss"] == 0.0
    # the peak drag's C_D is the build-up's transonic value of this body (0.3 < C_D < 1.2 on a launcher body:
    # docs/aero.md's Vega comparison peaks at 0.77-0.95)
    assert 0.3 < losses["p80"]["cd_at_drag_max"] < 1.2
    assert geom.parameter_names()[-1] == "nozzle_exit_area"


def test_the_model_wires_geometry_into_drag_and_mass():
    # what the N2 diagram draws: motors -> geometry -> trajectory (each aero phase's body) and
    # geometry -> mass (each stage's dry mass) -> GLOM
    from lvmdo.reports.n2 import _design_problem
    from lvmdo.study.load import load_study

    prob = _design_problem(load_study(STUDY))
    pairs = {(src, tgt) for tgt, src in prob.model._conn_global_abs_in2out.items()}
    for phase in ("p80", "z23"):
        assert (f"design.geometry.body.body_{phase}", f"traj.phases.{phase}.param_comp.parameters:body_geometry") in pairs
    for k in range(3):
        assert ("design.geometry.structure.dry_mass", f"design.mass.added_structural_mass_{k}") in pairs
    assert ("design.P80.motor.case_diameter", "design.geometry.stages.diameter_0") in pairs
    # the ODE of a phase with drag reads the body, not a C_D table
    ode = prob.model.traj.phases.p80.rhs_all.ode
    assert ode.options["model"].body is not None and ode.options["model"].cd_table is None
    assert not hasattr(prob.model.traj.phases.z9.rhs_all.ode.options["model"].body, "sections")


@pytest.mark.parametrize("override,field", [
    ('design.geometry.payload_envelope_diameter=[2.7, "m"]', "design.geometry.payload_envelope_diameter"),
    ('design.geometry.top_diameter=[-1.0, "m"]', "design.geometry.top_diameter"),
    ('design.geometry.fairing_diameter=[-2.6, "m"]', "design.geometry.fairing_diameter"),
    ('design.geometry.stage_length_max=[60, "m"]', "design.geometry.stage_length_max"),
    ('design.stages.0.motor.length_bounds=[[0.5, 12.0], "m"]', "design.stages[0].motor.length_bounds"),
    ('design.stages.1.motor.r_case_bounds=[[0.8, 0.95], "m"]', "design.stages[1].motor.r_case_bounds"),
    ('design.geometry.boattail_length=[4.0, "m"]', "design.geometry.boattail_length"),
    ("design.stages.0.motor.other_structural_mass=100.0", "design.stages[0].motor.other_structural_mass"),
])
def test_bad_geometry_exit_2_one_line_nothing_written(tmp_path, override, field):
    out = tmp_path / "reports"
    p = run_lvmdo("run", STUDY, "--set", override, "--out", str(out), "--quiet")
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {STUDY}:{field}:"), p.stderr
    assert not out.exists()


def test_geometry_needs_motors_and_its_table(tmp_path):
    out = tmp_path / "reports"
    p = run_lvmdo("run", "studies/design_vega_peo_coupled_shaped.toml", "--set", 'design.aero="geometry"',
                  "--out", str(out), "--quiet")
    assert p.returncode == 2 and "design.geometry" in p.stderr, p.stderr
    p = run_lvmdo("run", STUDY, "--set", 'design.stages.2.thrust_model="shaped"', "--set", "design.stages.2.motor={}",
                  "--out", str(out), "--quiet")
    assert p.returncode == 2, p.stderr
    assert not out.exists()


@pytest.mark.validation
def test_compare_shows_geometry_and_losses(solved):
    from pathlib import Path

    from lvmdo.pipeline.compare import load_run, table_rows

    rows = {name: values for name, _, values in table_rows([load_run(Path(solved["_run_dir"]))])}
    for k, st in enumerate(solved["design"]["stages"]):
        assert rows[f"stage length,{k + 1}"][0] == pytest.approx(st["geometry"]["stage_length"], rel=1e-12)
        assert rows[f"eps,{k + 1}"][0] == pytest.approx(st["structural_ratio"], rel=1e-12)
    assert rows["drag loss"][0] == pytest.approx(sum(p["drag_loss"] for p in solved["losses"]), rel=1e-12)
    assert rows["vehicle length"][0] == pytest.approx(solved["design"]["vehicle_geometry"]["total_length"], rel=1e-12)
    assert np.isfinite(rows["gravity loss"][0])
