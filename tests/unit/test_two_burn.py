"""Two-burn injection through a transfer orbit (thesis Sec 4.3.5-4.3.6: Vega PEO / SSO) without
NLP solves: study checks, terminal constraints (Eqs 4.99-4.102), the circularisation reserve
(Eqs A.14-A.15), the step-1 study of ``transfer_first`` and the guess. The full solves are behind
``-m validation`` in tests/validation/test_two_burn_validation.py."""
import math
from pathlib import Path

import numpy as np
import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.constants import G0, MU_EARTH, R_EQUATOR
from lvmdo.errors import StudyError
from lvmdo.study.checks import check_study
from lvmdo.study.loader import apply_overrides, validate_study

ROOT = Path(__file__).resolve().parents[2]


def _study(name, *overrides):
    return validate_study(apply_overrides(read_study_dict(ROOT / "studies" / f"{name}.toml"), list(overrides)))


def test_peo_terminal_constraints_are_eqs_4_101_4_102():
    """Target: |a - (R_e + 700 km)| <= 2 km (Eq 4.101), e <= 1e-4 (Eq 4.102), i = 90 deg."""
    from lvmdo.trajectory.targets import terminal_constraints

    cons = {c["name"]: c for c in terminal_constraints(_study("vega_peo").target)}
    a = R_EQUATOR + 700e3
    assert cons["a"]["lower"] == pytest.approx(a - 2e3, abs=1e-6)
    assert cons["a"]["upper"] == pytest.approx(a + 2e3, abs=1e-6)
    # e <= 1e-4 as the inscribed octagon |e_proj| <= 1e-4 cos(pi/8) (lvmdo.orbits.components.
    # EccentricityPolygonComp), which implies e <= 1e-4
    b = 1e-4 * math.cos(math.pi / 8)
    assert (cons["e_proj"]["lower"], cons["e_proj"]["upper"]) == pytest.approx((-b, b), rel=1e-12)
    assert cons["inc"]["equals"] == pytest.approx(math.pi / 2, abs=1e-12)


def test_transfer_orbit_constraints_eqs_4_99_4_100():
    """avum1 ends on h_a = 700 km (the target's, Eq 4.99), h_p >= 150 km (Eq 4.100); SSO: 750 km."""
    from lvmdo.trajectory.targets import phase_orbit_constraints

    for name, h in (("vega_peo", 700e3), ("vega_sso", 750e3)):
        st = _study(name)
        spec = next(ph for ph in st.phases if ph.orbit is not None)
        assert spec.name == "avum1"
        cons = {c["name"]: c for c in phase_orbit_constraints(spec.orbit, st.target)}
        assert cons["r_a"]["equals"] == pytest.approx(R_EQUATOR + h, abs=1e-6)
        assert cons["r_p"]["lower"] == pytest.approx(R_EQUATOR + 150e3, abs=1e-6)


def test_circularisation_fraction_eq_a14_a15():
    """k = 1 - exp(-dV_CB / (Isp g0)) with dV_CB of Eq A.14 for the 150 x 700 km transfer orbit.

    Hand calculation (mu = 3.986004418e14, R_e = 6378.137 km): r_a = 7078.137 km,
    a_TO = 6803.137 km, v_circ = 7504.29 m/s, v_a = 7351.05 m/s, dV = 153.24 m/s; Isp 314.6 s (AVUM,
    Table 4.5). Thesis Table 4.13 (TO 179 x 700 km, burn from 2411.6 kg = payload 1488 + dry 688 +
    the 235.6 kg left): impulsive 110.5 kg against the optimised finite burn's 116.66 kg (-5.2 %).
    """
    from lvmdo.trajectory.builder import circularisation_fraction
    from lvmdo.trajectory.strategy import transfer_study

    first, j = transfer_study(_study("vega_peo"))
    k = circularisation_fraction(first)
    r_a, r_p = R_EQUATOR + 700e3, R_EQUATOR + 150e3
    dv = math.sqrt(MU_EARTH / r_a) - math.sqrt(MU_EARTH * (2 / r_a - 2 / (r_a + r_p)))
    assert dv == pytest.approx(153.24, abs=0.01)
    assert k == pytest.approx(1 - math.exp(-dv / (314.6 * G0)), rel=1e-12)
    # lvmdo's k for Table 4.12's transfer orbit (179.04 x 700 km) against the same hand calculation,
    # applied to the thesis's mass at the circularisation, 1488 + 688 + (577 - 341.3554) kg (Table
    # 4.13): impulsive, so below the optimised finite burn's 116.6616 kg (its gravity and steering
    # losses). Measured 110.54 kg (-5.2 %); the lower bound -6 % only guards the order of magnitude.
    first_t, _ = transfer_study(_study("vega_peo", 'phases.5.orbit.perigee_altitude_min=[179.04, "km"]'))
    dv_t = math.sqrt(MU_EARTH / r_a) - math.sqrt(MU_EARTH * (2 / r_a - 2 / (r_a + R_EQUATOR + 179.04e3)))
    k_t = circularisation_fraction(first_t)
    assert k_t == pytest.approx(1 - math.exp(-dv_t / (314.6 * G0)), rel=1e-12)
    m_cb = k_t * (1488.0 + 688.0 + 577.0 - 341.3554)
    assert 0.94 * 116.6616 < m_cb < 116.6616


def test_transfer_first_step_one_study():
    """Step 1 (Sec 4.3.5) flies the first six phases; its last phase carries the transfer orbit."""
    from lvmdo.trajectory.strategy import transfer_study

    st = _study("vega_peo")
    first, j = transfer_study(st)
    assert j == 5 and [p.name for p in first.phases] == ["p80", "z23", "coast1", "z9", "coast2", "avum1"]
    assert first.phases[-1].orbit is not None and len(st.phases) == 8


def test_transfer_first_needs_an_orbit_phase():
    data = read_study_dict(ROOT / "studies" / "vega_leto.toml")
    data["solve"] = {"strategy": "transfer_first"}
    with pytest.raises(StudyError, match="transfer orbit"):
        check_study(validate_study(data))


def test_target_e_max_needs_a():
    data = read_study_dict(ROOT / "studies" / "vega_leto.toml")
    data["target"]["e_max"] = 1e-4
    with pytest.raises(StudyError) as err:
        check_study(validate_study(data))
    assert err.value.field == "target.e_max"


def test_restartable_stage_free_burns_checked_by_lower_bounds():
    """Two AVUM burns of up to 667 s each (1059 kg at 0.794 kg/s) pass the check: the budget
    (Eq 4.91) bounds the propellant in the NLP; fixed durations that overfill are still rejected."""
    check_study(_study("vega_peo"))
    data = read_study_dict(ROOT / "studies" / "vega_peo.toml")
    for k in (5, 7):  # 2 x 400 s x 0.794 kg/s = 635 kg > 577 kg loaded
        data["phases"][k].pop("duration_bounds")
        data["phases"][k]["duration"] = [400, "s"]
    with pytest.raises(StudyError, match="would burn"):
        check_study(validate_study(data))


def test_peo_guess_reaches_the_transfer_orbit():
    """The guided-ascent guess of step 1 ends on a transfer orbit near 150 x 700 km (its aim,
    Eqs 4.99-4.100) in a near-polar plane (the NLP fixes the rest), and α / qα of the first two
    phases 10 % inside their limits (Eqs 4.81-4.82) at every recorded node, by construction of
    lvmdo.trajectory.guidance.limit_alpha (see tests/integration/test_missions.py::
    test_leto_guess_respects_alpha_limits). Measured: max α 0.9 α_max (4.5 deg), max qα 0.410 of
    60 kPa deg."""
    from guess_limits import alpha_maxima

    from lvmdo.orbits.elements import rv_to_elements
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import guided_ascent
    from lvmdo.trajectory.strategy import transfer_study

    first, _ = transfer_study(_study("vega_peo"))
    tp = build_trajectory_problem(first)
    hist = guided_ascent(first, tp)
    assert len(hist) == 6
    el = rv_to_elements(hist[-1].r[-1], hist[-1].v[-1])
    h_p, h_a = (el.a * (1 - el.e) - R_EQUATOR) / 1e3, (el.a * (1 + el.e) - R_EQUATOR) / 1e3
    assert h_p >= 140.0 and abs(h_a - 700.0) < 30.0
    assert abs(math.degrees(el.inc) - 90.0) < 5.0
    assert np.all(np.diff(hist[-1].m) <= 0)
    a_frac, qa_frac = alpha_maxima(first, hist)
    assert a_frac == pytest.approx(0.9, rel=2e-13)  # measured 0.9 (1 + 1.9e-15), acos roundoff
    assert qa_frac <= 0.9 * (1 + 1e-9)


def test_stage_impacts_reports_a_separation_below_the_surface():
    """An unconverged solution may separate a stage below the ground: the impact table says so
    (impact False, the reason) instead of the run crashing after the solve."""
    from types import SimpleNamespace

    from lvmdo.post.stage_impacts import stage_impacts
    from lvmdo.vehicle.sequence import flight_plan

    st = _study("vega_leto")
    tp = SimpleNamespace(plan=flight_plan(st.vehicle, st.phases))
    r_in = np.array([R_EQUATOR - 5e3, 0.0, 0.0])  # 5 km below the equator
    phases = [{"r": np.array([r_in]), "v": np.array([[0.0, 500.0, 0.0]]), "time": np.array([100.0])}
              for _ in st.phases]
    out = stage_impacts(st, tp, SimpleNamespace(phases=phases))
    assert [p["stage"] for p in out] == ["P80", "Z23", "Z9"]
    assert all(p["impact"] is False and "surface" in p["message"] for p in out)


def test_transfer_step_reserve_matches_table_4_13():
    """Step 1 keeps, besides the circularisation k m_f, the unusable 28.85 kg and the deorbit from
    the 700 km circle 55.2907 kg of Table 4.13 (both payload-independent, Eqs 4.12-4.14), plus the
    corrections 0.5 % of the lower stages' ideal ΔV from m0 = m_pl + 688 + 577 kg (Eq 4.11)."""
    from lvmdo.mass.budget import corrections_propellant, lower_stage_dv
    from lvmdo.trajectory.builder import transfer_reserve
    from lvmdo.trajectory.strategy import transfer_study
    from lvmdo.vehicle.sequence import flight_plan

    first, _ = transfer_study(_study("vega_peo"))
    plan = flight_plan(first.vehicle, first.phases)
    bounds = plan.mass_bounds()
    lower = [(ph.isp, m0 / m1) for ph, (m0, m1) in zip(plan.phases[:5], bounds[:5]) if not ph.is_coast]
    dv = lower_stage_dv([i for i, _ in lower], [r for _, r in lower])
    assert 8500 < dv < 9500  # Eq 4.10, P80 + Z23 + Z9 with the 1000 kg payload estimate (LETO, 2086 kg: 8455 m/s)
    m_corr = corrections_propellant(1000.0 + 688.0 + 577.0, dv, 314.6)
    # measured +6.5e-5 kg (lvmdo's deorbit 55.290765 kg vs the printed 55.2907); allowed 10x
    assert transfer_reserve(first, plan) == pytest.approx(28.85 + 55.2907 + m_corr, abs=7e-4)


def test_transfer_step_problem_has_the_reserve_not_the_budget():
    from lvmdo.trajectory.builder import build_trajectory_problem, circularisation_fraction, transfer_reserve
    from lvmdo.trajectory.strategy import transfer_study

    first, _ = transfer_study(_study("vega_peo"))
    tp = build_trajectory_problem(first)
    tp.prob.final_setup()
    cons = tp.prob.model.get_constraints()
    assert "remaining.m" in cons and "budget.margin" not in cons
    assert "orbit.r_a" in cons and "orbit.r_p" in cons and "orbit.inc" in cons and "orbit.a" not in cons
    m_dry = float(tp.prob.get_val("remaining.m_dry")[0])
    assert m_dry == pytest.approx(tp.plan.final_dry_mass + transfer_reserve(first, tp.plan), rel=1e-12)
    assert float(tp.prob.get_val("remaining.k")[0]) == pytest.approx(circularisation_fraction(first), rel=1e-12)


def test_transfer_injection_by_perigee_constrains_step_one_only():
    """``[solve] transfer_injection = "by_perigee"`` (doe_vega_perfmap's 300 km cases): step 1 ends
    at or before the transfer orbit's perigee, sin γ_i = r·v / (|r| |v|) <= 0 on its last node; the
    whole mission has no such constraint."""
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.strategy import transfer_study

    st = _study("vega_peo", 'target.a=[6678.137, "km"]', 'solve.transfer_injection="by_perigee"')
    check_study(st)
    first, _ = transfer_study(st)
    tp = build_trajectory_problem(first)
    tp.prob.final_setup()
    meta = tp.prob.model.get_constraints()["transfer_end.sin_fpa"]
    assert meta["upper"] == pytest.approx(0.0) and (meta["lower"] is None or meta["lower"] < -1e20)
    whole = build_trajectory_problem(st)
    whole.prob.final_setup()
    assert "transfer_end.sin_fpa" not in whole.prob.model.get_constraints()


def test_flight_path_sine_comp_matches_the_orbit_flight_path_angle():
    """sin γ_i at points of the 150 x 300 km ellipse at true anomalies ν against
    tan γ = e sin ν / (1 + e cos ν) (Vallado Eq 2-96): descending before perigee (ν = 350 deg),
    climbing at ν = 84 deg (where the unconverged 300 km step 1 ended), descending at 200 deg;
    the analytic partials by check_partials (3 nodes: vectorized, sparse)."""
    import openmdao.api as om

    from lvmdo.orbits.components import FlightPathSineComp

    r_p, r_a = R_EQUATOR + 150e3, R_EQUATOR + 300e3
    a, e = 0.5 * (r_p + r_a), (r_a - r_p) / (r_a + r_p)
    nu = np.radians([350.0, 84.0, 200.0])
    p = a * (1 - e * e)
    r = p / (1 + e * np.cos(nu))
    rv = np.stack([r * np.cos(nu), r * np.sin(nu), 0.0 * nu], axis=1)
    vv = math.sqrt(MU_EARTH / p) * np.stack([-np.sin(nu), e + np.cos(nu), 0.0 * nu], axis=1)
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("c", FlightPathSineComp(num_nodes=3))
    prob.setup(force_alloc_complex=True)
    prob.set_val("c.r", rv, units="m")
    prob.set_val("c.v", vv, units="m/s")
    prob.run_model()
    gamma = np.arctan(e * np.sin(nu) / (1 + e * np.cos(nu)))
    assert prob.get_val("c.sin_fpa") == pytest.approx(np.sin(gamma), rel=1e-9)
    assert list(np.sign(gamma)) == [-1.0, 1.0, -1.0]
    data = prob.check_partials(method="cs", out_stream=None)
    for key, d in data["c"].items():
        assert d["abs error"].forward < 1e-12 + 1e-8 * np.abs(d["J_fwd"]).max(), key


def test_transfer_injection_needs_transfer_first():
    with pytest.raises(StudyError, match="is for strategy transfer_first") as err:
        check_study(_study("vega_peo", 'solve.transfer_injection="by_perigee"', 'solve.strategy="direct"'))
    assert err.value.field == "solve.transfer_injection"


def test_to_perigee_arc_matches_kepler():
    """The two-body arc that heads the coast guess after a by-perigee step 1 ends at the perigee of
    the 150 x 300 km ellipse (r = r_p) after Kepler's time from ν = 350 deg (eccentric anomaly E,
    M = E − e sin E, t = (2π − M) / n)."""
    from lvmdo.trajectory.strategy import _to_perigee

    r_p, r_a = R_EQUATOR + 150e3, R_EQUATOR + 300e3
    a, e = 0.5 * (r_p + r_a), (r_a - r_p) / (r_a + r_p)
    nu = math.radians(350.0)
    p = a * (1 - e * e)
    r = p / (1 + e * math.cos(nu))
    y = np.array([r * math.cos(nu), r * math.sin(nu), 0.0,
                  *(math.sqrt(MU_EARTH / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])), 3000.0])
    ts, ys = _to_perigee(y, 100.0)
    big_e = 2 * math.atan(math.sqrt((1 - e) / (1 + e)) * math.tan(nu / 2))  # in (-π, 0): before perigee
    m_anom = big_e - e * math.sin(big_e)
    t_kepler = -m_anom / math.sqrt(MU_EARTH / a ** 3)
    assert ts[0] == 100.0 and ts[-1] - ts[0] == pytest.approx(t_kepler, rel=1e-6)
    assert np.linalg.norm(ys[-1, :3]) == pytest.approx(r_p, abs=1.0)
    assert np.all(ys[:, 6] == 3000.0)
