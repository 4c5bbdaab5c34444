"""Designed vs reference thrust-profile metrics (for thesis Figs 5.26-5.32)."""
import numpy as np
import pytest
from scipy.integrate import quad

from lvmdo.constants import G0
from lvmdo.design.profile_compare import compare_thrust_profile
from lvmdo.propulsion.motors import load_motor
from lvmdo.propulsion.thrust_shape_comp import thrust_at
from lvmdo.propulsion.thrust_table import ThrustTable

LINEAR = ThrustTable([0.0, 50.0, 100.0], [1.0e6, 1.5e6, 2.0e6])  # PCHIP reproduces a straight line exactly


def test_same_shape_other_size():
    """Constant reference 1 MN over 100 s vs constant 1.1 MN over 90 s: the RMS difference is exactly
    0.1 MN, the shape error 0, impulses 1e8 and 9.9e7 N s."""
    ref = ThrustTable([0.0, 50.0, 100.0], [1.0e6] * 3)
    c = compare_thrust_profile(ref, [1.1e6, 1.1e6], 90.0)
    assert c.rms_difference == pytest.approx(1.0e5, rel=1e-12)
    assert c.rms_relative == pytest.approx(0.1, rel=1e-12)
    assert c.shape_rms == pytest.approx(0.0, abs=1e-12)
    assert (c.impulse_reference, c.impulse_design) == pytest.approx((1.0e8, 9.9e7), rel=1e-12)
    assert c.correlation is None
    assert c.thrust_ratio_reference == pytest.approx(1.0) and c.thrust_ratio_design == pytest.approx(1.0)


def test_linear_reference_analytic():
    """Reference T_r = 1 + τ (MN). Constant design 1.5 MN: ΔT = 1e6 (τ - 1/2), RMS = 1e6/√12,
    max |ΔT| = 5e5. Reversed ramp 2 → 1 MN: ΔT = 1e6 (1 - 2τ), RMS = 1e6/√3, correlation -1.
    The Gauss-Legendre integrals are exact for these polynomials (to round-off)."""
    c = compare_thrust_profile(LINEAR, [1.5e6, 1.5e6], 100.0)
    assert c.rms_difference == pytest.approx(1.0e6 / np.sqrt(12.0), rel=1e-12)
    assert c.max_abs_difference == pytest.approx(5.0e5, rel=1e-12)
    r = compare_thrust_profile(LINEAR, [2.0e6, 1.5e6, 1.0e6], 100.0)
    assert r.rms_difference == pytest.approx(1.0e6 / np.sqrt(3.0), rel=1e-12)
    assert r.correlation == pytest.approx(-1.0, abs=1e-12)
    assert r.tau_max_design == 0.0 and r.tau_max_reference == 1.0
    # TR of the curves before the tail-off (τ <= 0.9): reference 1.9/1.0
    assert c.thrust_ratio_reference == pytest.approx(1.9, rel=1e-12)


def test_p80_reference_impulse_and_metrics_vs_quad():
    """P80 (components/motors/P80FW.toml) against a 15-segment design over 96.85 s (the burn time of
    Table 5.6; knots made up, P80-like): the reference impulse is the header's 87697.0 kg burnt by the
    106.7 s trim × Isp g0 (to its printed 0.1 kg); RMS, shape RMS and correlation equal an
    independent adaptive quadrature (scipy quad, breakpoints given) to 1e-9."""
    motor = load_motor("P80FW")
    tab, tb = motor.trimmed_table(), motor.trim_time
    knots = np.array([2.4, 2.6, 2.9, 3.1, 3.0, 2.8, 2.5, 2.2, 1.9, 1.7, 1.6, 1.6, 1.5, 1.2, 0.8, 0.4]) * 1e6
    tbd = 96.85
    c = compare_thrust_profile(motor, knots, tbd)
    assert c.burn_time_reference == pytest.approx(106.7)
    assert c.impulse_reference / (motor.isp_vac * G0) == pytest.approx(87697.0, abs=0.06)
    pts = sorted(set(np.linspace(0, 1, 16)[1:-1]) | set(tab.t[1:-1] / tb))

    def integral(f):
        return quad(f, 0.0, 1.0, points=pts, limit=500, epsabs=0.0, epsrel=1e-13)[0]

    def tr(u):
        return float(tab(u * tb))

    def td(u):
        return float(thrust_at(knots, tbd, u * tbd))

    avg_r, avg_d = integral(tr), integral(td)
    assert c.thrust_avg_reference == pytest.approx(avg_r, rel=1e-9)
    assert c.thrust_avg_design == pytest.approx(avg_d, rel=1e-12)
    assert c.rms_difference == pytest.approx(np.sqrt(integral(lambda u: (td(u) - tr(u)) ** 2)), rel=1e-9)
    assert c.shape_rms == pytest.approx(np.sqrt(integral(lambda u: (td(u) / avg_d - tr(u) / avg_r) ** 2)), rel=1e-9)
    cov = integral(lambda u: (td(u) - avg_d) * (tr(u) - avg_r))
    var = integral(lambda u: (td(u) - avg_d) ** 2) * integral(lambda u: (tr(u) - avg_r) ** 2)
    assert c.correlation == pytest.approx(cov / np.sqrt(var), rel=1e-9)


def test_bad_knots():
    with pytest.raises(ValueError, match="knots"):
        compare_thrust_profile(LINEAR, [1.0e6], 90.0)
