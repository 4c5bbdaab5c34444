"""NRLMSISE-00 table atmosphere (pymsis, version=0) with US76 pressure."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

pytest.importorskip("pymsis")

from lvmdo.atmosphere.nrlmsis_table import NRLMSISTable, NRLMSISTableAtmosphereComp, build_nrlmsis_table, msis00_direct
from lvmdo.atmosphere.us76 import us76
from lvmdo.constants import GAMMA_AIR, R_AIR

# Kourou ELA1, geodetic 5.236 N, 52.775 W (thesis Sec. 4.3.2); Vega VV01 launch date
# 13 Feb 2012 10:00 UTC; space weather F10.7 = F10.7a = 150, Ap = 4: the default inputs of
# Matlab's atmosnrlmsise00, the function the thesis uses.
SITE = dict(date="2012-02-13T10:00", lat=5.236, lon=-52.775, f107=150.0, f107a=150.0, ap=4.0)


@pytest.fixture(scope="module")
def table():
    return build_nrlmsis_table(**SITE)


def test_table_matches_direct_msis(table):
    h = np.array([0.3e3, 11.25e3, 47.7e3, 86.1e3, 120.3e3, 251.7e3, 499.9e3, 777.7e3, 999.2e3])
    rho_d, t_d = msis00_direct(SITE["date"], SITE["lat"], SITE["lon"], h,
                               SITE["f107"], SITE["f107a"], SITE["ap"])
    rho, p, t, sos = table(h)
    np.testing.assert_allclose(rho, rho_d, rtol=1e-3)
    np.testing.assert_allclose(t, t_d, rtol=1e-3)
    np.testing.assert_allclose(p, us76(h)[1], rtol=1e-12)  # pressure is US76 (Sec. 4.1.1.5)
    np.testing.assert_allclose(sos, np.sqrt(GAMMA_AIR * R_AIR * t), rtol=1e-12)  # Eq. 4.18
    # sanity vs US76 (independent model): sea-level density within 5 %
    assert rho[0] == pytest.approx(us76(np.array([0.3e3]))[0][0], rel=0.05)


def test_build_is_fast(table):
    assert table.build_seconds < 1.0


def test_requires_explicit_space_weather():
    with pytest.raises(ValueError):
        msis00_direct(SITE["date"], 5.0, -52.0, [1e3], None, 150.0, 4.0)


def test_component_partials(table):
    nn = 8
    h = np.array([-10.0, 2e3, 30e3, 85e3, 150e3, 420e3, 900e3, 1.1e6])
    p = om.Problem()
    p.model.add_subsystem("atm", NRLMSISTableAtmosphereComp(num_nodes=nn, table=table),
                          promotes=["*"])
    p.setup(force_alloc_complex=True)
    p.set_val("h", h)
    p.run_model()
    np.testing.assert_allclose(p.get_val("rho"), table(h)[0], rtol=1e-14)
    assert p.get_val("rho")[0] == pytest.approx(table.rho[0])  # held below 0 m
    assert_partials(p, method="cs", atol=1e-12, rtol=1e-7)


def test_last_call_kept_and_never_stale():
    """NRLMSISTable.evaluate keeps its last call's result: a repeated call returns it, a call at
    other altitudes (or the same values in another shape / dtype) evaluates afresh, and the kept
    arrays are read-only (a caller cannot corrupt them); every value equals a fresh table's."""
    h_grid = np.arange(0.0, 200.0e3 + 1.0, 2.0e3)
    args = (h_grid, 1.2 * np.exp(-h_grid / 7.5e3), 288.0 - 60.0 * np.sin(h_grid / 4.0e4) ** 2,
            "2026-01-01T00:00", 5.2, -52.8, 150.0, 150.0, 15.0)
    tab = NRLMSISTable(*args)
    a, b = np.array([1.0e3, 5.0e4, 1.5e5]), np.array([2.0e3, 6.0e4, 1.6e5])
    for h in (a, a, b, a, a.copy(), a[:2], a.astype(complex), b):
        got = tab.evaluate(h)
        ref = NRLMSISTable(*args).evaluate(h)  # a fresh table: no kept call
        for x, y in zip(got, ref):
            np.testing.assert_array_equal(x, y)
            assert not x.flags.writeable
    assert tab.evaluate(b) is tab.evaluate(b.copy())  # same altitudes: the kept result
