"""Optimal staging with fixed drop masses (lvmdo.staging.drops; Eq 3.37 with C_k/a_k).

References independent of the code under test: a brute-force minimisation of ln m_0 over the ΔV
split (scipy SLSQP, the rocket-equation stack written out here), the stationarity condition
a_k/(C_k(1 - ε_kΛ_k)) = const recomputed from the result's masses, and two identities of the
model (a drop on the last stage is payload; no drop is Eqs 3.37-3.49).
"""
import numpy as np
import pytest
from scipy.optimize import minimize

from lvmdo.constants import G0
from lvmdo.staging import StagingInputError, max_delta_v, optimal_staging

VEGA_ISP = [280.0, 287.5, 295.9]  # P80, Z23, Z9 (Table 4.5)
VEGA_EPS = [8533.0 / 96243.0, 2486.0 / 26300.0, 1433.0 / 12000.0]  # Table 4.5 masses, Eq 3.12
VEGA_UP = 1265.0 + 1488.0  # AVUM loaded + desired payload (Sec 5.1.3)
FAIRING = [0.0, 540.0, 0.0]  # Vega's fairing leaves with stage 2 (Table 4.5)

TABLE_CASES = [  # Tables 3.2 (cols 1, 4) and 3.3 (serial), and an inactive-stage case
    ([270.0, 305.0], [0.15, 0.14], 150.0, 8007.14),
    ([360.0, 450.0, 400.0], [0.15, 0.12, 0.11], 2000.0, 10633.98),
    ([281.0, 266.0, 295.0, 460.0], [0.123, 0.18, 0.126, 0.151], 2500.0, 12421.8),
    ([200.0, 450.0], [0.3, 0.05], 100.0, 200.0),
]


def _ln_glom(dv_split, c, eps, m_pl, drops):
    """ln m_0,1 of the stack with these ΔV_k: m_0,k = (m_0,k+1 + f_k) Λ_k(1-ε_k)/(1-Λ_kε_k)."""
    m = m_pl
    for k in range(len(c) - 1, -1, -1):
        lam = np.exp(dv_split[k] / c[k])  # Eq 3.4
        m = (m + drops[k]) * lam * (1.0 - eps[k]) / (1.0 - lam * eps[k])
    return np.log(m)


def _brute_force(isp, eps, m_pl, dv, drops):
    """SLSQP on the ΔV fractions (sum 1, each within its stage's ideal maximum)."""
    c, eps, drops = G0 * np.asarray(isp), np.asarray(eps), np.asarray(drops, dtype=float)
    vmax = c * np.log(1.0 / eps)
    sol = minimize(lambda x: _ln_glom(x * dv, c, eps, m_pl, drops), vmax / vmax.sum(), method="SLSQP",
                   bounds=[(0.0, 0.999999 * v / dv) for v in vmax],
                   constraints=[{"type": "eq", "fun": lambda x: x.sum() - 1.0}],
                   options={"ftol": 1e-16, "maxiter": 2000})
    return sol.x * dv, float(np.exp(sol.fun))


@pytest.mark.parametrize("isp, eps, mpl, dv", TABLE_CASES)
def test_no_drops_is_eq_3_37(isp, eps, mpl, dv):
    """drop_mass None and zeros give the same result bit for bit (the Table 3.2/3.3 tests hold)."""
    a = optimal_staging(isp, eps, mpl, dv)
    b = optimal_staging(isp, eps, mpl, dv, drop_mass=np.zeros(len(isp)))
    for name in ("multiplier", "mass_ratio", "stage_mass", "initial_mass", "glom", "delta_v_split", "second_order",
                 "active", "iterations"):
        assert np.array_equal(np.asarray(getattr(a, name)), np.asarray(getattr(b, name))), name
    assert np.all(b.drop_factor == 1.0) and np.all(b.drop_mass == 0.0)


@pytest.mark.parametrize("up, dv, drops", [
    (VEGA_UP, 8829.15, FAIRING),  # Vega's stages, fairing with stage 2, the design's payload
    (1265.0 + 1430.0, 8865.51, FAIRING),  # Table 5.9's Vega ΔV and payload
    (VEGA_UP, 8800.0, [300.0, 540.0, 100.0]),  # interstages as well
    (500.0, 8000.0, [0.0, 5000.0, 0.0]),  # a drop of 10 x the payload: a_3 = 0.51
])
def test_matches_brute_force_vega(up, dv, drops):
    """GLOM equal to the SLSQP minimum within 2e-14 (measured <= 1.6e-15: round-off); ΔV split within
    1.5e-3 m/s (measured <= 1.5e-4 m/s, SLSQP's own accuracy on a flat minimum)."""
    r = optimal_staging(VEGA_ISP, VEGA_EPS, up, dv, drop_mass=drops)
    split, glom = _brute_force(VEGA_ISP, VEGA_EPS, up, dv, drops)
    assert r.glom == pytest.approx(glom, rel=2e-14)
    np.testing.assert_allclose(r.delta_v_split, split, atol=1.5e-3)
    assert abs(r.delta_v_split.sum() - dv) <= 1e-9 * dv  # Eq 3.31
    assert r.second_order_ok and r.active.all()


def test_inactive_stage_with_drops():
    """A 20 t drop on stage 1 of a 300 kg payload at 7000 m/s: stage 1 is not worth flying (Λ_1 = 1,
    zero mass, its drop still leaves there); SLSQP finds the same: ΔV_1 = 5e-20 m/s, GLOM within
    1.1e-15 (bound 1e-14), split within 8.7e-6 m/s (bound 1e-4)."""
    drops = [20000.0, 5000.0, 1000.0]
    r = optimal_staging(VEGA_ISP, VEGA_EPS, 300.0, 7000.0, drop_mass=drops)
    split, glom = _brute_force(VEGA_ISP, VEGA_EPS, 300.0, 7000.0, drops)
    assert list(r.active) == [False, True, True] and r.stage_mass[0] == 0.0 and r.mass_ratio[0] == 1.0
    assert r.glom == pytest.approx(glom, rel=1e-14)
    np.testing.assert_allclose(r.delta_v_split, split, atol=1e-4)
    assert r.initial_mass[0] == pytest.approx(r.initial_mass[1] + 20000.0, rel=1e-15)
    assert r.second_order_ok


@pytest.mark.parametrize("seed", range(6))
def test_stationarity_from_the_masses(seed):
    """Eq 3.37 with drops: a_k/(C_k(1-ε_kΛ_k)) equal for active stages, a_k = Π_{j<k} m_0,j+1/(m_0,j+1+f_j)
    recomputed from the masses (measured: a_k to 1.1e-16, spread <= 9.6e-16 relative, stack closure
    2.2e-16; bounds 1e-14 / 1e-14 / 2e-15); random stacks with drops up to 2 x the payload."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 6))
    isp, eps, m_pl = rng.uniform(220.0, 460.0, n), rng.uniform(0.04, 0.25, n), rng.uniform(100.0, 5000.0)
    drops = rng.uniform(0.0, 2.0, n) * m_pl
    dv = rng.uniform(0.3, 0.9) * max_delta_v(isp, eps)
    r = optimal_staging(isp, eps, m_pl, dv, drop_mass=drops)
    m0 = np.append(r.initial_mass, m_pl)
    a = np.concatenate([[1.0], np.cumprod(m0[1:n] / (m0[1:n] + drops[:-1]))])
    np.testing.assert_allclose(r.drop_factor, a, rtol=1e-14)
    g = a / (G0 * isp * (1.0 - eps * r.mass_ratio))
    assert np.ptp(g[r.active]) <= 1e-14 * g[r.active].mean()
    # the stack closes: m_0,k = m_k + f_k + m_0,k+1 (Eq 3.9 with the drop)
    np.testing.assert_allclose(r.initial_mass, r.stage_mass + drops + m0[1:], rtol=2e-15)
    assert r.glom == pytest.approx(r.stage_mass.sum() + drops.sum() + m_pl, rel=2e-15)


def test_drop_on_the_last_stage_is_payload():
    """f_N leaves at the end of the last burn: to the staging it is payload (a_k has no f_N), so
    the stage masses equal those of m_pl + f_N (measured 5.6e-14 relative: the two roots of Eq 3.39
    each stop at |F| <= 1e-13 ΔV; bound 5e-13)."""
    r = optimal_staging(VEGA_ISP, VEGA_EPS, 1488.0, 8829.15, drop_mass=[0.0, 0.0, 1265.0])
    ref = optimal_staging(VEGA_ISP, VEGA_EPS, 1488.0 + 1265.0, 8829.15)
    np.testing.assert_allclose(r.stage_mass, ref.stage_mass, rtol=5e-13)
    assert r.glom == pytest.approx(ref.glom, rel=5e-13)


def test_vega_fairing_against_carried_fairing():
    """Dropping the fairing with stage 2 instead of carrying it as payload through stage 3 makes the
    ideal vehicle lighter and moves ΔV to stage 3 (a_3 = m_0,3/(m_0,3 + 540) < 1 makes stage 3 cheaper):
    GLOM 132,625.3 kg against 150,057.9 kg for 8829.15 m/s (lvmdo values, 2026-12-18, shown only:
    the assertions are the direction and a_3 = m_0,3/(m_0,3 + 540) from the masses)."""
    dropped = optimal_staging(VEGA_ISP, VEGA_EPS, VEGA_UP, 8829.15, drop_mass=FAIRING)
    carried = optimal_staging(VEGA_ISP, VEGA_EPS, VEGA_UP + 540.0, 8829.15)
    assert dropped.glom < carried.glom
    assert dropped.delta_v_split[2] > carried.delta_v_split[2]
    assert dropped.drop_factor[2] == pytest.approx(dropped.initial_mass[2] / (dropped.initial_mass[2] + 540.0),
                                                   rel=1e-15)


@pytest.mark.parametrize("drops, match", [([0.0, -1.0, 0.0], ">= 0 kg"), ([0.0, 540.0], "one value per stage"),
                                          ([0.0, np.nan, 0.0], ">= 0 kg")])
def test_bad_drops(drops, match):
    with pytest.raises(StagingInputError, match=match) as err:
        optimal_staging(VEGA_ISP, VEGA_EPS, VEGA_UP, 8829.15, drop_mass=drops)
    assert err.value.field == "drop_mass"
