"""Fast unit tests of the real-mission model pieces in the builder (no NLP solve)."""
import math
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.catalog import read_study_dict
from lvmdo.constants import G0, P0_SEA_LEVEL
from lvmdo.errors import StudyError
from lvmdo.mass.phase_terms import PhaseMassTermsComp
from lvmdo.ode.path_terms import AlphaPolygonComp
from lvmdo.propulsion.motors import load_motor
from lvmdo.study.loader import apply_overrides, validate_study
from lvmdo.trajectory.phases import segment_ends
from lvmdo.vehicle.sequence import flight_plan

ROOT = Path(__file__).resolve().parents[2]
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
    assert "traj.castor120.timeseries.alpha_proj" in names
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
    # q alpha <= 60 kPa deg (Eq 4.82) and alpha <= 5 deg (Eq 4.81) as inscribed octagons
    c8 = math.cos(math.pi / 8)
    key = next(k for k in cons if "castor120" in k and "q_alpha_proj" in k)
    assert cons[key]["upper"] == pytest.approx(60e3 * math.pi / 180 * c8, rel=1e-12)
    assert cons[key]["lower"] == pytest.approx(-60e3 * math.pi / 180 * c8, rel=1e-12)
    key = next(k for k in cons if "castor120" in k and ".alpha_proj" in k)
    assert cons[key]["upper"] == pytest.approx(math.sin(math.radians(5.0)) * c8, rel=1e-12)
    # four projections at each unique node (lvmdo.trajectory.phases.unique_path_nodes)
    assert cons[key]["size"] % 4 == 0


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


def test_alpha_polygon_values_and_partials():
    """AlphaPolygonComp against hand-built geometry: r = R x̂, v = V ŷ (orbit normal ẑ) and v_rel ∥ ŷ
    give the pitch axis e1 = x̂ and the yaw axis e2 = ẑ, so u = (sin a, cos a, 0) has projections
    sin a cos φ_k and u = (0, cos b, sin b) has sin b sin φ_k (φ_k = 0, 45, 90, 135 deg), times
    the fade w = V²/(V² + 10²) for alpha_proj and q for q_alpha_proj; then exact partials at random
    ascent-like states (complex step), including one below the 10 m/s blend speed."""
    nn = 4
    p = om.Problem(reports=None)
    p.model.add_subsystem("c", AlphaPolygonComp(num_nodes=nn), promotes=["*"])
    p.setup(force_alloc_complex=True)
    a, b, vrel = math.radians(3.0), math.radians(7.0), 300.0
    r = np.tile([6.5e6, 0.0, 0.0], (nn, 1))
    v = np.tile([0.0, 7.0e3, 0.0], (nn, 1))
    vr = np.tile([0.0, vrel, 0.0], (nn, 1))
    u = np.array([[math.sin(a), math.cos(a), 0.0], [0.0, math.cos(b), math.sin(b)],
                  [-math.sin(a), math.cos(a), 0.0], [0.0, 1.0, 0.0]])
    q = np.array([2.0e4, 3.0e4, 4.0e4, 5.0e4])
    for name, val in dict(r=r, v=v, v_rel=vr, u=u, q=q).items():
        p.set_val(name, val)
    p.run_model()
    phi = np.radians([0.0, 45.0, 90.0, 135.0])
    w = vrel**2 / (vrel**2 + 100.0)
    expect = np.array([math.sin(a) * np.cos(phi), math.sin(b) * np.sin(phi), -math.sin(a) * np.cos(phi),
                       np.zeros(4)])
    assert p.get_val("alpha_proj") == pytest.approx(w * expect, abs=1e-12)
    assert p.get_val("q_alpha_proj", units="Pa") == pytest.approx(q[:, None] * expect, abs=1e-7)
    rng = np.random.default_rng(1)
    r = np.tile([6.4e6, 1e5, 2e5], (nn, 1)) + rng.normal(size=(nn, 3)) * 1e4
    v = np.tile([100.0, 400.0, 50.0], (nn, 1)) + rng.normal(size=(nn, 3)) * 50
    vr = v - np.array([0.0, 465.0, 0.0]) + rng.normal(size=(nn, 3)) * 20
    vr[:, 0] += 300.0
    vr[1] *= 0.01  # below the blend speed
    u = vr / np.linalg.norm(vr, axis=1)[:, None] + rng.normal(size=(nn, 3)) * 0.05
    for name, val in dict(r=r, v=v, v_rel=vr, u=u).items():
        p.set_val(name, val)
    p.run_model()
    assert_partials(p, method="cs", atol=1e-8, rtol=1e-8)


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
    assert_partials(p, method="cs", atol=1e-8, rtol=1e-8)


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
