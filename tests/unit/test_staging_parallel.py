"""Table 3.3 (GSLV): original data, serial optimum, parallel conversion (Eqs 3.11-3.23, 3.39).

Findings used below (each checked to the printed digits):
* The optimisation ΔV is 12,421.8 m/s with g0 = 9.80665 (shared/data/public-data.md); the printed
  Σm = 348,012 kg excludes the 2500 kg payload.
* The printed ΔV column of all three blocks is g·Isp·ln Λ with g = 9.81 m/s² (not 9.80665):
  e.g. original stage 3, 460·9.81·ln 3.638298 = 5828.1 (printed 5,828), whereas 460·9.80665·ln Λ =
  5826.1. Since Λ depends only on ΔV/g0, 12,421.8 m/s at 9.80665 is 12,426.04 m/s at 9.81.
* The parallel block is reproduced from the designer choices printed in it (m_p,b = 180,000,
  m_p,10 = 50,000, core remaining 48,000 kg) and the printed upper-stage mass ratios
  Λ_2 = 2.682981, Λ_3 = 3.814745 (stage masses recovered with Eqs 3.45-3.46).
"""
import numpy as np
import pytest

from lvmdo.staging import optimal_staging
from lvmdo.staging.parallel import convert_serial_to_parallel, evaluate_parallel, evaluate_serial

try:  # printed-digit helpers shared with tests/unit/test_staging.py (rootdir on sys.path, or tests as a package)
    from test_staging import printed, truncated
except ImportError:  # pragma: no cover
    from tests.test_staging import printed, truncated

G_TABLE = 9.81  # g of the printed ΔV column of Table 3.3 (see module docstring)
ISP = [281.0, 266.0, 295.0, 460.0]
EPS = [0.123, 0.18, 0.126, 0.151]
M_PL = 2500.0
DV = 12421.8  # m/s at g0 = 9.80665 (public-data.md)


def test_table_3_3_original_data():
    """Table 3.3 'Original data' (GSLV, Encyclopedia Astronautica): ε, m, Λ (Eq 3.11), ΔV (g = 9.81)."""
    ev = evaluate_serial(ISP, [22400, 28300, 5400, 2200], [160000, 129000, 37500, 12400], M_PL, g0=G_TABLE)
    for k, t in enumerate(["0.123", "0.18", "0.126", "0.151"]):
        assert printed(ev.structural_ratio[k], t)
    for k, t in enumerate(["182,400", "157,300", "42,900", "14,600"]):
        assert printed(ev.stage_mass[k], t)
    for k, t in enumerate(["1.667501", "2.460929", "2.666667", "3.638298"]):
        assert printed(ev.mass_ratio[k], t)
    for k, t in enumerate(["1,410", "2,350", "2,838", "5,828"]):
        assert printed(ev.delta_v_split[k], t)
    assert printed(ev.delta_v, "12,426")
    assert printed(ev.stage_mass.sum(), "397,200")


def test_table_3_3_serial_optimum():
    """Table 3.3 'Serial staging - optimized for minimum GLOM' (Eqs 3.37-3.49)."""
    r = optimal_staging(ISP, EPS, M_PL, DV)
    mp = [("209,340", True), ("36,213", False), ("42,458", False), ("14,069", False)]
    ms = [("29,360", False), ("7,949", False), ("6,121", False), ("2,502", False)]
    m = [("238,700", True), ("44,163", False), ("48,578", False), ("16,571", False)]
    for arr, rows in ((r.propellant_mass, mp), (r.structural_mass, ms), (r.stage_mass, m)):
        for k, (t, tr) in enumerate(rows):
            assert (truncated if tr else printed)(arr[k], t), (k, arr[k], t)
    for k, t in enumerate(["2.48287", "1.47902", "2.68538", "3.81249"]):
        assert printed(r.mass_ratio[k], t)
    dv_table = G_TABLE * r.isp * np.log(r.mass_ratio)  # printed ΔV column uses g = 9.81
    for k, t in enumerate(["2,507", "1,021", "2,859", "6,039"]):
        assert printed(dv_table[k], t)
    assert printed(dv_table.sum(), "12,426")
    assert printed(r.propellant_mass.sum(), "302,080")
    assert truncated(r.structural_mass.sum(), "45,932")  # 45,932.5
    assert truncated(r.stage_mass.sum(), "348,012")  # 348,012.6, without payload
    assert abs(r.glom - r.stage_mass.sum() - M_PL) < 1e-6


def _parallel_from_printed():
    # Upper stages from the printed Λ (Eqs 3.45-3.46 inverted by hand): m_k = m_0,k+1 (Λ-1)/(1-εΛ)
    lam2, lam3 = 2.682981, 3.814745
    m3 = M_PL * (lam3 - 1) / (1 - 0.151 * lam3)
    m2 = (m3 + M_PL) * (lam2 - 1) / (1 - 0.126 * lam2)
    return evaluate_parallel(281.0, 0.123, 180000.0, 266.0, 0.18, 50000.0, 48000.0, [295.0, 460.0], [0.126, 0.151],
                             [m2, m3], M_PL, g0=G_TABLE)


def test_table_3_3_parallel_block():
    """Table 3.3 'Parallel staging - converted from serial staging data' (Eqs 3.17-3.23)."""
    p = _parallel_from_printed()
    assert printed(p.isp[0], "277.7")  # Eq 3.20
    for k, t in enumerate(["0.099", "0.309", "0.126", "0.151"]):  # Eqs 3.18, 3.22
        assert printed(p.structural_ratio[k], t)
    for k, t in enumerate(["230,000", "48,000", "42,437", "14,091"]):
        assert printed(p.propellant_mass[k], t)
    for k, t in enumerate(["25,245", "21,512", "6,118", "2,506"]):
        assert printed(p.structural_mass[k], t)
    for k, t in enumerate(["255,245", "69,512", "48,555", "16,597"]):
        assert printed(p.stage_mass[k], t)
    for k, t in enumerate(["2.416173", "1.538331", "2.682981", "3.814745"]):  # Eqs 3.17, 3.21, 3.11
        assert printed(p.mass_ratio[k], t)
    for k, t in enumerate(["2,404", "1,124", "2,856", "6,042"]):
        assert printed(p.delta_v_split[k], t)
    assert printed(p.propellant_mass.sum(), "334,528")
    assert printed(p.structural_mass.sum(), "55,381")
    assert printed(p.vehicle_mass, "389,910")
    assert printed(p.delta_v, "12,425")


def test_conversion_same_delta_v_heavier_than_serial():
    """Sec 3.3: the converted parallel vehicle provides the same ΔV but is heavier than its serial
    equivalent. Our conversion re-optimises the upper stages (Eq 3.39) for exactly that ΔV; the
    thesis's printed upper stages are not on a common multiplier and fall 0.6 m/s short of it
    (12,425.4 vs 12,426.0 at g = 9.81), so we agree with the printed 389,910 kg only to 0.03 %."""
    serial = optimal_staging(ISP, EPS, M_PL, DV)
    p = convert_serial_to_parallel(serial, 180000.0, 50000.0, 48000.0)
    assert abs(p.delta_v - DV) < 1e-6
    assert p.vehicle_mass > serial.stage_mass.sum()  # heavier than 348,012 kg
    assert abs(p.vehicle_mass - 389910.0) / 389910.0 < 3e-4
    # Stage 0/1 rows do not depend on the upper-stage split beyond m_0,2: same ε and Isp as printed.
    assert printed(p.isp[0], "277.7") and printed(p.structural_ratio[0], "0.099")
    assert printed(p.structural_ratio[1], "0.309")
    # the re-optimised upper stages share one multiplier (Eq 3.37): q = C_k (1 - ε_k Λ_k) equal
    q = p.exhaust_velocity[2:] * (1 - p.structural_ratio[2:] * p.mass_ratio[2:])
    assert abs(q[0] - q[1]) < 1e-6 * q[0]


def test_conversion_errors():
    from lvmdo.staging import StagingInputError
    low = optimal_staging(ISP, EPS, M_PL, 5000.0)
    with pytest.raises(StagingInputError):
        convert_serial_to_parallel(low, 180000.0, 50000.0, 48000.0)  # parallel stages alone exceed 5 km/s
    with pytest.raises(StagingInputError):
        convert_serial_to_parallel(optimal_staging(ISP[:2], EPS[:2], M_PL, 5000.0), 1e5, 1e4, 1e4)  # N < 3
