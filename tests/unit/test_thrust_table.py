"""Solid-motor thrust tables (components/motors) and ThrustTableComp."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.constants import G0
from lvmdo.propulsion.motors import list_motors, load_motor
from lvmdo.propulsion.thrust_table import ThrustTable
from lvmdo.propulsion.thrust_table_comp import ThrustTableComp

# (name, propellant kg, Isp s, burn time s, exit diameter m, trim s): thesis Tables 4.5/4.6
# (Vega) and 4.19/4.20 (Taurus).
THESIS = [
    ("P80FW", 87710.0, 280.0, 109.9, 1.98, 106.7),
    ("Zefiro23", 23814.0, 287.5, 77.1, 1.47, 76.0),
    ("Zefiro9", 10567.0, 295.9, 119.6, 1.23, 116.8),
    ("Castor120", 49005.2, 278.98, 84.6, 1.52, 79.5),
    ("Orion50SG", 12156.7, 286.44, 77.9, 1.21, 75.0),
    ("Orion50", 3025.0, 292.25, 75.8, 0.86, 75.6),
    ("Orion38", 770.7, 288.99, 68.6, 0.53, 67.7),
]


def test_all_motor_files_present():
    assert set(list_motors()) == {n for n, *_ in THESIS} | {"AVUM"}


@pytest.mark.parametrize("name,mp,isp,tb,de,trim", THESIS)
def test_total_impulse_matches_isp_and_propellant(name, mp, isp, tb, de, trim):
    m = load_motor(name)
    assert (m.propellant_mass, m.isp_vac, m.burn_time, m.trim_time) == (mp, isp, tb, trim)
    assert m.exit_area == pytest.approx(np.pi * de**2 / 4, rel=1e-12)
    impulse = isp * G0 * mp  # Eq. 4.9 integrated at constant Isp
    # exact piecewise-cubic integral of the interpolant ...
    assert m.table.total_impulse() == pytest.approx(impulse, rel=1e-6)
    # ... and an independent quadrature of what the component evaluates
    t = np.linspace(-1.0, tb + 1.0, 200001)
    assert np.trapezoid(m.table(t), t) == pytest.approx(impulse, rel=1e-6)
    assert np.all(m.table(t) >= 0.0)
    # tail-off trimming: the trimmed table burns slightly less than m_p
    left = m.unburned_propellant()
    assert 0.0 < left < 0.03 * mp
    assert m.trimmed_table().t_end == trim and m.trimmed_table()(trim + 1e-9) == 0.0
    assert m.trimmed_table().total_impulse() == pytest.approx(impulse - left * isp * G0, rel=1e-9)


def test_shape_honours_public_values():
    # P80FW start 2296 / max vac 2980 / avg 2100 kN (public-data.md) -> ratios to the thesis average
    m = load_motor("P80FW")
    avg = 280.0 * G0 * 87710.0 / 109.9
    assert m.table(0.5) == pytest.approx(2296.0 / 2100.0 * avg, rel=1e-9)
    assert m.table(np.linspace(0, 109.9, 5001)).max() == pytest.approx(2980.0 / 2100.0 * avg, rel=1e-9)
    # Castor 120: max ~1900 kN absolute (public-data.md)
    c = load_motor("Castor120")
    assert c.table(np.linspace(0, 84.6, 5001)).max() == pytest.approx(1.9e6, rel=1e-9)


def test_avum_constant_thrust():
    a = load_motor("AVUM")
    # Table 4.5: 2.45 kN, 0.794 kg/s printed (T/(Isp g0) = 0.79413)
    assert a.mass_flow == pytest.approx(0.794, rel=2e-4)
    assert a.exit_area == pytest.approx(np.pi * 0.3**2 / 4)


def test_c1_continuity_inside_table():
    tab = load_motor("Zefiro23").table
    for tk in tab.t[1:-1]:
        v0, d0 = tab.evaluate(tk - 1e-9)
        v1, d1 = tab.evaluate(tk + 1e-9)
        assert v1 == pytest.approx(v0, rel=1e-8) and d1 == pytest.approx(d0, rel=1e-5, abs=1e-3)
    assert tab(-1.0) == 0.0 and tab(200.0) == 0.0


def test_component_values_and_partials():
    nn = 7
    tab = load_motor("P80FW").table
    p = om.Problem()
    p.model.add_subsystem("thr", ThrustTableComp(num_nodes=nn, table=tab), promotes=["*"])
    p.setup(force_alloc_complex=True)
    t = np.array([3.0, 10.0, 20.0, 40.0, 80.0, 105.0, 108.0])
    p.set_val("time", t + 12.0)
    p.set_val("ignition_time", 12.0)
    p.run_model()
    np.testing.assert_allclose(p.get_val("thrust_vac"), tab(t), rtol=1e-14)
    assert_partials(p, method="cs", atol=1e-6, rtol=1e-9)


def test_table_validation():
    with pytest.raises(ValueError):
        ThrustTable([0.0, 1.0, 1.0], [0.0, 1.0, 0.0])
    with pytest.raises(ValueError):
        ThrustTable([0.0, 1.0], [0.0, -1.0])
