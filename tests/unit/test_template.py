"""A vehicle from a template (lvmdo.vehicle.template, issue 23 item 1): the solid technology against
the thesis's Vega Isp, the reference sizing closing the budget's ΔV by the rocket equation written
out here, the structure MER through the structure model, the generated study valid."""
import math

import pytest

from lvmdo.constants import G0, R_EQUATOR
from lvmdo.study.loader import validate_study
from lvmdo.vehicle.template import (
    StageChoice,
    known_ratio,
    reference_sizing,
    solid_dry_masses,
    solid_technology,
    structural_mer,
    template_study,
)

REQ = {"payload_mass": 500.0, "fairing_mass": 300.0, "perigee_altitude": 700e3, "apogee_altitude": 700e3,
       "inc": math.radians(98.19), "latitude": math.radians(5.201), "q_max": 80e3, "alpha_max": 5.0,
       "axial_accel_max": 60.0}
BASE = {"launch": {"latitude": [5.201, "deg"], "longitude": [-52.775, "deg"]}, "environment": {"atmosphere": "us76"},
        "target": {"a": [R_EQUATOR / 1e3 + 700.0, "km"], "a_tolerance": [2, "km"], "e_max": 1e-3, "inc": [98.19, "deg"]}}
SOLID = StageChoice("solid")
AVUM = StageChoice("liquid", motor="AVUM")


@pytest.mark.parametrize("position, isp", [(0, 280.0), (1, 287.5), (2, 295.9), (5, 295.9)])
def test_solid_isp_is_vegas_by_position(position, isp):
    # thesis Table 4.5: P80 280 s, Zefiro 23 287.5 s, Zefiro 9 295.9 s; the template's eta_F were chosen so
    # that HTPB 1912's CEA c* gives them at the motors' expansion ratios (16 / 25 / 56): 0.01 %
    assert solid_technology("HTPB1912", position).isp == pytest.approx(isp, rel=1e-4)


def _ideal_dv(isp, m_p, m_s, top, drops=None):
    """Σ Isp g0 ln(m0 / mf) of a serial stack (Eq 3.4), the top mass carried to the end."""
    dv, above = 0.0, top
    for k in range(len(isp) - 1, -1, -1):
        m0 = above + m_p[k] + m_s[k]
        dv += isp[k] * G0 * math.log(m0 / (m0 - m_p[k]))
        above = m0
    return dv


@pytest.mark.parametrize("stages", [[SOLID] * 3, [SOLID, SOLID, AVUM], [StageChoice("solid", case_material="steel_d6ac")] * 4])
def test_reference_sizing_closes_the_budget(stages):
    ref = reference_sizing(REQ, stages, 8500.0)
    isp = [t.isp for _, t in ref["solids"]]
    top = REQ["payload_mass"] + REQ["fairing_mass"]
    if ref["liquid"] is not None:
        top += ref["liquid"].propellant_mass + ref["liquid"].stage_structural_mass
    # the solids give the budget's ΔV less the liquid stage's own (Eq 3.4 per stage, written out above)
    assert _ideal_dv(isp, ref["m_p"], ref["m_s"], top) == pytest.approx(ref["delta_v_solids"], rel=1e-6)
    # each stage's structure is the structure model's at its propellant (the last fixed-point pass)
    dry = solid_dry_masses(ref["solids"], ref["m_p"], ref["top_diameter"], ref["fairing"])
    assert list(dry) == pytest.approx(ref["m_s"], rel=1e-3)
    # the ideal GLOM (Ch. 3) is the stack's sum
    assert ref["glom_ideal"] == pytest.approx(sum(ref["m_p"]) + sum(ref["m_s"]) + top, rel=1e-12)


def test_steel_cases_are_heavier_than_composite():
    # D6AC steel (realisation 1.4, lvmdo.propulsion.motor_mass) against IM7 carbon-epoxy at the same size
    comp = reference_sizing(REQ, [SOLID] * 3, 8500.0)
    steel = reference_sizing(REQ, [StageChoice("solid", case_material="steel_d6ac")] * 3, 8500.0)
    assert all(s > c for s, c in zip(steel["eps"], comp["eps"]))
    assert steel["glom_ideal"] > 1.2 * comp["glom_ideal"]


def test_mer_passes_through_the_structure_model():
    ref = reference_sizing(REQ, [SOLID] * 3, 8500.0)
    for k in range(3):
        a, b = structural_mer(ref["solids"], k, ref["m_p"], ref["top_diameter"], ref["fairing"])
        for f in (0.7, 1.4):
            m_p = list(ref["m_p"])
            m_p[k] *= f
            assert a * m_p[k] ** b == pytest.approx(
                solid_dry_masses(ref["solids"], m_p, ref["top_diameter"], ref["fairing"])[k], rel=1e-9)
        assert 0.5 < b < 1.0  # structure grows slower than the propellant (domes, nozzle, fixed parts)


def test_a_catalog_motor_stage_keeps_its_ratio():
    # P80: 8533 / (8533 + 87710) kg (thesis Tables 4.5-4.6, components/motors/P80FW.toml)
    ch = StageChoice("solid", motor="P80FW")
    assert known_ratio(ch) == pytest.approx(8533.0 / (8533.0 + 87710.0), rel=1e-12)
    ref = reference_sizing(REQ, [ch, SOLID, SOLID], 8500.0)
    assert ref["eps"][0] == pytest.approx(known_ratio(ch), rel=1e-12)
    assert ref["solids"][0][1].isp == pytest.approx(280.0, rel=1e-12)


@pytest.mark.parametrize("stages, phases", [([SOLID] * 3, ["b1", "b2", "coast", "b3"]),
                                            ([SOLID, SOLID, AVUM], ["b1", "b2", "upper"])])
def test_generated_study_is_a_valid_design(stages, phases):
    data = template_study(BASE, REQ, stages, "t")
    data.pop("_reference")
    study = validate_study(data)
    assert [p.name for p in study.phases] == phases
    assert study.design.approach == "coupled" and len(study.design.stages) == sum(s.kind == "solid" for s in stages)
    assert sum(p.jettison_fairing for p in study.phases) == 1
    # without a fairing there is none to drop
    bare = template_study(BASE, {**REQ, "fairing_mass": 0.0}, stages, "t")
    assert not any(p.get("jettison_fairing") for p in bare["phases"])
    if stages[-1].kind == "liquid":  # flown to the transfer orbit with its budget (Sec 5.1.3 item 7)
        assert study.phases[-1].orbit.apogee_at_target and study.vehicle.budget.stage == "upper"
        assert study.target.e_max is None


def test_no_solution_is_a_value_error():
    with pytest.raises(Exception, match="delta_v"):
        reference_sizing(REQ, [SOLID], 12000.0)


def test_solid_stages_fly_their_sea_level_thrust():
    """Each solid's exit area is its reference motor's: ε × the throat that passes ṁ = m_p / 90 s at
    0.8 MEOP (p_c A_t = ṁ c*), so its thrust at sea level is T_vac − p0 A_e; a catalog motor's is its
    own (P80: components/motors/P80FW.toml). The generated stages once carried none (vacuum thrust at
    lift-off)."""
    from lvmdo.propulsion.motors import load_motor
    from lvmdo.propulsion.propellants import propellant

    data = template_study(BASE, REQ, [SOLID, SOLID, AVUM], "t")
    ref = data.pop("_reference")
    c_star = propellant("HTPB1912").c_star
    for k, (eps, meop) in enumerate(((16.0, 9.5e6), (25.0, 9.5e6))):
        throat = ref["m_p"][k] / 90.0 * c_star / (0.8 * meop)
        assert ref["exit_areas"][k] == pytest.approx(eps * throat, rel=1e-9)
        assert data["vehicle"]["stages"][k]["exit_area"] == [pytest.approx(eps * throat, rel=1e-9), "m**2"]
    study = validate_study(data)
    assert study.vehicle.stages[0].exit_area > 0.1
    known = template_study(BASE, REQ, [StageChoice("solid", motor="P80FW"), SOLID, AVUM], "t")
    assert known["vehicle"]["stages"][0]["exit_area"][0] == pytest.approx(load_motor("P80FW").exit_area, rel=1e-12)


def test_shaped_thrust_designs():
    data = template_study(BASE, REQ, [SOLID, SOLID, AVUM], "t", thrust_model="shaped")
    data.pop("_reference")
    study = validate_study(data)
    first, second = study.design.stages
    # the Vega shaped design's pieces and ratios (studies/design_vega_peo_coupled_shaped.toml, Table 5.6)
    assert (first.thrust_model, first.segments, first.thrust_ratio_max) == ("shaped", 15, 1.5)
    assert (second.thrust_model, second.segments, second.thrust_ratio_max) == ("shaped", 3, 2.2)
    assert first.thrust_max == pytest.approx(first.thrust_bounds[1], rel=1e-12)
    assert study.solve.strategy == "constant_first"
