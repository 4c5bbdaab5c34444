"""Tests for lvmdo.orbits: element conversions (App. B.2.4 / C.1.4) and OrbitElementsComp."""
import warnings

import numpy as np
import openmdao.api as om
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from partials_check import assert_partials

from lvmdo.constants import DEG, MU_EARTH, R_EQUATOR
from lvmdo.orbits.components import OrbitElementsComp
from lvmdo.orbits.elements import (
    apsides,
    apsis_altitudes,
    circular_velocity,
    elements_to_rv,
    flight_path_angle,
    orbital_period,
    rv_to_elements,
    specific_energy,
    time_since_periapsis,
    vis_viva_speed,
)

warnings.filterwarnings("ignore", category=DeprecationWarning)


def _angle_diff(a, b):
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))))


# ---------------------------------------------------------------- known cases
def test_vallado_example_2_5():
    # Vallado, Fundamentals of Astrodynamics and Applications, Example 2-5 (RV2COE), with
    # mu = 398600.4418 km^3/s^2: p = 11067.790 km, a = 36127.343 km, e = 0.832853,
    # i = 87.870 deg, RAAN = 227.89 deg, argp = 53.38 deg, nu = 92.335 deg.
    r = np.array([6524.834, 6862.875, 6448.296]) * 1e3
    v = np.array([4.901327, 5.533756, -1.976341]) * 1e3
    el = rv_to_elements(r, v, mu=398600.4418e9)
    assert el.p / 1e3 == pytest.approx(11067.79, abs=0.01)
    assert el.a / 1e3 == pytest.approx(36127.343, rel=1e-6)  # printed digits of Vallado
    assert el.e == pytest.approx(0.832853, abs=1e-6)
    assert np.degrees(el.inc) == pytest.approx(87.870, abs=1e-3)
    assert np.degrees(el.raan) == pytest.approx(227.89, abs=0.01)
    assert np.degrees(el.argp) == pytest.approx(53.38, abs=0.01)
    assert np.degrees(el.ta) == pytest.approx(92.335, abs=1e-3)
    # and back (Vallado Example 2-6, COE2RV)
    r2, v2 = elements_to_rv(el.a, el.e, el.inc, el.raan, el.argp, el.ta, mu=398600.4418e9)
    np.testing.assert_allclose(r2, r, rtol=0, atol=1e-6)
    np.testing.assert_allclose(v2, v, rtol=0, atol=1e-9)


def test_delta_iii_target_orbit_guess_eq_4_77_4_78():
    # Thesis Eqs. (4.61)-(4.65) with theta* = 0 give the guesses (4.77)-(4.78), printed to
    # 0.1 km and 0.1 m/s: r = [4397.3, 4243.8, 2379.5] km, v = [-5826.7, 7819.6, -3178.4] m/s.
    r, v = elements_to_rv(24361140.0, 0.7308, 28.5 * DEG, 269.8 * DEG, 130.5 * DEG, 0.0)
    np.testing.assert_allclose(r / 1e3, [4397.3, 4243.8, 2379.5], rtol=0, atol=0.05)
    np.testing.assert_allclose(v, [-5826.7, 7819.6, -3178.4], rtol=0, atol=0.05)
    el = rv_to_elements(r, v)
    assert el.a == pytest.approx(24361140.0, rel=1e-12)
    assert el.e == pytest.approx(0.7308, abs=1e-12)
    assert np.degrees([el.inc, el.raan, el.argp]) == pytest.approx([28.5, 269.8, 130.5], abs=1e-10)
    assert _angle_diff(el.ta, 0.0) < 1e-10
    # perigee altitude / speed quoted in Section 4.2.5: ~180 km (above R_e) and ~10.26 km/s
    hp, ha = apsis_altitudes(el.a, el.e)
    assert hp / 1e3 == pytest.approx(180.0, abs=1.0)
    assert ha / 1e3 == pytest.approx(35786.0, abs=5.0)  # GTO apogee (Table A.2)
    assert vis_viva_speed(apsides(el.a, el.e)[0], el.a) / 1e3 == pytest.approx(10.26, abs=0.01)


def test_scalar_helpers():
    # Eqs. A.10-A.12 and A.9; ISS-like circular orbit and a 12-h Molniya (Table A.2).
    r = R_EQUATOR + 400e3
    assert circular_velocity(r) == pytest.approx(vis_viva_speed(r, r), rel=1e-15)
    assert specific_energy(r, circular_velocity(r)) == pytest.approx(-MU_EARTH / (2 * r), rel=1e-14)
    # Molniya a = 26571 km (Table A.2) is a ~12 h orbit: 2 pi sqrt(a^3/mu) = 43104.5 s
    assert orbital_period(26571e3) == pytest.approx(43104.5, abs=0.1)
    # GEO: one sidereal day 2 pi / omega_e at a = 42164.17 km
    assert orbital_period(42164.17e3) == pytest.approx(2 * np.pi / 7.29211585e-5, rel=1e-6)
    assert flight_path_angle(0.5, 0.0) == 0.0
    a, e = 24361140.0, 0.7308
    tau = orbital_period(a)
    assert time_since_periapsis(a, e, np.pi) == pytest.approx(tau / 2, rel=1e-14)
    assert time_since_periapsis(a, e, 0.0) == 0.0
    # flight-path angle (A.9) agrees with the state vector's
    r_v, v_v = elements_to_rv(a, e, 0.5, 1.0, 2.0, 1.2)
    sin_g = np.dot(r_v, v_v) / np.linalg.norm(r_v) / np.linalg.norm(v_v)
    assert np.sin(flight_path_angle(e, 1.2)) == pytest.approx(sin_g, rel=1e-12)


# ---------------------------------------------------------------- round trips
angle = st.floats(0.0, 2 * np.pi - 1e-9)


@settings(max_examples=150, deadline=None)
@given(st.floats(6.6e6, 5e7), st.floats(1e-3, 0.95), st.floats(1e-3, np.pi - 1e-3), angle, angle, angle)
def test_elements_roundtrip(a, e, inc, raan, argp, ta):
    r, v = elements_to_rv(a, e, inc, raan, argp, ta)
    el = rv_to_elements(r, v)
    assert el.a == pytest.approx(a, rel=1e-9)
    assert el.e == pytest.approx(e, abs=1e-10)
    assert el.inc == pytest.approx(inc, abs=1e-10)
    # angle tolerance scaled by the conditioning: raan ~ 1/sin i, argp/ta ~ 1/e
    assert _angle_diff(el.raan, raan) < 1e-10 / np.sin(inc)
    assert _angle_diff(el.argp, argp) < 1e-10 / (e * np.sin(inc))
    assert _angle_diff(el.ta, ta) < 1e-10 / e
    r2, v2 = elements_to_rv(*el[:6])
    np.testing.assert_allclose(r2, r, atol=1e-5 * np.linalg.norm(r) * 1e-3)
    np.testing.assert_allclose(v2, v, atol=1e-8 * np.linalg.norm(v))


@pytest.mark.parametrize(
    "case, e, inc",
    [("circular", 0.0, 0.7), ("equatorial", 0.3, 0.0), ("retro-equatorial", 0.3, np.pi),
     ("circular-equatorial", 0.0, 0.0), ("circular-retro-equatorial", 0.0, np.pi)],
)
def test_degenerate_conventions_reproduce_state(case, e, inc):
    # Table A.1 special cases: documented conventions must reproduce (r, v) exactly.
    r, v = elements_to_rv(7.0e6, e, inc, 1.1, 0.6, 2.3)
    el = rv_to_elements(r, v)
    if e == 0.0:
        assert el.argp == 0.0
    if np.sin(inc) < 1e-12:
        assert el.raan == 0.0
    r2, v2 = elements_to_rv(*el[:6])
    np.testing.assert_allclose(r2, r, rtol=0, atol=1e-6)
    np.testing.assert_allclose(v2, v, rtol=0, atol=1e-9)


def test_vectorised_shapes():
    a = np.full((4, 2), 8e6)
    r, v = elements_to_rv(a, 0.1, 0.5, 0.2, 0.3, np.linspace(0, 6, 8).reshape(4, 2))
    assert r.shape == (4, 2, 3)
    el = rv_to_elements(r, v)
    assert el.a.shape == (4, 2) and el.h_vec.shape == (4, 2, 3)


# ---------------------------------------------------------------- component
def _make_problem(nn, mu=MU_EARTH):
    prob = om.Problem()
    prob.model.add_subsystem("orb", OrbitElementsComp(num_nodes=nn, mu=mu), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    return prob


def test_component_values_match_rv_to_elements():
    rng = np.random.default_rng(7)
    nn = 5
    args = (rng.uniform(7e6, 3e7, nn), rng.uniform(0.05, 0.8, nn), rng.uniform(0.2, 2.8, nn),
            rng.uniform(0, 6.2, nn), rng.uniform(0, 6.2, nn), rng.uniform(0, 6.2, nn))
    r, v = elements_to_rv(*args)
    prob = _make_problem(nn)
    prob.set_val("r", r)
    prob.set_val("v", v)
    prob.run_model()
    el = rv_to_elements(r, v)
    for name in ("a", "e", "inc", "raan", "argp", "ta", "energy", "h_vec", "e_vec"):
        np.testing.assert_allclose(prob.get_val(name), getattr(el, name), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(prob.get_val("hz_over_h"), np.cos(args[2]), atol=1e-14)
    rp, ra = apsides(el.a, el.e)
    np.testing.assert_allclose(prob.get_val("r_p"), rp, rtol=1e-14)
    np.testing.assert_allclose(prob.get_val("r_a"), ra, rtol=1e-14)


def test_component_partials_random_states():
    # analytic vs complex step at random non-degenerate states, nn = 5 (brief: rtol ~1e-6)
    rng = np.random.default_rng(3)
    nn = 5
    r, v = elements_to_rv(rng.uniform(7e6, 3e7, nn), rng.uniform(0.05, 0.8, nn),
                          rng.uniform(0.2, 2.8, nn), rng.uniform(0, 6.2, nn),
                          rng.uniform(0, 6.2, nn), rng.uniform(0, 6.2, nn))
    prob = _make_problem(nn)
    prob.set_val("r", r)
    prob.set_val("v", v)
    prob.run_model()
    assert_partials(prob, method="cs", atol=1e-8, rtol=1e-6)


def test_component_partials_sub_orbital_and_gto():
    # ascent-like states: sub-orbital (energy < 0, r_p < R_e), Delta III GTO guess, and a
    # hyperbolic state; thesis Eq. 4.59-4.60 pad state included (i = 28.5 deg, e ~ 1).
    r_gto, v_gto = elements_to_rv(24361140.0, 0.7308, 28.5 * DEG, 269.8 * DEG, 130.5 * DEG, 0.3)
    r = np.array([[6.4e6, 1e5, 3.0e6], [5.6e6, 0.0, 3.04e6], r_gto, [7.0e6, 0.0, 1.0e6]])
    v = np.array([[100.0, 2000.0, 800.0], [0.0, 408.7, 0.0], v_gto, [100.0, 11.5e3, 0.0]])
    prob = _make_problem(4)
    prob.set_val("r", r)
    prob.set_val("v", v)
    prob.run_model()
    assert_partials(prob, method="cs", atol=1e-8, rtol=1e-6)


@pytest.mark.parametrize("e, inc", [(1e-7, 0.9), (0.2, 1e-7), (1e-7, 1e-7)])
def test_component_well_conditioned_outputs_near_degenerate(e, inc):
    # near-circular / near-equatorial: the well-conditioned outputs keep exact partials
    nn = 3
    r, v = elements_to_rv(np.full(nn, 7.0e6), e, inc, [0.3, 2.0, 4.0], [1.0, 3.0, 5.0], [0.5, 2.5, 4.5])
    prob = _make_problem(nn)
    prob.set_val("r", r)
    prob.set_val("v", v)
    prob.run_model()
    good = ["energy", "h_vec", "h_mag", "e_vec", "hz_over_h", "a", "r_p", "r_a", "e"]
    if e > 1e-3:
        good += ["ta"]
    assert_partials(prob, method="cs", includes=["orb"], keep=lambda of, wrt: of in good, atol=1e-8, rtol=1e-6)
    assert prob.get_val("hz_over_h") == pytest.approx(np.cos(inc), abs=1e-14)
    assert prob.get_val("r_p") == pytest.approx(7.0e6 * (1 - e), rel=1e-9)


def test_component_exactly_degenerate_gives_finite_partials():
    # circular equatorial: undefined partials are reported as 0, never NaN
    r, v = elements_to_rv(np.array([7.0e6]), 0.0, 0.0, 0.0, 0.0, 0.4)
    prob = _make_problem(1)
    prob.set_val("r", r)
    prob.set_val("v", v)
    prob.run_model()
    totals = prob.compute_totals(of=["inc", "raan", "argp", "ta", "e", "hz_over_h"], wrt=["r", "v"])
    for val in totals.values():
        assert np.all(np.isfinite(val))


def test_component_mu_option():
    # Vallado Example 2-5 mu through the option
    prob = _make_problem(1, mu=398600.4418e9)
    prob.set_val("r", np.array([[6524.834, 6862.875, 6448.296]]) * 1e3)
    prob.set_val("v", np.array([[4.901327, 5.533756, -1.976341]]) * 1e3)
    prob.run_model()
    assert prob.get_val("a")[0] / 1e3 == pytest.approx(36127.343, rel=1e-6)


def test_eccentricity_polygon_comp():
    """EccentricityPolygonComp: projections of (e cos θ*, e sin θ*) on 0, 45, 90, 135 deg, against
    e and θ* of the independent lvmdo.orbits.elements.rv_to_elements, for a near-circular and two
    elliptical states; ApsisPolygonComp brackets r_a and r_p (its over/under-estimates are within
    a e (1/cos(π/8) - 1) of them); exact partials of both (complex-step check)."""
    from lvmdo.orbits.components import ApsisPolygonComp, EccentricityPolygonComp
    from lvmdo.orbits.elements import rv_to_elements

    nn = 3
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("el", OrbitElementsComp(num_nodes=nn), promotes=["*"])
    prob.model.add_subsystem("pg", EccentricityPolygonComp(num_nodes=nn), promotes=["*"])
    prob.model.add_subsystem("ap", ApsisPolygonComp(num_nodes=nn), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    r = np.array([[7078.137e3, 0.0, 0.0], [6578.137e3, 1.0e5, 2.0e5], [7.0e6, 1.0e6, -2.0e5]])
    v_circ = np.sqrt(MU_EARTH / 7078.137e3)
    v = np.array([[3.0, v_circ * (1 + 5e-5), 1.0], [100.0, 8.5e3, 1.0e3], [-500.0, 7.2e3, 3.0e2]])
    prob.set_val("r", r)
    prob.set_val("v", v)
    prob.run_model()
    phi = np.radians([0.0, 45.0, 90.0, 135.0])
    c8 = np.cos(np.pi / 8)
    for k in range(nn):
        el = rv_to_elements(r[k], v[k])
        ec, es = el.e * np.cos(el.ta), el.e * np.sin(el.ta)
        assert prob.get_val("e_proj")[k] == pytest.approx(ec * np.cos(phi) + es * np.sin(phi), rel=1e-9, abs=1e-12)
        # the inscribed octagon: max |projection| is between e cos(π/8) and e
        assert el.e * c8 * (1 - 1e-12) <= np.max(np.abs(prob.get_val("e_proj")[k])) <= el.e * (1 + 1e-12)
        rp = prob.get_val("r_poly")[k]
        r_a, r_p = el.a * (1 + el.e), el.a * (1 - el.e)
        assert r_a <= rp.max() * (1 + 1e-14) and rp.max() - r_a <= el.a * el.e * (1 / c8 - 1) + 1e-6
        assert r_p >= rp.min() * (1 - 1e-14) and r_p - rp.min() <= el.a * el.e * (1 / c8 - 1) + 1e-6
    assert_partials(prob, method="cs", includes=["pg", "ap"], atol=1e-9, rtol=1e-9)
