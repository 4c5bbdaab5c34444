"""PropulsionComp against the thesis propulsion model (Sec. 4.1.1.2)."""
import numpy as np
import openmdao.api as om
import pytest

from lvmdo.constants import G0, P0_SEA_LEVEL
from lvmdo.propulsion.thrust import PropulsionComp

# Delta III 1st stage, thesis Table 4.2: Isp 301.7 s; T = Isp g0 m_p / t_b (Eqs. 4.42-4.43)
T_VAC = 301.7 * G0 * 95550.0 / 261.0
ISP = 301.7


def _run(thrust_model, p=None, exit_area=None, nn=3):
    prob = om.Problem()
    prob.model.add_subsystem('prop', PropulsionComp(num_nodes=nn, thrust_model=thrust_model),
                             promotes=['*'])
    prob.setup()
    prob.set_val('thrust_vac', T_VAC)
    prob.set_val('isp', ISP)
    if p is not None:
        prob.set_val('p', p)
        prob.set_val('exit_area', exit_area)
    prob.run_model()
    return prob


@pytest.mark.parametrize('thrust_model', ['vacuum_fixed', 'pressure_corrected'])
def test_mass_flow_is_vacuum_thrust_over_isp_g0(thrust_model):
    """Eq. 4.9 with the vacuum values; the Table 4.2 flow m_p/t_b (Eq. 4.42) is recovered."""
    kw = {'p': P0_SEA_LEVEL, 'exit_area': 2.0} if thrust_model == 'pressure_corrected' else {}
    prob = _run(thrust_model, **kw)
    np.testing.assert_allclose(prob.get_val('m_dot'), -T_VAC / (ISP * G0), rtol=1e-14)
    np.testing.assert_allclose(prob.get_val('m_dot'), -95550.0 / 261.0, rtol=1e-12)


def test_vacuum_fixed_thrust_ignores_altitude():
    prob = _run('vacuum_fixed')
    np.testing.assert_allclose(prob.get_val('thrust'), T_VAC, rtol=1e-14)


def test_pressure_corrected_sea_level_and_vacuum():
    """Eq. 4.7: T = T_vac - p_a A_e; at sea level p_a = 101325 Pa, in vacuum T = T_vac."""
    a_e = 1.7
    prob = _run('pressure_corrected', p=np.array([P0_SEA_LEVEL, 5.0e4, 0.0]), exit_area=a_e)
    np.testing.assert_allclose(prob.get_val('thrust'),
                               [T_VAC - 101325.0 * a_e, T_VAC - 5.0e4 * a_e, T_VAC], rtol=1e-14)


def test_units_conversion_of_inputs():
    prob = om.Problem()
    prob.model.add_subsystem('prop', PropulsionComp(num_nodes=1), promotes=['*'])
    prob.setup()
    prob.set_val('thrust_vac', 1000.0, units='kN')
    prob.set_val('isp', 300.0, units='s')
    prob.run_model()
    np.testing.assert_allclose(prob.get_val('m_dot', units='kg/s'), -1.0e6 / (300.0 * G0))
