"""Fast unit tests of the real-mission model pieces in the builder (no NLP solve)."""
import math
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from lvmdo.constants import G0, P0_SEA_LEVEL
from lvmdo.errors import StudyError
from lvmdo.propulsion.motors import load_motor
from lvmdo.study.loader import apply_overrides, read_study_dict, validate_study
from lvmdo.trajectory.path_terms import AlphaSquaredComp, acos_sq
from lvmdo.trajectory.mass_terms import PhaseMassTermsComp
from lvmdo.trajectory.phases import segment_ends
from lvmdo.vehicle.sequence import flight_plan

ROOT = Path(__file__).resolve().parents[1]
LETO = ROOT / "studies" / "vega_leto.toml"
TAURUS = ROOT / "studies" / "taurus_sso.toml"


def _study(path, *overrides):
    return validate_study(apply_overrides(read_study_dict(path), list(overrides)))


def test_motor_fills_stage_fields():
    st = _study(LETO)
    p80, avum = st.vehicle.stages[0], st.vehicle.stages[3]
    # thesis Table 4.5: 87710 kg, 8533 kg, 280 s, 109.9 s, exit diameter 1.98 m
    assert (p80.propellant_mass, p80.structural_mass, p80.isp, p80.burn_time) == (87710.0, 8533.0, 280.0, 109.9)
    assert p80.exit_area == pytest.approx(math.pi * 1.98**2 / 4, rel=1e-12)
    # AVUM: constant 2.45 kN, Isp 314.6 s -> mdot 0.794 kg/s (Table 4.5, to 0.01 %)
    assert avum.thrust == 2450.0 and avum.burn_time is None
    assert avum.thrust / (avum.isp * G0) == pytest.approx(0.794, rel=1e-3)


def test_flight_plan_drops_unburnt_propellant_and_fairing():
    st = _study(LETO)
    plan = flight_plan(st.vehicle, st.phases)
    z23 = load_motor("Zefiro23")
    # drop at Z23 separation = structural 2486 kg + propellant left after the 76 s trimmed burn
    left = z23.propellant_mass - z23.table.total_impulse(76.0) / (z23.isp_vac * G0)
    assert plan.phases[1].drop_mass == pytest.approx(2486.0 + left, rel=1e-12)
    assert plan.phases[2].drop_mass == 540.0  # fairing (Table 4.5) at the end of the coast
    assert plan.phases[2].is_coast and plan.phases[4].is_coast and not plan.phases[0].is_coast
    # AVUM still attached at the end: dry mass 688 kg (no fairing)
    assert plan.final_dry_mass == 688.0


def test_liftoff_when_thrust_equals_weight():
    st = _study(LETO)
    plan = flight_plan(st.vehicle, st.phases)
    p0 = plan.phases[0]
    assert 0.0 < p0.liftoff_delay < 0.5  # inside the 0.5 s ignition rise of the table
    m0 = st.vehicle.payload_mass + st.vehicle.fairing_mass + sum(
        s.propellant_mass + s.structural_mass for s in st.vehicle.stages)
    # at t = 0 of the shifted table: T_vac - p0 A_e = m0 g0 (independent recomputation)
    t_sl = float(p0.table(0.0)) - P0_SEA_LEVEL * st.vehicle.stages[0].exit_area
    assert t_sl == pytest.approx(m0 * G0, rel=1e-9)
    # propellant burnt on the pad is out of the lift-off mass
    pad = m0 - plan.lift_off_mass
    motor = load_motor("P80FW")
    assert pad == pytest.approx(motor.table.total_impulse(p0.liftoff_delay) / (280.0 * G0), rel=1e-9)


def test_segment_ends_at_table_knots():
    st = _study(LETO)
    plan = flight_plan(st.vehicle, st.phases)
    p0 = plan.phases[0]
    ends = segment_ends(p0, 12)
    assert len(ends) == 13 and ends[0] == -1.0 and ends[-1] == 1.0
    t_ends = (ends + 1.0) / 2.0 * p0.duration
    for knot in p0.table.t:
        if 0 < knot < p0.duration:
            assert np.min(np.abs(t_ends - knot)) < 1e-9


def _problem(path, *overrides):
    from lvmdo.trajectory.builder import build_trajectory_problem

    tp = build_trajectory_problem(_study(path, *overrides))
    tp.prob.final_setup()
    return tp


def test_builder_path_constraints_and_payload_variable():
    tp = _problem(TAURUS)
    prob = tp.prob
    cons = prob.model.get_constraints()
    names = " ".join(cons)
    assert "traj.castor120.timeseries.alpha_sq_w" in names
    # Eq 4.80: heat flux bounded through the phase after the fairing jettison (its first node is
    # the jettison state), not duplicated by a boundary constraint on the jettison phase
    assert any("orion50" in k and "heat_flux" in k for k in cons if "orion50sg" not in k)
    assert not any("orion50sg" in k and "heat_flux" in k for k in cons)
    assert "liftoff.c" in cons
    dvs = prob.model.get_design_vars()
    assert "payload.m_payload" in dvs
    lo, hi = dvs["payload.m_payload"]["lower"], dvs["payload.m_payload"]["upper"]
    # Eq 4.89 PLSF 0.01..3 of the 1000 kg estimate (the design variable's ref is the estimate)
    assert (lo, hi) == pytest.approx((10.0, 3000.0))
    assert dvs["payload.m_payload"]["ref"] == 1000.0
    # q alpha <= 60 kPa deg, squared
    key = next(k for k in cons if "castor120" in k and "q_alpha_sq" in k)
    assert cons[key]["upper"] == pytest.approx((60e3 * math.pi / 180) ** 2, rel=1e-12)


def test_budget_and_orbit_groups_present():
    tp = _problem(LETO)
    cons = tp.prob.model.get_constraints()
    assert "budget.margin" in cons and cons["budget.margin"]["lower"] == 0.0
    assert "orbit.r_p" in cons and "orbit.r_a" in cons


def test_intermediate_orbit_constraint():
    tp = _problem(LETO, 'phases.3.orbit={perigee_altitude_min=[150,"km"]}')
    cons = tp.prob.model.get_constraints()
    assert "orbit_z9.r_p" in cons


def test_bad_mission_inputs_name_the_field():
    with pytest.raises(StudyError, match="environment.date"):
        _study(LETO, "environment.date='yesterday'")
    with pytest.raises(StudyError, match=r"phases\[3\].burn"):
        _study(LETO, 'phases.3.burn={Z9=1, AVUM=1}', 'phases.5.duration_bounds=[[1,400],"s"]')
    with pytest.raises(StudyError, match="vehicle.budget.stage"):
        _study(LETO, "vehicle.budget.stage='nope'")
    with pytest.raises(StudyError, match=r"phases\[5\].orbit"):
        _study(LETO, 'phases.5.orbit={apogee_altitude=[700,"km"]}')


def test_acos_sq_series_matches_exact():
    c = np.array([1.0 - 1e-5, 1.0 - 9e-5, 1.0 - 2e-4, 0.5, -0.3])
    f, d = acos_sq(c)
    assert f == pytest.approx(np.arccos(c) ** 2, rel=1e-10)
    assert d == pytest.approx(-2 * np.arccos(c) / np.sqrt(1 - c**2), rel=1e-8)
    assert acos_sq(np.array([1.0]))[1][0] == -2.0  # the analytic limit at alpha = 0


def test_alpha_squared_partials():
    p = om.Problem(reports=None)
    p.model.add_subsystem("c", AlphaSquaredComp(num_nodes=4), promotes=["*"])
    p.setup()
    rng = np.random.default_rng(0)
    u = rng.normal(size=(4, 3))
    v = rng.normal(size=(4, 3)) * 50.0
    v[1] *= 0.05  # below the 10 m/s blend speed
    p.set_val("u", u)
    p.set_val("v_rel", v)
    p.set_val("q", rng.uniform(1e3, 5e4, 4))
    p.run_model()
    # alpha^2 at node 0 against the plain angle
    c0 = u[0] @ v[0] / np.linalg.norm(u[0]) / np.linalg.norm(v[0])
    w0 = (v[0] @ v[0]) / (v[0] @ v[0] + 100.0)
    assert p.get_val("alpha_sq_w")[0] == pytest.approx(np.arccos(c0) ** 2 * w0, rel=1e-9)
    data = p.check_partials(method="fd", form="central", step=1e-6, out_stream=None)
    assert_check_partials(data, atol=1e-3, rtol=1e-4)


def test_phase_mass_terms_partials():
    p = om.Problem(reports=None)
    p.model.add_subsystem("c", PhaseMassTermsComp(upper=["a", "b"], lower=[("x", 280.0), ("y", 290.0)]),
                          promotes=["*"])
    p.setup(force_alloc_complex=True)
    for n, (m0, mf) in {"a": (3300, 2900), "b": (2800, 2700), "x": (1.4e5, 5e4), "y": (4e4, 1.8e4)}.items():
        p.set_val(f"m0_{n}", m0)
        p.set_val(f"mf_{n}", mf)
    p.run_model()
    assert p.get_val("m_ascent")[0] == pytest.approx(400 + 100)
    # Eq 4.10 by hand
    assert p.get_val("dv_lower")[0] == pytest.approx(G0 * (280 * math.log(2.8) + 290 * math.log(4e4 / 1.8e4)))
    assert_check_partials(p.check_partials(method="cs", out_stream=None), atol=1e-8, rtol=1e-8)


def test_path_constraints_skip_duplicated_segment_boundaries():
    """Radau: a segment's end node and the next segment's first node carry the same state and,
    by control continuity, the same control; a path constraint at both is linearly dependent on
    the continuity rows (LICQ fails). Only the end nodes of segments 0..K-2 are dropped."""
    import dymos as dm

    from lvmdo.trajectory.phases import unique_path_nodes

    idx = unique_path_nodes(dm.Radau(num_segments=3, order=3, compressed=True))
    # nodes 0-3 | 4-7 | 8-11: segment ends 3 and 7 duplicate nodes 4 and 8; 11 is the phase end
    assert idx.tolist() == [0, 1, 2, 4, 5, 6, 8, 9, 10, 11]
    tp = _problem(TAURUS)
    cons = tp.prob.model.get_constraints()
    key = next(k for k in cons if "castor120" in k and "u_norm" in k)
    nn = tp.phase("castor120").options["transcription"].grid_data.num_nodes
    nseg = tp.phase("castor120").options["transcription"].grid_data.num_segments
    assert cons[key]["size"] == nn - (nseg - 1)
