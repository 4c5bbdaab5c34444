"""ThrustShapeComp / EqualBurnTimeComp (thesis Sec 5.2.1, Fig 5.13; Eqs 5.1–5.5, 5.7)."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials
from scipy.integrate import quad

from lvmdo.constants import G0
from lvmdo.propulsion.thrust_shape_comp import (
    ConstantThrustComp,
    EqualBurnTimeComp,
    ThrustShapeComp,
    knot_fractions,
    slope_bounds,
    thrust_at,
)


def _run(n, ti, slopes, tb, isp, tr=None, tmax=None, **opts):
    prob = om.Problem()
    prob.model.add_subsystem("ts", ThrustShapeComp(n_segments=n, thrust_ratio=tr, t_max_design=tmax, **opts),
                             promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("thrust_initial", ti, units="N")
    if n:
        prob.set_val("slopes", slopes, units="N/s")
    prob.set_val("burn_time", tb, units="s")
    prob.set_val("isp", isp, units="s")
    prob.run_model()
    return prob


RNG = np.random.default_rng(12)
CASES = [
    (0, 2.758e6, None, 90.0, 280.0, None, None),
    (1, 2.0e6, [-5.0e3], 80.0, 287.5, 2.2, 2.5e6),
    (3, 9.0e5, [4.0e3, -1.0e4, -2.0e3], 67.28, 287.5, 2.2, 1.2e6),
    (15, 3.0e6, list(RNG.uniform(-6e4, 1.5e4, 15)), 96.85, 280.0, 1.5, 3.5e6),
]


@pytest.mark.parametrize("n, ti, slopes, tb, isp, tr, tmax", CASES)
def test_check_partials(n, ti, slopes, tb, isp, tr, tmax):
    """Analytic sparse partials vs complex step (exact to round-off)."""
    prob = _run(n, ti, slopes, tb, isp, tr, tmax)
    assert_partials(prob, method="cs", atol=1e-6, rtol=1e-9)


@pytest.mark.parametrize("n, ti, slopes, tb, isp, tr, tmax", CASES)
def test_impulse_is_the_integral_of_the_curve(n, ti, slopes, tb, isp, tr, tmax):
    """I = ∫ T dt of the piecewise-linear curve (Fig 5.13), integrated independently by adaptive
    quadrature of thrust_at with the breakpoints given; m_p = I/(Isp g0) (Eqs 5.1-5.2)."""
    prob = _run(n, ti, slopes, tb, isp, tr, tmax)
    knots = prob.get_val("knots")
    # knots independently: T_i + cumulative slope * t_b/n at evenly spaced times
    if n:
        expect = ti + np.concatenate([[0.0], np.cumsum(slopes)]) * tb / n
    else:
        expect = np.array([ti, ti])
    np.testing.assert_allclose(knots, expect, rtol=1e-14)
    pts = knot_fractions(n) * tb
    val, _ = quad(lambda t: float(thrust_at(knots, tb, t)), 0.0, tb, points=pts[1:-1], limit=200, epsabs=1e-6)
    assert prob.get_val("impulse")[0] == pytest.approx(val, rel=1e-10)
    assert prob.get_val("propellant_mass", units="kg")[0] == pytest.approx(val / (isp * G0), rel=1e-10)
    assert prob.get_val("thrust_avg")[0] == pytest.approx(val / tb, rel=1e-10)


@pytest.mark.parametrize("thrust_kn, tb, isp, mp_thesis, digits", [
    # Table 5.5 (coupled, constant thrust, t_b = 90 s), Isp of P80 / Z23 / Z9 (Table 4.5)
    (2758.0, 90.0, 280.0, 90409.0, 0.5), (531.7, 90.0, 287.5, 16974.0, 0.05), (173.3, 90.0, 295.9, 5375.7, 0.05),
    # Table 5.6 (coupled, shaped, constrained): average thrust and optimised burn time
    (2337.0, 96.85, 280.0, 82428.0, 0.5), (953.7, 67.28, 287.5, 22759.0, 0.05), (156.9, 120.0, 295.9, 6488.0, 0.05),
    # Table 5.7 (coupled, shaped, unconstrained)
    (2925.0, 74.83, 280.0, 79705.0, 0.5), (952.7, 60.0, 287.5, 20275.0, 0.05), (143.3, 120.0, 295.9, 5928.0, 0.05),
    # Table 5.13 (Taurus coupled), Isp of Table 4.19
    (1719.1, 76.6, 278.98, 48133.0, 0.05), (423.0, 70.22, 286.44, 10572.0, 0.5), (146.1, 70.22, 292.25, 3580.0, 0.05),
    (27.9, 90.0, 288.99, 885.0, 0.05),
    # Table 5.3 (decoupled, t_b = 90 s)
    (2678.0, 90.0, 280.0, 87765.0, 0.5), (613.3, 90.0, 287.5, 19579.0, 0.05), (194.0, 90.0, 295.9, 6016.0, 0.5),
])
def test_propellant_from_thesis_tables(thrust_kn, tb, isp, mp_thesis, digits):
    """m_p = T_avg t_b / (Isp g0) (Eqs 5.1-5.2) reproduces the thesis's propellant masses; the
    tolerance is the rounding of the printed thrust (half its last digit, ``digits`` kN) and of t_b."""
    prob = _run(0, thrust_kn * 1e3, None, tb, isp)
    mp = prob.get_val("propellant_mass", units="kg")[0]
    tol = mp_thesis * (digits / thrust_kn + 0.005 / tb) + 0.5
    assert abs(mp - mp_thesis) <= tol


def test_tr_margin_is_exactly_eq_5_3():
    """All pairwise margins ≤ 0  ⇔  max/min ≤ TR (Eq 5.3), on random profiles either side."""
    tb, n, tr = 80.0, 5, 1.3
    seen = set()
    for _ in range(40):
        slopes = RNG.uniform(-3e3, 3e3, n)
        prob = _run(n, 4.0e5, slopes, tb, 290.0, tr, 5.0e5)
        knots = prob.get_val("knots")
        assert knots.min() > 0.0  # Eq 5.3 is about positive thrust
        ok = knots.max() / knots.min() <= tr
        assert bool(np.all(prob.get_val("tr_margin") <= 0.0)) == ok
        seen.add(bool(ok))
        assert prob.get_val("tr_margin").size == (n + 1) * n
        # the largest margin is max - TR min
        assert prob.get_val("tr_margin").max() == pytest.approx(knots.max() - tr * knots.min(), rel=1e-12)
    assert seen == {True, False}  # both sides of Eq 5.3 were exercised


def test_ks_max_min_bounds():
    """KS aggregates are conservative and within ln(n+1)/rho × scale of the exact max/min."""
    slopes = RNG.uniform(-6e4, 1.5e4, 15)
    prob = _run(15, 3.0e6, slopes, 96.85, 280.0, 1.5, 3.5e6, ks_rho=200.0)
    k = prob.get_val("knots")
    bound = np.log(16) / 200.0 * 3.5e6
    assert k.max() <= prob.get_val("thrust_max_ks")[0] <= k.max() + bound
    assert k.min() - bound <= prob.get_val("thrust_min_ks")[0] <= k.min()


def test_slope_margins_vega_stage1():
    """Eq 5.7 with T_max,d = 3500 kN (Eq 5.5): -70 kN/s <= slope <= +17.5 kN/s."""
    lo, hi = slope_bounds(3.5e6)
    assert (lo, hi) == pytest.approx((-70.0e3, 17.5e3), rel=1e-15)
    slopes = np.array([-70.0e3, 17.5e3, 0.0, -80.0e3, 20.0e3])
    prob = _run(5, 3.0e6, slopes, 90.0, 280.0, None, 3.5e6)
    np.testing.assert_allclose(prob.get_val("slope_margin_lo"), slopes + 70.0e3, atol=1e-9)
    np.testing.assert_allclose(prob.get_val("slope_margin_hi"), slopes - 17.5e3, atol=1e-9)
    feasible = (prob.get_val("slope_margin_lo") >= 0) & (prob.get_val("slope_margin_hi") <= 0)
    assert feasible.tolist() == [True, True, True, False, False]


def test_constant_thrust_has_two_equal_knots():
    prob = _run(0, 1.5e6, None, 90.0, 280.0)
    np.testing.assert_array_equal(prob.get_val("knots"), [1.5e6, 1.5e6])
    assert prob.get_val("thrust_max_ks")[0] == pytest.approx(1.5e6 * (1 + np.log(2) / 200 / 1.5), rel=1e-12)


def test_shaped_needs_t_max():
    prob = om.Problem()
    prob.model.add_subsystem("ts", ThrustShapeComp(n_segments=3))
    with pytest.raises(ValueError, match="t_max_design"):
        prob.setup()


def test_equal_burn_time():
    """Taurus Sec 5.2.3 item 5: t_b,2 = t_b,3 as a difference constraint."""
    prob = om.Problem()
    prob.model.add_subsystem("eq", EqualBurnTimeComp(stages=["stage2", "stage3", "stage4"]), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("burn_time_stage2", 70.22)
    prob.set_val("burn_time_stage3", 70.22)
    prob.set_val("burn_time_stage4", 90.0)
    prob.run_model()
    np.testing.assert_allclose(prob.get_val("burn_time_difference"), [0.0, 90.0 - 70.22], atol=1e-12)
    assert_partials(prob, method="cs", atol=1e-12, rtol=1e-12)


def test_constant_thrust_decoupled_table_5_3():
    """Eqs 5.1-5.2 on Table 5.3 (decoupled Vega, t_b = 90 s): T = Isp g0 m_p / t_b = 2678 / 613.3 /
    194 kN to the printed digits (±0.5 kN, ±0.05 kN, ±0.5 kN plus the m_p rounding ±0.5 kg)."""
    prob = om.Problem()
    prob.model.add_subsystem("ct", ConstantThrustComp(num_stages=3), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("propellant_mass", [87765.0, 19579.0, 6016.0], units="kg")
    prob.set_val("burn_time", [90.0, 90.0, 90.0], units="s")
    prob.set_val("isp", [280.0, 287.5, 295.9], units="s")
    prob.run_model()
    thrust = prob.get_val("thrust", units="kN")
    assert np.all(np.abs(thrust - [2678.0, 613.3, 194.0]) <= [0.52, 0.07, 0.52])
    np.testing.assert_allclose(prob.get_val("mass_flow"), np.array([87765.0, 19579.0, 6016.0]) / 90.0, rtol=1e-15)
    assert_partials(prob, method="cs", atol=1e-8, rtol=1e-10)
