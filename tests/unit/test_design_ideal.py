"""Ideal-rocket cross-check (thesis Sec 5.2.2.2, Tables 5.8-5.11)."""
import numpy as np
import pytest

from lvmdo.constants import G0
from lvmdo.mass.sizing import VEGA_STRUCTURAL_RATIOS
from lvmdo.vehicle.ideal import ideal_cross_check, stage_delta_v

ISP = [280.0, 287.5, 295.9]  # P80, Z23, Z9 (Table 4.5)
FAIRING = [0.0, 540.0, 0.0]  # jettisoned with stage 2 (Table 5.9 carries it through stages 1-2)
UPPER = 1265.0 + 1488.0  # AVUM loaded + desired payload


NO_DROPS = [0.0, 0.0, 0.0]  # the thesis's ideal vehicle: its ε2 holds the fairing, no separate drop


def _vega():
    # actual Vega, Table 4.5 / Table 5.8 Vega column (payload 1430 kg); ideal payload 1265 + 1488
    return ideal_cross_check(ISP, VEGA_STRUCTURAL_RATIOS, [87710.0, 23814.0, 10567.0], [8533.0, 2486.0, 1433.0],
                             1265.0 + 1430.0, FAIRING, ideal_payload=UPPER, ideal_drops=NO_DROPS)


def _optimal():
    # Table 5.6 m_p, Table 5.8 optimal column (stage 2 without the fairing)
    mp = np.array([82428.0, 22759.0, 6488.0])
    m = np.array([90447.0, 25178.0, 7367.0])
    return ideal_cross_check(ISP, VEGA_STRUCTURAL_RATIOS, mp, m - mp, UPPER, FAIRING, ideal_drops=NO_DROPS)


def test_rocket_equation_by_hand():
    """Eq 3.4 on Vega's stage 1 computed independently: 280 g0 ln(137778 / (137778 - 87710))."""
    dv = stage_delta_v(ISP, [87710.0, 23814.0, 10567.0], [8533.0, 2486.0, 1433.0], 2695.0, FAIRING)
    assert dv[0] == pytest.approx(280.0 * G0 * np.log(137778.0 / (137778.0 - 87710.0)), rel=1e-14)
    assert dv[2] == pytest.approx(295.9 * G0 * np.log(14695.0 / (14695.0 - 10567.0)), rel=1e-14)


@pytest.mark.parametrize("which, dv_thesis, dv_ideal_thesis, dev_thesis", [
    ("vega", [2779.5, 2401.5, 3684.4], [3217.6, 2746.7, 2901.1], [13.62, 12.57, -27.00]),  # Tables 5.9, 5.10
    ("optimal", [2904.0, 2841.9, 2973.5], [3165.8, 2698.1, 2855.5], [8.27, -5.33, -4.13]),
])
def test_tables_5_9_and_5_10(which, dv_thesis, dv_ideal_thesis, dev_thesis):
    """Δv per stage within ±0.15 m/s: half the printed 0.1 m/s digit plus the integer rounding of the
    input masses (dΔv/dm ≈ C/m_0 = 0.29 m/s per kg for stage 3 of the optimum, m_0 = 10120 kg: ±0.5 kg
    → ±0.14 m/s); the ideal split to ±0.2 m/s (our total is the unrounded Σ Δv: 8865.51 vs the printed
    8865.4); the deviations to the printed 0.01 %."""
    r = _vega() if which == "vega" else _optimal()
    np.testing.assert_allclose(r.delta_v, dv_thesis, atol=0.15)
    np.testing.assert_allclose(r.delta_v_ideal, dv_ideal_thesis, atol=0.2)
    np.testing.assert_allclose(r.delta_v_deviation_pct, dev_thesis, atol=0.01)
    assert r.delta_v_ideal.sum() == pytest.approx(r.total_delta_v, abs=1e-6)  # same total ΔV


@pytest.mark.parametrize("which, m_ideal_thesis, dev_thesis", [
    ("vega", [102645.0, 23136.4, 7000.6], [6.24, -13.67, -71.41]),  # Table 5.11
    ("optimal", [94491.6, 21822.7, 6777.2], [4.28, -15.38, -8.7]),
])
def test_table_5_11(which, m_ideal_thesis, dev_thesis):
    """Ideal stage masses within 1e-4 relative: the thesis fed the rounded total ΔV (0.11 m/s less for
    Vega, 0.16 m/s for the optimum); the envelope theorem d GLOM/dΔV = -p GLOM (Eq 3.34) makes that
    ~7 kg of 102645 (7e-5). Deviations within 0.02 % points (the same effect on 4.28 / -15.38)."""
    r = _vega() if which == "vega" else _optimal()
    np.testing.assert_allclose(r.stage_mass_ideal, m_ideal_thesis, rtol=1e-4)
    np.testing.assert_allclose(r.mass_deviation_pct, dev_thesis, atol=0.02)


def test_vega_ideal_glom_mixes_payloads():
    """Table 5.11's Vega ideal GLOM 135477 = Σ ideal stages + 1265 + 1430 (Vega's payload), although
    the ideal stages themselves are sized for 1265 + 1488 (they scale with the payload, Eq 3.46:
    with 2695 kg they would be 2.15 % lighter and miss Table 5.11). Within 1e-4 (see above)."""
    r = _vega()
    assert r.stage_mass_ideal.sum() + 2695.0 == pytest.approx(135477.0, rel=1e-4)
    small = ideal_cross_check(ISP, VEGA_STRUCTURAL_RATIOS, [87710.0, 23814.0, 10567.0], [8533.0, 2486.0, 1433.0],
                              2695.0, FAIRING, ideal_drops=NO_DROPS)
    assert small.stage_mass_ideal[0] / 102645.0 - 1.0 == pytest.approx(2695.0 / 2753.0 - 1.0, abs=1e-4)
    assert r.glom == pytest.approx(137778.0, abs=1e-9)  # Table 5.8 Vega GLOM
    assert _optimal().glom == pytest.approx(126285.0, abs=1e-9)  # Table 5.8 optimal GLOM


def test_decoupled_vega_is_the_ideal_staging_of_its_delta_v():
    """The decoupled approach sizes stages by Lagrange staging (Sec 5.1.1), so Table 5.3's vehicle
    (stage masses of Table 5.4) must be its own ideal: deviations ≤ 0.06 % (the m_p printed to 5
    digits), at ΔV = 8753.1 m/s: the ΔV the thesis's decoupled loop converged to. The coupled
    constant-thrust vehicle (Table 5.5) is not (−4.1 / +12.6 / +10.2 % from its ideal): the
    trajectory moved mass to stage 1 (Sec 5.1.4: "a larger and more powerful motor in the first stage")."""
    mp = np.array([87765.0, 19579.0, 6016.0])
    m = np.array([96304.0, 22124.0, 6832.0])
    r = ideal_cross_check(ISP, VEGA_STRUCTURAL_RATIOS, mp, m - mp, UPPER)
    assert r.total_delta_v == pytest.approx(8753.1, abs=0.1)
    assert np.all(np.abs(r.mass_deviation_pct) <= 0.06)
    mp5 = np.array([90409.0, 16974.0, 5375.7])
    m5 = np.array([99205.0, 19181.0, 6105.0])
    c = ideal_cross_check(ISP, VEGA_STRUCTURAL_RATIOS, mp5, m5 - mp5, UPPER)
    assert c.mass_deviation_pct[0] < -3.0 and np.all(c.mass_deviation_pct[1:] > 3.0)
