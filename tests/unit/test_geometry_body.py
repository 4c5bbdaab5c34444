"""The stack's drag bodies and structure (lvmdo.geometry.body): the bodies' layout and lengths
against the stack relations of lvmdo.geometry.shapes, and every component's partials."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.geometry import shapes as gs
from lvmdo.geometry import structure as st
from lvmdo.geometry.body import NozzleProtrusionComp, StackBodyComp, StackLayout, StageStructureComp

#: a Vega-like stack, bottom first: P80 3.0 m, Zefiro 23 and 9 at 1.9 m under the 1.9 m AVUM
REF = {"diameter": np.array([3.0, 1.9, 1.9]), "case_length": np.array([8.2, 5.5, 2.9]),
       "protrusion": np.array([1.3, 1.5, 1.3]), "interstage_length": np.array([2.5, 2.2, 1.0]),
       "fairing_diameter": 2.6, "fairing_cylinder_length": 3.608, "fairing_nose_length": 3.572}
LAYOUT = StackLayout(3, top_diameter=1.9, boattail_length=0.8)


def test_full_body_is_the_stack():
    """The full vehicle's body from the nose down: fairing cone, fairing cylinder less the boattail,
    the boattail to 1.9 m, one 1.9 m cylinder (Z9 and Z23 with their interstages), the 1/2
    interstage as a flare to 3.0 m, the P80 cylinder with its aft dome and skirt; its length is
    shapes.stack_length (p_1 + R_1/2 + Σ L_cyl + Σ L_is + fairing, docs/geometry.md)."""
    body, _, _ = LAYOUT.body(0, REF)
    kinds = [(s.name, s.kind) for s in body.sections]
    assert kinds == [("fairing", "nose"), ("fairing_cyl", "cylinder"), ("boattail", "transition"),
                     ("stage_2", "cylinder"), ("interstage_0", "transition"), ("stage_0", "cylinder")]
    lengths = {s.name: s.length for s in body.sections}
    assert lengths["fairing_cyl"] == pytest.approx(3.608 - 0.8, rel=1e-14)
    assert lengths["stage_2"] == pytest.approx(1.0 + 2.9 + 2.2 + 5.5, rel=1e-14)
    assert lengths["stage_0"] == pytest.approx(8.2 + 0.25 * 3.0 + 1.3, rel=1e-14)
    expected = gs.stack_length(1.3, 3.0, REF["case_length"], REF["interstage_length"], 3.608 + 3.572)[0]
    assert sum(lengths.values()) == pytest.approx(float(expected), rel=1e-14)
    assert body.sections[4].diameter == 3.0 and body.sections[2].diameter == 1.9


def test_upper_body_and_a_step():
    """Without the first stage the body ends at the Zefiro 23's aft dome (its nozzle sticks out);
    a narrower Zefiro 9 (1.6 m) makes its own cylinder between two cones."""
    body, _, _ = LAYOUT.body(1, REF)
    assert [s.kind for s in body.sections] == ["nose", "cylinder", "transition", "cylinder"]
    assert body.sections[-1].length == pytest.approx(1.0 + 2.9 + 2.2 + 5.5 + 0.25 * 1.9, rel=1e-14)
    step = dict(REF, diameter=np.array([3.0, 1.9, 1.6]))
    body, _, _ = LAYOUT.body(1, step)
    assert [(s.name, s.kind) for s in body.sections][2:] == [
        ("boattail", "transition"), ("interstage_2", "transition"), ("stage_2", "cylinder"),
        ("interstage_1", "transition"), ("stage_1", "cylinder")]


def _run(comp, values):
    p = om.Problem(reports=None)
    p.model.add_subsystem("c", comp, promotes=["*"])
    p.setup(force_alloc_complex=True)
    for k, v in values.items():
        p.set_val(k, v)
    p.run_model()
    return p


def test_stack_body_comp_values_and_partials():
    p = _run(StackBodyComp(layout=LAYOUT, bodies={"p80": 0, "z23": 1}, reference=REF),
             {"diameter": [2.8, 1.9, 1.9], "case_length": [9.0, 5.0, 3.0]})
    x = dict(REF, diameter=np.array([2.8, 1.9, 1.9]), case_length=np.array([9.0, 5.0, 3.0]))
    body, _, _ = LAYOUT.body(0, REF, values=LAYOUT.vector(x))
    np.testing.assert_allclose(p.get_val("body_p80"), body.values()[:-1], rtol=1e-14)
    assert p.get_val("total_length")[0] == pytest.approx(sum(s.length for s in body.sections), rel=1e-14)
    # stage length = nozzle exit to the top of its interstage, p + d/4 + L_cyl + L_is
    np.testing.assert_allclose(p.get_val("stage_length"), x["protrusion"] + 0.25 * x["diameter"] + x["case_length"]
                               + x["interstage_length"], rtol=1e-14)
    assert_partials(p, method="cs", atol=1e-12, rtol=1e-12)


def test_nozzle_protrusion_comp():
    """p = 0.8 (R_e − R_e/√ε)/tan 15° with R_e from the exit area (the P80: 1.87 m exit, ε 16)."""
    a_e = np.pi * 1.87 ** 2 / 4
    p = _run(NozzleProtrusionComp(vec_size=2), {"exit_area": [a_e, 1.0], "eps": [16.0, 30.0], "diameter": [3.0, 1.9]})
    r_e = 1.87 / 2
    assert p.get_val("protrusion")[0] == pytest.approx(0.8 * (r_e - r_e / 4.0) / np.tan(np.radians(15.0)), rel=1e-12)
    assert p.get_val("exit_fraction")[0] == pytest.approx(1.87 / 3.0, rel=1e-12)
    assert_partials(p, method="cs", atol=1e-12, rtol=1e-12)


def test_stage_structure_comp():
    """The structure beyond the motor, by hand from the relations of lvmdo.geometry.structure:
    skirts = interstage (+ aft skirt on stage 1), TVC at T_avg and MEOP, wiring on m_p + inert and
    the stage length; ε = dry / (dry + m_p)."""
    vals = {"inert_mass": [7400.0, 1900.0], "propellant_mass": [88000.0, 24000.0], "interstage_mass": [300.0, 120.0],
            "aft_skirt_mass": 90.0, "thrust": [2.2e6, 9.0e5], "chamber_pressure": [9.5e6, 8.0e6],
            "stage_length": [12.5, 8.4]}
    p = _run(StageStructureComp(vec_size=2), vals)
    tvc = 237.8 * (np.array(vals["thrust"]) / np.array(vals["chamber_pressure"])) ** 0.9375
    wiring = 1.058 * np.sqrt(np.add(vals["propellant_mass"], vals["inert_mass"])) * np.array(vals["stage_length"]) ** 0.25
    dry = np.array(vals["inert_mass"]) + np.array([390.0, 120.0]) + tvc + wiring
    np.testing.assert_allclose(p.get_val("tvc_mass"), tvc, rtol=1e-12)
    np.testing.assert_allclose(p.get_val("wiring_mass"), wiring, rtol=1e-12)
    np.testing.assert_allclose(p.get_val("dry_mass"), dry, rtol=1e-12)
    np.testing.assert_allclose(p.get_val("eps"), dry / (dry + vals["propellant_mass"]), rtol=1e-12)
    assert tvc[0] == pytest.approx(float(st.tvc_mass(2.2e6, 9.5e6)[0]), rel=1e-14)
    assert_partials(p, method="cs", atol=1e-9, rtol=1e-10)
