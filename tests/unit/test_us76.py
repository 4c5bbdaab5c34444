"""Tests for the US Standard Atmosphere 1976 model (lvmdo.atmosphere.us76).

Reference values: U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562): layer-base values of
its Table 4, geometric-altitude values of its Table I, and the USSA76 densities reproduced in
Curtis, *Orbital Mechanics for Engineering Students* (atmosphere table, 4 digits).
"""
import warnings

import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.atmosphere import US76AtmosphereComp, make_atmosphere
from lvmdo.atmosphere import us76 as m
from lvmdo.constants import G0, R0_US76

warnings.filterwarnings("ignore", category=DeprecationWarning)


def _geometric(h_geopot):
    return R0_US76 * h_geopot / (R0_US76 - h_geopot)


# ---------------------------------------------------------------- below 86 km (exact)
@pytest.mark.parametrize(
    "h_gp, t_m, p",
    [(0.0, 288.15, 101325.0), (11e3, 216.65, 22632.06), (20e3, 216.65, 5474.889),
     (32e3, 228.65, 868.0187), (47e3, 270.65, 110.9063), (51e3, 270.65, 66.93887),
     (71e3, 214.65, 3.956420)],
)
def test_layer_bases_table4(h_gp, t_m, p):
    # Standard Table 4 (geopotential layer bases).  Our p_b agree to < 1e-5 relative (the
    # residual ~5e-6 is the standard's own rounding of g0 M0 / R*); T_M is exact.
    rho, pp, t, sos = m.us76_reference(_geometric(h_gp))
    assert t == pytest.approx(t_m, abs=1e-9)  # M/M0 = 1 below 80 km: T = T_M
    assert pp == pytest.approx(p, rel=1e-5)
    assert rho == pytest.approx(p / (287.05287 * t_m), rel=1e-5)
    assert sos == pytest.approx(np.sqrt(1.4 * 287.05287 * t_m), rel=1e-12)


@pytest.mark.parametrize(
    "z_km, t, p, rho",
    [(0.0, 288.150, 1.01325e5, 1.2250), (11.0, 216.774, 2.2700e4, 3.6480e-1),
     (20.0, 216.650, 5.5293e3, 8.8910e-2), (32.0, 228.490, 8.8906e2, 1.3555e-2),
     (51.0, 270.650, 7.0458e1, 9.0690e-4), (86.0, 186.87, 3.7338e-1, 6.958e-6)],
)
def test_geometric_altitudes_table1(z_km, t, p, rho):
    # Standard Table I (geometric altitude), 5 significant figures (T to 0.001 K / 0.01 K).
    r_, p_, t_, _ = m.us76(z_km * 1e3)
    assert t_ == pytest.approx(t, abs=6e-3)
    assert p_ == pytest.approx(p, rel=3e-5)
    assert r_ == pytest.approx(rho, rel=1e-4)


def test_kinetic_temperature_86km():
    # T(86 km) = 186.8673 K (kinetic) while T_M = 186.946 K: M/M0 = 0.999579 (Table 8).
    t, _, _, t_m = m._lower(np.array(86e3))
    assert t == pytest.approx(186.8673, abs=2e-4)
    assert t_m == pytest.approx(186.946, abs=1e-3)


@pytest.mark.parametrize(
    "z_km, rho",
    [(25, 4.008e-2), (30, 1.841e-2), (40, 3.996e-3), (50, 1.027e-3), (60, 3.097e-4),
     (70, 8.283e-5), (80, 1.846e-5)],
)
def test_densities_curtis_ussa76(z_km, rho):
    # USSA76 densities as tabulated by Curtis (4 significant figures): rounding <= 5e-4 rel.
    assert m.us76(z_km * 1e3)[0] == pytest.approx(rho, rel=6e-4)


# ---------------------------------------------------------------- above 86 km
@pytest.mark.parametrize(
    "z_km, rho, t",
    [(100, 5.604e-7, 195.08), (150, 2.076e-9, 634.39), (200, 2.541e-10, 854.56),
     (300, 1.916e-11, 976.01), (500, 5.215e-13, 999.24), (1000, 3.561e-15, 1000.0)],
)
def test_upper_table1_values(z_km, rho, t):
    # Standard Table I: rho (4 digits) and kinetic T (0.01 K).  T is computed from the
    # standard's defining equations, rho is interpolated through the published table.
    r_, _, t_, _ = m.us76(z_km * 1e3)
    assert t_ == pytest.approx(t, abs=6e-3)
    assert r_ == pytest.approx(rho, rel=1e-5)


@pytest.mark.parametrize(
    "z_km, t", [(91, 186.8673), (110, 240.0), (120, 360.0), (130, 469.27), (400, 995.83)]
)
def test_upper_temperature_segments(z_km, t):
    # segment joints of the standard (91, 110, 120 km) and Table I values at 130, 400 km
    assert m._upper_temperature(z_km * 1e3) == pytest.approx(t, abs=6e-3)


def test_upper_hydrostatic_consistency_between_knots():
    # p and rho are splined independently through the table; between the knots they must
    # still satisfy dp/dz = -rho g.  Honest bound of this interpolation: 2 % on 86-900 km
    # (typically < 0.5 %; the largest deviations are near 100-110 km and above 900 km).
    z = np.linspace(86.5e3, 900e3, 1500)
    rho, p, _, _, _, dp, _, _ = m.us76_with_derivatives(z)
    g = G0 * (R0_US76 / (R0_US76 + z)) ** 2
    rel = dp / (-rho * g) - 1.0
    assert np.max(np.abs(rel)) < 0.02
    assert np.median(np.abs(rel)) < 0.005


def test_thesis_extrapolation_would_be_far_off():
    # Sec. 4.1.1.5's "p logarithmic above 86 km" with the 86-km scale height underestimates
    # p(150 km) by ~100x: documents why the published table is used instead.
    s_p, _ = m._upper_splines()
    p_extrap = 3.7338e-1 * np.exp(float(s_p(86e3, 1)) * 64e3)
    assert m.us76(150e3)[1] / p_extrap > 50.0


# ---------------------------------------------------------------- smooth interpolant
def test_smooth_interpolant_close_to_reference():
    z = np.linspace(0.0, 1000e3, 40001)
    ref = np.array(m.us76_reference(z))
    smooth = np.array(m.us76(z))
    err = np.abs(smooth / ref - 1.0)
    assert err.max() < 1e-3  # worst case right at a layer kink (11 km: ~3e-4)
    kinks = [_geometric(hb) for hb in m._H_BASE] + [80e3, 86e3, 91e3, 110e3, 120e3]
    far = np.all(np.abs(z[:, None] - np.array(kinks)[None, :]) > 1000.0, axis=1)
    assert err[:, far].max() < 1e-6


@pytest.mark.parametrize("zb", [_geometric(11e3), _geometric(20e3), 86e3, 110e3])
def test_derivatives_continuous_across_layer_boundaries(zb):
    # C1 across the standard's kinks (where the standard's own dT/dz jumps, e.g. by
    # 6.5 K/km at 11 km): derivatives 2 micrometres apart agree to 1e-6 relative
    lo = np.array(m.us76_with_derivatives(zb - 1e-6)[4:])
    hi = np.array(m.us76_with_derivatives(zb + 1e-6)[4:])
    assert np.all(np.abs(hi - lo) <= 1e-6 * np.abs(lo))


def test_outside_range():
    vals = m.us76_with_derivatives(np.array([-500.0, 0.0, 1100e3, 1000e3]))
    rho, p, t, sos, drho, dp, dt, dsos = vals
    assert rho[0] == rho[1] == pytest.approx(1.225, rel=1e-6) and drho[0] == 0.0
    assert dp[0] == 0.0 and dt[0] == 0.0 and dsos[0] == 0.0
    assert 0.0 < rho[2] < rho[3] and 0.0 < p[2] < p[3]
    assert t[2] == pytest.approx(1000.0, abs=0.1)


# ---------------------------------------------------------------- component
def test_component_values_and_partials():
    nn = 5
    prob = om.Problem()
    prob.model.add_subsystem("atm", US76AtmosphereComp(num_nodes=nn), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    h = np.array([1.0e3, 11.3e3, 47.2e3, 123.4e3, 612.0e3])
    prob.set_val("h", h)
    prob.run_model()
    np.testing.assert_allclose(prob.get_val("rho"), m.us76(h)[0], rtol=1e-14)
    assert_partials(prob, method="cs", atol=1e-10, rtol=1e-6)
    assert_partials(prob, method="fd", form="central", step=1e-2, atol=1e-8, rtol=1e-5)


def test_component_units_interface_and_factory():
    prob = om.Problem()
    prob.model.add_subsystem("atm", make_atmosphere("us76", 2), promotes=["*"])
    prob.setup()
    prob.set_val("h", [10.0, 30.0], units="km")
    prob.run_model()
    assert prob.get_val("p", units="kPa")[0] == pytest.approx(26.4999, rel=1e-4)  # Table I
    assert prob.get_val("sos")[1] == pytest.approx(301.71, abs=0.01)  # Table I, 30 km
    meta = prob.model.atm.get_io_metadata(("input", "output"))
    units = {k.split(".")[-1]: v["units"] for k, v in meta.items()}
    assert units == {"h": "m", "rho": "kg/m**3", "p": "Pa", "T": "degK", "sos": "m/s"}  # K
    with pytest.raises(ValueError):
        make_atmosphere("msis", 2)
