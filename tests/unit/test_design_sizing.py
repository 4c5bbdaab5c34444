"""Stage sizing and GLOM (Eq 3.12; thesis Tables 5.3-5.8, 5.12-5.14)."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.mass.sizing import PUBLIC_SRM_INERT, VEGA_STRUCTURAL_RATIOS, PowerLawMER, StructuralRatio, public_srm_mer
from lvmdo.mass.sizing_comp import GlomComp, StageMassComp

AVUM = 577.0 + 688.0  # kg loaded, Table 4.5 (components/motors/AVUM.toml); Table 5.8 "4th stage" 1265 kg
PAYLOAD = 1488.0  # kg, desired payload (Sec 5.1.3)


def _vehicle(models, mp, items):
    prob = om.Problem()
    prob.model.add_subsystem("mass", StageMassComp(models=models), promotes=["*"])
    prob.model.add_subsystem("glom", GlomComp(num_stages=len(models), items=list(items)), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("propellant_mass", mp, units="kg")
    for name, val in items.items():
        prob.set_val(f"mass_{name}", val, units="kg")
    prob.run_model()
    return prob


VEGA = [StructuralRatio(e) for e in VEGA_STRUCTURAL_RATIOS]


@pytest.mark.parametrize("table, mp, stage_mass, glom, printed_sum_error", [
    # Table 5.5 m_p; Table 5.4 / 5.12 stage masses (coupled constant thrust)
    ("5.5", [90409.0, 16974.0, 5375.7], [99205.0, 19181.0, 6105.0], 127245.0, 1.0),
    # Table 5.3 m_p; Table 5.4 / 5.12 (decoupled)
    ("5.3", [87765.0, 19579.0, 6016.0], [96304.0, 22124.0, 6832.0], 128013.0, 1.0),
    # Table 5.6 m_p; Table 5.12 (coupled shaped, constrained; Table 5.8 lists m2 - 540 = 25178)
    ("5.6", [82428.0, 22759.0, 6488.0], [90447.0, 25718.0, 7367.0], 126285.0, 1.0),
    # Table 5.7 m_p; Table 5.12 (coupled shaped, unconstrained)
    ("5.7", [79705.0, 20275.0, 5928.0], [87459.0, 22911.0, 6732.0], 119860.0, 5.0),
])
def test_vega_design_tables(table, mp, stage_mass, glom, printed_sum_error):
    """m_k = m_p,k/(1 - ε_k) with Vega's ε (ε2 counting the 540 kg fairing, see lvmdo.mass.sizing)
    and GLOM = m1 + m2 + m3 + 1265 + 1488 (Table 5.12 bookkeeping). Tolerance: the printed m_p
    (5 significant digits: ±0.5 kg, ±0.05 kg for 5375.7) propagate ×1/(1-ε) ≤ 1.14 into m_k, plus
    the 0.5 kg rounding of the printed m_k; GLOM within the sum of those (≤ 3.3 kg, 0.003 %) of the
    column sum. The printed GLOM equals its column sum to 1 kg except Table 5.7 / 5.12 unconstrained:
    87459 + 22911 + 6732 + 1265 + 1488 = 119855, printed 119860 (5 kg, a thesis inconsistency)."""
    prob = _vehicle(VEGA, mp, {"avum": AVUM, "payload": PAYLOAD})
    m = prob.get_val("stage_mass", units="kg")
    half_digit = np.array([0.5 if float(x).is_integer() else 0.05 for x in mp])
    tol = 1.14 * half_digit + 0.5
    assert np.all(np.abs(m - stage_mass) <= tol), (table, m - np.array(stage_mass))
    column_sum = sum(stage_mass) + AVUM + PAYLOAD
    assert abs(prob.get_val("glom", units="kg")[0] - column_sum) <= tol.sum()
    assert abs(column_sum - glom) <= printed_sum_error
    assert abs(prob.get_val("glom", units="kg")[0] - glom) <= tol.sum() + printed_sum_error


def test_vega_reference_stage_ratios():
    """ε of Table 4.5 stages: m_s/(m_s + m_p); with the *actual* Vega stages the Table 5.8 column
    96243 / 26300 / 12000 follows, stage 2 there without the fairing."""
    mp = np.array([87710.0, 23814.0, 10567.0])
    ms = np.array([8533.0, 2486.0, 1433.0])
    eps = ms / (ms + mp)
    assert eps[0] == pytest.approx(VEGA_STRUCTURAL_RATIOS[0], rel=1e-15)
    assert eps[2] == pytest.approx(VEGA_STRUCTURAL_RATIOS[2], rel=1e-15)
    assert (ms[1] + 540.0) / (ms[1] + mp[1]) == pytest.approx(VEGA_STRUCTURAL_RATIOS[1], rel=1e-15)
    prob = _vehicle([StructuralRatio(e) for e in eps], mp, {"avum": AVUM, "fairing": 540.0, "payload": 1430.0})
    np.testing.assert_allclose(prob.get_val("stage_mass"), [96243.0, 26300.0, 12000.0], rtol=1e-12)
    assert prob.get_val("glom")[0] == pytest.approx(137778.0, abs=1e-6)  # Table 5.8 Vega column


def test_taurus_table_5_14():
    """Taurus (Tables 4.19, 5.13, 5.14). GlomComp on Table 5.14's printed stage masses gives its
    printed GLOM 71728 kg (Σ stages + 300 kg fairing + 787 kg payload; the column sums exactly, unlike
    Table 5.7's). The stages sized from Table 5.13's m_p with Table 4.19's ε = m_s/m_0 (Eq 3.12)
    match Table 5.14 for stages 1 and 3 within the print rounding (±0.5 kg m_p × 1/(1-ε) + 0.5 kg);
    stages 2 and 4 do not: by hand m_p m_0/(m_0 - m_s) = 10572 × 14186.4/12156.7 = 12337.1 kg
    (+39.1 kg) and 885 × 1127.2/770.7 = 1294.4 kg (+56.4 kg), i.e. the thesis sized them with
    ε2 = 0.1404, ε4 = 0.2851 instead of 0.1431, 0.3163 (cause not stated). The GLOM from Table
    4.19's ε is then 71728 + 39.1 + 56.4 + the stage-1/3 rounding (measured: 71823.75 kg, the stage
    1/3 residuals 0.085 + 0.178 kg)."""
    glom = om.Problem()
    glom.model.add_subsystem("glom", GlomComp(num_stages=4, items=["fairing", "payload"]), promotes=["*"])
    glom.setup()
    glom.set_val("stage_mass", [52968.0, 12298.0, 4137.0, 1238.0], units="kg")
    glom.set_val("mass_fairing", 300.0, units="kg")
    glom.set_val("mass_payload", 787.0, units="kg")
    glom.run_model()
    assert glom.get_val("glom", units="kg")[0] == pytest.approx(71728.0, abs=1e-9)

    mp = np.array([48133.0, 10572.0, 3580.0, 885.0])
    ms_419, m0_419 = np.array([4922.7, 2029.7, 470.8, 356.5]), np.array([53927.9, 14186.4, 3495.8, 1127.2])
    prob = _vehicle([StructuralRatio(e) for e in ms_419 / m0_419], mp, {"fairing": 300.0, "payload": 787.0})
    m = prob.get_val("stage_mass", units="kg")
    tol = 0.5 / (1 - ms_419 / m0_419) + 0.5  # print rounding, 1.05 / 1.08 kg for stages 1 / 3
    assert abs(m[0] - 52968.0) <= tol[0] and abs(m[2] - 4137.0) <= tol[2]
    assert m[1] - 12298.0 == pytest.approx(39.1, abs=tol[1])  # hand calculation in the docstring
    assert m[3] - 1238.0 == pytest.approx(56.4, abs=tol[3])
    assert prob.get_val("glom")[0] - 71728.0 == pytest.approx(39.1 + 56.4, abs=tol[0] + tol[2])


def test_power_law_mer_public_fit():
    """The example MER reproduces the public motor inert masses within its stated scatter (≤ 14 %)
    and is ~0.360 m_p^0.860; m_s and dm_s/dm_p against an independent finite difference."""
    mer = public_srm_mer()
    assert mer.a == pytest.approx(0.3602, rel=1e-3) and mer.b == pytest.approx(0.8597, rel=1e-3)
    for _, mp, mi in PUBLIC_SRM_INERT:
        assert abs(mer.mass(mp)[0] / mi - 1.0) <= 0.14
    m, d = PowerLawMER(0.5, 0.9, 100.0).mass(2.0e4)
    assert m == pytest.approx(0.5 * 2.0e4**0.9 + 100.0, rel=1e-15)
    h = 1e-3
    fd = (PowerLawMER(0.5, 0.9, 100.0).mass(2.0e4 + h)[0] - PowerLawMER(0.5, 0.9, 100.0).mass(2.0e4 - h)[0]) / (2 * h)
    assert d == pytest.approx(fd, rel=1e-8)


def test_check_partials_mixed_models():
    prob = _vehicle([StructuralRatio(0.09), public_srm_mer(), PowerLawMER(0.2, 0.95, 50.0)],
                    [8.0e4, 2.0e4, 5.0e3], {"avum": AVUM, "fairing": 540.0, "payload": PAYLOAD})
    assert_partials(prob, method="cs", atol=1e-8, rtol=1e-10)


def test_bad_structural_ratio():
    with pytest.raises(ValueError, match=r"\(0, 1\)"):
        StructuralRatio(1.0)


def test_separation_mass_without_the_fairing():
    """Table 5.8 lists the optimal stage 2 as 25178 kg without the fairing: m_2 - 540 kg, so what
    drops at stage-2 separation (fairing jettisoned separately) is m_s2 - 540 = 2959 - 540 = 2419 kg
    (Table 5.6 m_p 22759, Table 5.12 m_2 25718)."""
    prob = om.Problem()
    prob.model.add_subsystem("mass", StageMassComp(models=VEGA, included_mass=[0.0, 540.0, 0.0]), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("propellant_mass", [82428.0, 22759.0, 6488.0])
    prob.run_model()
    sep = prob.get_val("separation_mass")
    assert sep[1] == pytest.approx(25718.0 - 22759.0 - 540.0, abs=1.1)
    assert prob.get_val("stage_mass")[1] - 540.0 == pytest.approx(25178.0, abs=1.1)
    np.testing.assert_allclose(sep[[0, 2]], prob.get_val("structural_mass")[[0, 2]], rtol=1e-15)
    assert_partials(prob, method="cs", atol=1e-8, rtol=1e-10)
