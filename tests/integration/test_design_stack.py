"""The fixed items of a design study on the designed stages' staging stack (thesis Sec 5.1-5.2):
the fairing leaves with the stage the trajectory drops it with, in the base ΔV (Table 5.9), the
reference vehicle, the decoupled staging and the ideal cross-check; ``[design] fairing``."""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.constants import G0
from lvmdo.errors import StudyError
from lvmdo.study.loader import apply_overrides, validate_study

STUDIES = Path(__file__).resolve().parents[2] / "studies"
CONST = STUDIES / "design_vega_peo_coupled_const.toml"
# Vega (Table 4.5 / public-data.md): P80 87710 / 8533 kg Isp 280 s, Z23 23814 / 2486 kg 287.5 s,
# Z9 10567 / 1433 kg 295.9 s, AVUM loaded 1265 kg, fairing 540 kg
MP, MS, ISP = [87710.0, 23814.0, 10567.0], [8533.0, 2486.0, 1433.0], [280.0, 287.5, 295.9]


def _study(*overrides, path=CONST):
    return validate_study(apply_overrides(copy.deepcopy(read_study_dict(path)), list(overrides)))


def _stages(study):
    from lvmdo.vehicle.design import designed_stages

    return designed_stages(study)


def _rocket(payload, fairing_stage):
    """Eq 3.4 by hand on Vega's stages: stage k burns m_p,k from m_0,k, the fairing (540 kg) rides
    until the end of ``fairing_stage`` (0-based; 3 = carried as payload through stage 3)."""
    dv, m = [], payload + (540.0 if fairing_stage >= 3 else 0.0)
    for k in (2, 1, 0):
        m0 = m + MP[k] + MS[k] + (540.0 if k == fairing_stage else 0.0)
        dv.append(G0 * ISP[k] * np.log(m0 / (m0 - MP[k])))
        m = m0
    return dv[::-1]


def test_vega_stack_places_the_fairing_with_z23():
    from lvmdo.vehicle.design import fixed_items, staging_stack

    study = _study()
    stages = _stages(study)
    stack = staging_stack(study, stages)
    assert stack.drop_mass == (0.0, 540.0, 0.0)
    assert stack.payload_mass == pytest.approx(1265.0 + 1488.0, abs=1e-9)  # AVUM loaded + payload
    assert stack.before_first == 0.0
    assert dict((i, w) for i, w, _ in stack.parts) == {"AVUM": "payload", "fairing": "Z23", "payload": "payload"}
    # the GLOM bookkeeping (Table 5.12) is unchanged: every item once
    assert sum(stack.drop_mass) + stack.payload_mass + stack.before_first == pytest.approx(
        sum(fixed_items(study, stages).values()), abs=1e-9)


def test_base_delta_v_is_table_5_9():
    """Vega's stages with its own 1430 kg (Table 5.8) and the fairing dropped with stage 2: Table 5.9's
    2779.5 / 2401.5 / 3684.4 m/s within 0.2 m/s each (measured 0.03 / 0.04 / 0.04: the printed digit),
    and the hand-written rocket equation to 1e-9 m/s; the design's 1488 kg gives 8829.15 m/s."""
    from lvmdo.vehicle.design import base_delta_v, base_stage_delta_v

    study = _study("design.payload_mass=1430")
    split = base_stage_delta_v(study, _stages(study))
    np.testing.assert_allclose(split, [2779.5, 2401.5, 3684.4], atol=0.2)
    np.testing.assert_allclose(split, _rocket(1265.0 + 1430.0, 1), atol=1e-9)
    study = _study()
    assert base_delta_v(study, _stages(study)) == pytest.approx(sum(_rocket(1265.0 + 1488.0, 1)), abs=1e-9)
    # the fairing carried to stage-3 burnout (the old bookkeeping) would be 8581.4 m/s
    assert sum(_rocket(1265.0 + 1488.0, 3)) == pytest.approx(8581.4, abs=0.05)


def test_reference_design_drops_the_fairing_in_the_staging():
    """The reference vehicle is the staging with the fairing as stage 2's drop (Eq 3.37 with C_k/a_k):
    its propellant masses are lvmdo.staging.optimal_staging's with drop_mass = (0, 540, 0), and its
    GLOM is that staging's GLOM (which holds the fairing once)."""
    from lvmdo.staging import optimal_staging
    from lvmdo.vehicle.design import base_delta_v, glom, reference_design

    study = _study()
    stages = _stages(study)
    ref = reference_design(study, stages)
    eps = [m / (m + p) for m, p in zip(MS, MP)]
    r = optimal_staging(ISP, eps, 2753.0, base_delta_v(study, stages), drop_mass=[0.0, 540.0, 0.0])
    for d, mp in zip(stages, r.propellant_mass):  # t_b fixed 90 s, thrust inside its bounds: no clipping
        assert ref.m_p[d.name] == pytest.approx(mp, rel=1e-12)
    assert glom(study, stages, ref) == pytest.approx(r.glom, rel=1e-12)


def test_decoupled_staging_gets_the_drops(tmp_path):
    from lvmdo.approaches.decoupled_design import build_outer_problem

    study = _study(path=STUDIES / "design_vega_peo_decoupled.toml")
    prob = build_outer_problem(study, _stages(study), tmp_path)
    assert prob.get_val("staging.drop_mass", units="kg").tolist() == [0.0, 540.0, 0.0]
    assert prob.get_val("staging.payload_mass", units="kg")[0] == pytest.approx(2753.0, abs=1e-9)


def test_in_stage_is_the_thesis_bookkeeping():
    """``fairing = "in_stage"``: ε2 = (2486 + 540)/26300 = 0.115057 (Table 5.12, Sec 5.1.3), no fairing
    item, no drop on the stack, and the trajectory study flies the vehicle of the three --set lines
    (stage-2 ratio 0.115057, fairing_mass 0, no jettison): for the same design values the same
    flight-plan masses and drops to 1e-9 kg."""
    from lvmdo.vehicle.design import base_delta_v, fixed_items, reference_design, staging_stack, trajectory_study
    from lvmdo.vehicle.sequence import flight_plan

    study = _study('design.fairing="in_stage"')
    stages = _stages(study)
    assert stages[1].eps == pytest.approx((2486.0 + 540.0) / 26300.0, rel=1e-15)
    assert stages[1].eps == pytest.approx(0.115057, abs=5e-7)
    assert "fairing" not in fixed_items(study, stages)
    assert staging_stack(study, stages).drop_mass == (0.0, 0.0, 0.0)
    # the base ΔV is the same physics either way: the fairing leaves with Z23
    sep = _study()
    assert base_delta_v(study, stages) == pytest.approx(base_delta_v(sep, _stages(sep)), abs=1e-9)
    eps2 = repr((2486.0 + 540.0) / 26300.0)  # the --set lines' 0.115057, unrounded
    old = _study(f"design.stages.1.structural_ratio={eps2}", "vehicle.fairing_mass=0",
                 "phases.1.jettison_fairing=false")
    values = reference_design(study, stages)  # (the --set study's own reference differs: its base
    # vehicle has no fairing at all, base ΔV 8898.2 m/s against 8829.15; it only starts the NLP)
    new, ref = trajectory_study(study, stages, values), trajectory_study(old, _stages(old), values)
    new_plan, old_plan = flight_plan(new.vehicle, new.phases), flight_plan(ref.vehicle, ref.phases)
    assert new.phases[1].jettison_fairing and new.vehicle.fairing_mass == 0.0  # the jettison event stays
    assert new_plan.lift_off_mass == pytest.approx(old_plan.lift_off_mass, abs=1e-9)
    assert [a.drop_mass for a in new_plan.phases] == pytest.approx([b.drop_mass for b in old_plan.phases], abs=1e-9)
    assert new_plan.final_dry_mass == pytest.approx(old_plan.final_dry_mass, abs=1e-9)


@pytest.mark.parametrize("edit, problem", [
    # the fairing moved to the end of the AVUM phase, where no designed stage drops
    (['design.fairing="in_stage"', "phases.1.jettison_fairing=false", "phases.3.jettison_fairing=true"],
     "no designed stage's structure drops"),
    (['design.fairing="in_stage"', "phases.1.jettison_fairing=false"], "that a phase jettisons"),
    (['design.fairing="in_stage"', "design.stages.1.structural_mer.a=0.1"], "structural_mer"),
])
def test_in_stage_bad_input(edit, problem):
    with pytest.raises(StudyError) as err:
        _study(*edit)
    text = err.value.one_line()
    assert text.startswith("design.fairing") and problem in text and "\n" not in text


def test_undesigned_stage_burning_between_designed_ones_is_rejected():
    """Designing P80 and Z9 but not Z23 (which burns between them): the staging of P80 + Z9 cannot
    hold Z23's ΔV, so the study is refused rather than Z23 counted as inert payload."""
    data = copy.deepcopy(read_study_dict(CONST))
    del data["design"]["stages"][1]
    with pytest.raises(StudyError) as err:
        validate_study(data)
    assert err.value.one_line().startswith("design.stages") and "'Z23'" in err.value.one_line()


def test_summary_and_ideal_check_carry_the_stack():
    """design_summary records the bookkeeping and the stack; compare.ideal_check's ideal vehicle drops
    the fairing with stage 2 as the actual one does: its stage masses are optimal_staging with the same
    drop, and the actual ΔV split is the hand-written rocket equation of the design."""
    from lvmdo.approaches.design_result import design_summary
    from lvmdo.pipeline.compare import RunRecord, ideal_check
    from lvmdo.staging import optimal_staging
    from lvmdo.vehicle.design import reference_design

    for bookkeeping in ("separate", "in_stage"):
        study = _study(f'design.fairing="{bookkeeping}"')
        stages = _stages(study)
        d = design_summary(study, stages, reference_design(study, stages))
        assert d["fairing"] == bookkeeping
        z23 = d["stages"][1]
        # Table 5.12's m2 holds the fairing either way
        assert z23["m_stage_table_5_12"] == pytest.approx(z23["m_p"] + z23["m_s"] + (540.0 if bookkeeping ==
                                                                                      "separate" else 0.0))
        assert d["staging_stack"]["drop_mass"] == ([0.0, 540.0, 0.0] if bookkeeping == "separate" else [0.0] * 3)
        chk = ideal_check(RunRecord("x", Path("."), {"design": d}))
        st = d["stages"]
        m0, dv = 2753.0, []
        for k in (2, 1, 0):
            m0 += st[k]["m_p"] + st[k]["m_s"] + d["staging_stack"]["drop_mass"][k]
            dv.append(G0 * st[k]["isp"] * np.log(m0 / (m0 - st[k]["m_p"])))
        np.testing.assert_allclose(chk["delta_v"], dv[::-1], rtol=1e-13)
        ideal = optimal_staging([s["isp"] for s in st], [s["structural_ratio"] for s in st], 2753.0,
                                sum(dv), drop_mass=d["staging_stack"]["drop_mass"])
        np.testing.assert_allclose(chk["stage_mass_ideal"], ideal.stage_mass, rtol=1e-13)
        # the reference vehicle is itself the ideal staging of its ΔV: deviations ~0
        np.testing.assert_allclose(chk["mass_deviation_pct"], 0.0, atol=1e-8)


def test_in_stage_keeps_the_fairing_heat_flux_limit():
    """Taurus (fairing 300 kg with orion50sg, q̇ <= 1135 W/m^2 after the jettison, Eq 4.80): with
    ``in_stage`` the trajectory has no fairing mass but the same heat-flux path constraint in the
    phase after the jettison as with the separate fairing."""
    from lvmdo.reports.n2 import build_model

    def heat_cons(*over):
        prob = build_model(_study(*over, path=STUDIES / "design_taurus_sso_coupled.toml"))
        return sorted(k for k in prob.model.get_constraints(get_sizes=False) if "heat_flux" in k)

    assert heat_cons('design.fairing="in_stage"') == heat_cons() != []
    st = _study('design.fairing="in_stage"', path=STUDIES / "design_taurus_sso_coupled.toml")
    stages = _stages(st)
    base = next(s for s in st.vehicle.stages if s.name == "orion50sg")
    assert stages[1].eps == pytest.approx((base.structural_mass + 300.0) / (base.structural_mass +
                                                                           base.propellant_mass), rel=1e-15)


@pytest.mark.parametrize("bookkeeping, text", [("separate", "a fixed mass dropped with Z23"),
                                               ("in_stage", "structure of the stage it leaves with")])
def test_report_states_the_bookkeeping(bookkeeping, text):
    from lvmdo.approaches.design_result import design_summary
    from lvmdo.reports.design_report import design_section
    from lvmdo.vehicle.design import reference_design

    study = _study(f'design.fairing="{bookkeeping}"')
    stages = _stages(study)
    lines = design_section({"design": design_summary(study, stages, reference_design(study, stages))})
    line = next(x for x in lines if x.startswith("Fairing bookkeeping"))
    assert f"`{bookkeeping}`" in line and text in line and "2753.0 kg" in line


def test_in_stage_without_a_stage_to_hold_it_is_exit_2(tmp_path):
    """``lvmdo run`` with fairing = "in_stage" and no fairing jettison: one line naming design.fairing,
    exit 2, no run directory."""
    import subprocess
    import sys

    out = tmp_path / "reports"
    cmd = [sys.executable, "-m", "lvmdo", "run", str(CONST), "--quiet", "--out", str(out),
           "--set", 'design.fairing="in_stage"', "--set", "phases.1.jettison_fairing=false"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "design_vega_peo_coupled_const.toml:design.fairing:" in lines[0], lines
    assert not out.exists() or not any(out.rglob("*"))
