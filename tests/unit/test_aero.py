"""Aerodynamics, atmosphere and angle-of-attack components against hand values."""
import numpy as np
import openmdao.api as om
import pytest

from lvmdo.aero import DragComp, DynamicPressureComp
from lvmdo.atmosphere.exponential import ExponentialAtmosphereComp
from lvmdo.ode import AngleOfAttackComp


def _run(comp, **vals):
    prob = om.Problem()
    prob.model.add_subsystem('c', comp, promotes=['*'])
    prob.setup()
    for k, v in vals.items():
        prob.set_val(k, v)
    prob.run_model()
    return prob


def test_exponential_atmosphere_eq_4_41():
    h = np.array([0.0, 7200.0, 50.0e3])
    prob = _run(ExponentialAtmosphereComp(num_nodes=3), h=h)
    np.testing.assert_allclose(prob.get_val('rho'), 1.225 * np.exp(-h / 7200.0), rtol=1e-14)
    np.testing.assert_allclose(prob.get_val('rho')[1], 1.225 / np.e, rtol=1e-14)
    np.testing.assert_allclose(prob.get_val('p')[0], 101325.0, rtol=1e-14)
    np.testing.assert_allclose(prob.get_val('T'), 288.15)
    np.testing.assert_allclose(prob.get_val('sos'), 340.294, rtol=1e-5)  # US76 sea-level a


def test_drag_opposes_relative_velocity():
    v_rel = np.array([[300.0, -400.0, 0.0]])
    prob = _run(DragComp(num_nodes=1), rho=0.5, v_rel=v_rel, v_rel_mag=500.0, cd=0.5,
                s_ref=4 * np.pi)
    mag = 0.5 * 0.5 * 500.0 ** 2 * 0.5 * 4 * np.pi
    np.testing.assert_allclose(prob.get_val('drag')[0], -mag * v_rel[0] / 500.0, rtol=1e-14)
    np.testing.assert_allclose(prob.get_val('drag_mag'), mag, rtol=1e-14)


def test_dynamic_pressure():
    prob = _run(DynamicPressureComp(num_nodes=1), rho=1.225, v_rel_mag=100.0)
    np.testing.assert_allclose(prob.get_val('q'), 6125.0)


@pytest.mark.parametrize('u, v_rel, alpha', [
    ([1.0, 0.0, 0.0], [250.0, 0.0, 0.0], 0.0),
    ([0.0, 1.0, 0.0], [250.0, 0.0, 0.0], np.pi / 2),
    ([-1.0, 0.0, 0.0], [250.0, 0.0, 0.0], np.pi),
    ([np.cos(0.1), np.sin(0.1), 0.0], [0.0, 0.0, 0.0], 0.0),  # lift-off: defined as 0
    ([2.0 * np.cos(0.1), 2.0 * np.sin(0.1), 0.0], [800.0, 0.0, 0.0], 0.1),  # |u| != 1
])
def test_angle_of_attack(u, v_rel, alpha):
    prob = _run(AngleOfAttackComp(num_nodes=1), u=u, v_rel=v_rel, q=2.0e4)
    np.testing.assert_allclose(prob.get_val('alpha'), alpha, atol=1e-5)
    np.testing.assert_allclose(prob.get_val('q_alpha'), 2.0e4 * alpha, atol=1e-1)
