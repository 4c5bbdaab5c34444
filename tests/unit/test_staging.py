"""Serial staging by Lagrange multipliers (thesis Sec 3.2-3.3, Eqs 3.28-3.49).

Printed-digit checks: the thesis rounds most numbers half-up to the printed digit, but a few
printed integers are *truncated* (e.g. Table 3.2 m_1 = 9993 for 9993.53; Table 3.3
m_p,0 = 209,340 for 209,340.5). ``printed(value, text)`` requires the value to round to the
printed text; ``truncated(value, text)`` requires it to truncate to it. Both are exact to the
printed digit (tolerance: half a unit, resp. one unit, of the last printed digit, one-sided).
"""
import math

import numpy as np
import pytest

from lvmdo.constants import G0
from lvmdo.staging import InfeasibleDeltaV, StagingInputError, max_delta_v, optimal_staging


def _decimals(text: str) -> int:
    return len(text.split(".")[1]) if "." in text else 0


def printed(value: float, text: str) -> bool:
    """value rounds half-up to the printed ``text`` (commas allowed)."""
    ref = float(text.replace(",", ""))
    half = 0.5 * 10.0 ** -_decimals(text)
    return ref - half <= value < ref + half


def truncated(value: float, text: str) -> bool:
    """value truncates to the printed ``text`` (tolerance one unit of the last digit, one-sided)."""
    ref = float(text.replace(",", ""))
    unit = 10.0 ** -_decimals(text)
    return ref <= value < ref + unit


# Table 3.2: ΔV_mission printed "≈ 8 km/s" / "≈ 10.6 km/s"; the exact values 8007.14 and
# 10633.98 m/s are given in shared/data/public-data.md (the ΔV that reproduces the table).
DV_150 = 8007.14
DV_2000 = 10633.98

TABLE_3_2 = [
    # (Isp, eps, m_pl, dV, Lambda printed, m_k printed, m_k truncated?, GLOM printed, lambda_t printed)
    ([270, 305], [0.15, 0.14], 150.0, DV_150, ["3.82", "4.44"], ["9993", "1365"], [True, False], "11508.4", "0.013"),
    ([270, 305, 305], [0.15, 0.14, 0.12], 150.0, DV_150, ["1.92", "2.64", "3.08"], ["3025", "1686", "496"],
     [False, False, False], "5356.81", "0.028"),
    ([360, 450], [0.15, 0.12], 2000.0, DV_2000, ["2.98", "4.65"], ["66190", "16486"], [False, False], "84676", "0.024"),
    ([360, 450, 400], [0.15, 0.12, 0.11], 2000.0, DV_2000, ["1.53", "3.19", "2.78"], ["22242", "25395", "5140"],
     [False, True, False], "54777", "0.037"),
]


@pytest.mark.parametrize("isp, eps, mpl, dv, lam, mk, trunc, glom, lam_t", TABLE_3_2)
def test_table_3_2(isp, eps, mpl, dv, lam, mk, trunc, glom, lam_t):
    r = optimal_staging(isp, eps, mpl, dv)
    for k, text in enumerate(lam):  # Table 3.2 "Optimal mass ratios" (Eq 3.37)
        assert printed(r.mass_ratio[k], text), (k, r.mass_ratio[k], text)
    for k, (text, tr) in enumerate(zip(mk, trunc)):  # Table 3.2 "Stage masses" (Eq 3.46)
        assert (truncated if tr else printed)(r.stage_mass[k], text), (k, r.stage_mass[k], text)
    assert printed(r.glom, glom), r.glom  # Table 3.2 GLOM (Eq 3.47)
    assert printed(r.total_payload_ratio, lam_t), r.total_payload_ratio  # Table 3.2 λ_t (Eq 3.7)
    assert r.second_order_ok  # Eq 3.38
    assert r.active.all()
    # Constraint Eq 3.31 satisfied to 1e-6 m/s, masses consistent with Eqs 3.47-3.49 to 1e-9 relative.
    assert abs(r.delta_v_split.sum() - dv) < 1e-6
    assert math.isclose(r.glom, r.stage_mass.sum() + mpl, rel_tol=1e-12)
    np.testing.assert_allclose(r.structural_mass + r.propellant_mass, r.stage_mass, rtol=1e-12)
    np.testing.assert_allclose(r.structural_mass / r.stage_mass, eps, rtol=1e-12)  # Eq 3.12
    # Eq 3.16: Λ = (1 + λ)/(ε + λ)
    np.testing.assert_allclose((1 + r.payload_ratio) / (np.array(eps) + r.payload_ratio), r.mass_ratio, rtol=1e-12)
    # Eq 3.44: p < -1/min C(1-ε)
    assert r.multiplier < -1.0 / np.min(G0 * np.array(isp) * (1 - np.array(eps)))


def test_three_stages_beat_two():
    """Table 3.2 discussion: staging gain, GLOM(N=3) < GLOM(N=2) for both missions."""
    assert optimal_staging(*TABLE_3_2[1][:4]).glom < optimal_staging(*TABLE_3_2[0][:4]).glom
    assert optimal_staging(*TABLE_3_2[3][:4]).glom < optimal_staging(*TABLE_3_2[2][:4]).glom


def test_single_stage_closed_form():
    """N = 1: Λ = exp(ΔV/C) (Eq 3.1), m_1 = m_pl (Λ-1)/(1-εΛ) (Eqs 3.45-3.46), independent calculation."""
    isp, eps, mpl, dv = 300.0, 0.1, 100.0, 4000.0
    lam = math.exp(dv / (G0 * isp))
    m1 = mpl * (lam - 1) / (1 - eps * lam)
    r = optimal_staging([isp], [eps], mpl, dv)
    assert math.isclose(r.mass_ratio[0], lam, rel_tol=1e-12)
    assert math.isclose(r.stage_mass[0], m1, rel_tol=1e-10)


def test_identical_stages_equal_split():
    """Identical stages: by symmetry of Eq 3.37 all Λ_k are equal, ΔV_k = ΔV/N (independent calculation)."""
    n, isp, eps, mpl, dv = 4, 320.0, 0.1, 500.0, 9000.0
    r = optimal_staging([isp] * n, [eps] * n, mpl, dv)
    np.testing.assert_allclose(r.delta_v_split, dv / n, rtol=1e-12)
    lam = math.exp(dv / n / (G0 * isp))
    ratio = lam * (1 - eps) / (1 - eps * lam)  # Eq 3.29 factor
    assert math.isclose(r.glom, mpl * ratio**n, rel_tol=1e-10)


# ---------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("isp, eps, mpl, dv, field", [
    ([0.0, 300.0], [0.1, 0.1], 100.0, 5000.0, "isp"),
    ([-250.0], [0.1], 100.0, 5000.0, "isp"),
    ([float("nan")], [0.1], 100.0, 5000.0, "isp"),
    ([300.0], [0.0], 100.0, 5000.0, "structural_ratio"),
    ([300.0], [1.0], 100.0, 5000.0, "structural_ratio"),
    ([300.0, 300.0], [0.1, -0.2], 100.0, 5000.0, "structural_ratio"),
    ([300.0], [0.1], 0.0, 5000.0, "payload_mass"),
    ([300.0], [0.1], -5.0, 5000.0, "payload_mass"),
    ([], [], 100.0, 5000.0, "isp"),  # N < 1
    ([300.0, 300.0], [0.1], 100.0, 5000.0, "structural_ratio"),  # mismatched lengths
    ([300.0], [0.1], 100.0, 0.0, "delta_v"),
    ([300.0], [0.1], 100.0, -1.0, "delta_v"),
])
def test_bad_inputs(isp, eps, mpl, dv, field):
    with pytest.raises(StagingInputError) as exc:
        optimal_staging(isp, eps, mpl, dv)
    assert exc.value.field == field
    assert exc.value.allowed
    assert isinstance(exc.value, ValueError)


def test_infeasible_delta_v_message():
    """ΔV >= Σ C_k ln(1/ε_k): App C.2 'Failed to find a solution ... Please increase Isp, or
    decrease epsilon or payload mass.' The max ΔV is computed here by hand."""
    isp, eps = [270.0, 305.0], [0.15, 0.14]
    dv_max = G0 * 270.0 * math.log(1 / 0.15) + G0 * 305.0 * math.log(1 / 0.14)  # = 10903.65 m/s
    assert math.isclose(max_delta_v(isp, eps), dv_max, rel_tol=1e-14)
    for dv in (dv_max, dv_max + 1.0, 20000.0):
        with pytest.raises(InfeasibleDeltaV) as exc:
            optimal_staging(isp, eps, 150.0, dv)
        msg = str(exc.value)
        assert f"{dv_max:.2f}" in msg and "m/s" in msg
        assert "increase Isp, or decrease epsilon or payload mass" in msg
        assert exc.value.field == "delta_v"
        assert math.isclose(exc.value.max_delta_v, dv_max, rel_tol=1e-14)


# ---------------------------------------------------------------- robustness
@pytest.mark.parametrize("isp, eps", [
    ([270.0], [0.15]),
    ([270.0, 305.0], [0.15, 0.14]),
    ([300.0] * 6, [0.1] * 6),
    ([250.0, 290.0, 310.0, 330.0, 350.0, 450.0], [0.2, 0.15, 0.12, 0.1, 0.09, 0.08]),
    ([450.0, 450.0, 450.0], [0.01, 0.01, 0.01]),
])
@pytest.mark.parametrize("frac", [1e-4, 0.3, 0.9, 0.99, 0.999])
def test_extreme_feasible_cases_finite(isp, eps, frac):
    """ΔV from 0.01 % to 99.9 % of max ΔV: terminates, finite, constraint Eq 3.31 met."""
    dv = frac * max_delta_v(isp, eps)
    r = optimal_staging(isp, eps, 1.0, dv)
    for name in ("mass_ratio", "stage_mass", "structural_mass", "propellant_mass", "delta_v_split", "initial_mass"):
        arr = getattr(r, name)
        assert np.all(np.isfinite(arr)), name
    assert np.isfinite(r.glom) and np.isfinite(r.multiplier)
    assert abs(r.delta_v_split.sum() - dv) <= 1e-8 * dv + 1e-9
    assert np.all(r.mass_ratio >= 1.0) and np.all(r.stage_mass >= 0.0)
    assert r.iterations <= 100
    assert r.second_order_ok


def test_tiny_delta_v_drops_weak_stage():
    """ΔV so small the stage with smallest C(1-ε) would need Λ < 1: it is fixed at Λ = 1, zero mass,
    and the other stage solves Eq 3.39 alone (so equals the N = 1 closed form)."""
    isp, eps, mpl, dv = [200.0, 450.0], [0.3, 0.05], 100.0, 200.0
    r = optimal_staging(isp, eps, mpl, dv)
    assert list(r.active) == [False, True]
    assert r.stage_mass[0] == 0.0 and r.mass_ratio[0] == 1.0
    lam = math.exp(dv / (G0 * 450.0))
    assert math.isclose(r.stage_mass[1], mpl * (lam - 1) / (1 - 0.05 * lam), rel_tol=1e-10)
    assert r.second_order_ok


def test_result_is_frozen():
    r = optimal_staging([300.0, 350.0], [0.1, 0.1], 100.0, 8000.0)
    with pytest.raises(Exception):
        r.glom = 1.0
    with pytest.raises(ValueError):
        r.stage_mass[0] = 1.0
