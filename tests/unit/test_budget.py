"""Upper-stage propellant budget (thesis Sec. 4.1.1.2, Eqs. 4.10-4.14, 4.91; Tables 4.9/4.13/4.17)."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.constants import G0, R_EQUATOR
from lvmdo.mass.budget import (
    UpperStageBudgetComp,
    corrections_propellant,
    deorbit_dv_circular,
    deorbit_dv_elliptical,
    deorbit_propellant,
    lower_stage_dv,
    upper_stage_budget,
)

# AVUM, thesis Table 4.5: 577 kg loaded, 688 kg structure, Isp 314.6 s
M_LOAD, M_DRY, ISP = 577.0, 688.0, 314.6
C = ISP * G0


def test_unusable_and_eq_4_91_bound():
    b = upper_stage_budget(R_EQUATOR + 700e3, R_EQUATOR + 700e3, 1000.0, 0.0, M_DRY, M_LOAD, ISP)
    assert b["m_unusable"] == pytest.approx(28.85)  # Tables 4.9/4.13/4.17
    # Eq. 4.91: insertion + corrections + deorbit <= 548.15 kg (95 % of 577 kg)
    assert b["m_available"] + b["m_deorbit"] + b["m_corrections"] == pytest.approx(548.15)


def test_eq_4_12_is_eq_4_13_for_circular_orbit():
    r = R_EQUATOR + np.array([300e3, 700e3, 750e3, 1500e3])
    np.testing.assert_allclose(deorbit_dv_elliptical(r, r), deorbit_dv_circular(r), rtol=1e-13)


def test_deorbit_reproduces_thesis_tables():
    # Table 4.9 (LETO 200 x 1500 km): deorbiting 13.3289 kg
    b = upper_stage_budget(R_EQUATOR + 200e3, R_EQUATOR + 1500e3, 2086.0, 0.0, M_DRY, M_LOAD, ISP)
    assert b["m_deorbit"] == pytest.approx(13.3289, abs=1e-4)
    # Table 4.13 (PEO, 700 km circular target): deorbiting 55.2907 kg
    b = upper_stage_budget(R_EQUATOR + 700e3, R_EQUATOR + 700e3, 1488.0, 0.0, M_DRY, M_LOAD, ISP)
    assert b["m_deorbit"] == pytest.approx(55.2907, abs=1e-4)
    # Table 4.17 (SSO, 750 km): the thesis prints 57.6403 kg; Eq. 4.12 at 750 km gives
    # 237.70 m/s -> 57.41 kg (the printed value implies 238.60 m/s, i.e. a 755 km circle).
    # NOT reproduced; the 0.4 % gap is documented here.
    b = upper_stage_budget(R_EQUATOR + 750e3, R_EQUATOR + 750e3, 1354.0, 0.0, M_DRY, M_LOAD, ISP)
    assert b["m_deorbit"] == pytest.approx(57.6403, rel=5e-3)
    assert abs(b["m_deorbit"] - 57.6403) > 0.2


def test_hand_calculation():
    # independent hand calculation of Eq. 4.13 for the LETO orbit, written out:
    mu, re = 398600.4e9, R_EQUATOR + 100e3
    rp, ra = (R_EQUATOR + 200e3) / re, (R_EQUATOR + 1500e3) / re
    cg = np.cos(np.radians(3.0))
    dv = np.sqrt(mu / re) * (np.sqrt(2 * rp / (ra * (ra + rp)))
                             - np.sqrt(2 * (ra - 1) / (ra * (ra**2 - cg**2))) * cg)
    assert deorbit_dv_elliptical(R_EQUATOR + 200e3, R_EQUATOR + 1500e3) == pytest.approx(dv, rel=1e-14)
    # Eq. 4.14 consistency: burning m_p from m0 = m_end + m_p gives exactly dv
    m_end = M_DRY + 28.85
    mp = deorbit_propellant(m_end, dv, ISP)
    assert C * np.log((m_end + mp) / m_end) == pytest.approx(dv, rel=1e-13)
    # Eq. 4.10 with the Vega lower stages (Table 4.5, full loads, 540 kg fairing dropped
    # before Z9, LETO payload 2086 kg): mass ratios computed by hand
    up = 577 + 688 + 2086
    m1 = 87710 + 8533 + 23814 + 2486 + 10567 + 1433 + 540 + up
    m2 = m1 - 87710 - 8533
    m3 = m2 - 23814 - 2486 - 540
    lam = [m1 / (m1 - 87710), m2 / (m2 - 23814), m3 / (m3 - 10567)]
    dvl = lower_stage_dv([280.0, 287.5, 295.9], lam)
    assert dvl == pytest.approx(8483.27, abs=0.01)
    # Eq. 4.11 with m0 = ignition mass 3351 kg: 45.76 kg.  The thesis's 38.9617 kg (Table 4.9)
    # implies dV_lower = 7216 m/s, not printed in the thesis (plausibly the trajectory's
    # actual velocity gain, or trimmed-propellant mass ratios) -- NOT reproduced.
    assert corrections_propellant(3351.0, dvl, ISP) == pytest.approx(
        3351.0 * (1 - np.exp(-0.005 * dvl / C)), rel=1e-14)


@pytest.mark.parametrize("table, h_p, h_a, m_payload, m_ascent, m_corr_printed, excess", [
    # Table 4.9 (LETO 200 x 1500 km, payload 2086 kg): one insertion burn; rows sum to 577.0000
    ("4.9", 200e3, 1500e3, 2086.0, 495.8594, 38.9617, 0.0),
    # Table 4.13 (PEO 700 km, 1488 kg): transfer insertion + circularisation; rows sum to 577.0007
    ("4.13", 700e3, 700e3, 1488.0, 341.3554 + 116.6616, 34.8430, 0.0007),
])
def test_eq_4_91_closes_thesis_budget(table, h_p, h_a, m_payload, m_ascent, m_corr_printed, excess):
    """Eq 4.91 closes as the thesis's "Remaining 0": with the printed insertion propellant, lvmdo's
    unusable (5 %) and deorbit (Eqs 4.12-4.14) and NO corrections reserve (dV_lower = 0) the margin
    is what the corrections row must take, i.e. the printed corrections (less the rows' excess over
    577 kg). The corrections themselves (Eq 4.11) are not reproduced (test_hand_calculation), so
    they are not an input here. Measured on this tree: 38.961698 vs 38.9617 (-2.4e-6 kg),
    34.842235 vs 34.8430 - 0.0007 (-6.5e-5 kg); allowed ~10x: 2.5e-5 / 7e-4 kg."""
    b = upper_stage_budget(R_EQUATOR + h_p, R_EQUATOR + h_a, m_payload, 0.0, M_DRY, M_LOAD, ISP,
                           m_ascent=m_ascent)
    assert b["m_corrections"] == 0.0
    tol = {"4.9": 2.5e-5, "4.13": 7e-4}[table]
    assert b["margin"] == pytest.approx(m_corr_printed - excess, abs=tol)
    # with a corrections reserve the margin falls by Eq 4.11 written out by hand (m0 = the
    # upper-stage ignition mass payload + 688 + 577 kg, Sec 4.1.1.2)
    dvl = 8483.27  # Eq 4.10 for the LETO vehicle, test_hand_calculation
    m0 = m_payload + 688.0 + 577.0
    b2 = upper_stage_budget(R_EQUATOR + h_p, R_EQUATOR + h_a, m_payload, dvl, M_DRY, M_LOAD, ISP,
                            m_ascent=m_ascent)
    assert b["margin"] - b2["margin"] == pytest.approx(m0 * (1 - np.exp(-0.005 * dvl / C)),
                                                       rel=1e-12)


def test_component_values_and_partials():
    p = om.Problem()
    p.model.add_subsystem("b", UpperStageBudgetComp(), promotes=["*"])
    p.setup(force_alloc_complex=True)
    vals = dict(r_p=R_EQUATOR + 200e3, r_a=R_EQUATOR + 1500e3, m_payload=2086.0, m_dry=M_DRY,
                m_load=M_LOAD, m_ascent=495.8594, dv_lower=8483.27, isp=ISP)
    for k, v in vals.items():
        p.set_val(k, v)
    p.run_model()
    ref = upper_stage_budget(*(vals[k] for k in ("r_p", "r_a", "m_payload", "dv_lower", "m_dry",
                                                 "m_load", "isp", "m_ascent")))
    for k, v in ref.items():
        assert p.get_val(k)[0] == pytest.approx(v, rel=1e-14)
    assert_partials(p, method="cs", atol=1e-10, rtol=1e-9)
