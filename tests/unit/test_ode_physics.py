"""Independent physics checks of AscentODE against hand computation (thesis Sec. 4.1.1).

Delta III data, thesis Table 4.2 (from Rao et al., 2010):
  booster (x9): m_p = 17010 kg, m_s = 2280 kg, Isp = 283.3 s, t_b = 75.2 s
  1st stage:    m_p = 95550 kg, m_s = 8830 kg, Isp = 301.7 s, t_b = 261 s
  2nd stage:    m_p = 16820 kg, m_s = 2480 kg, Isp = 467.2 s, t_b = 700 s (max)
  payload 4164 kg
Lift-off mass (Eq. 4.52): 9*19290 + 104380 + 19300 + 4164 = 301454 kg.
Thrust per motor from Eqs. 4.42-4.43, T = Isp g0 m_p / t_b: booster 628425 N,
1st stage 1083144 N (GPOPS-II rounds these to 628500 N and 1083100 N).
Launch site (Eqs. 4.59-4.60): r0 = 6378137 [cos 28.5deg, 0, sin 28.5deg], v0 = omega_e k x r0.
"""
import numpy as np
import openmdao.api as om
import pytest

from lvmdo.constants import G0, J2_EARTH, MU_EARTH, OMEGA_EARTH, R_EQUATOR
from lvmdo.ode import AscentODE, GravityComp

BOOSTER = dict(mp=17010.0, ms=2280.0, isp=283.3, tb=75.2)
STAGE1 = dict(mp=95550.0, ms=8830.0, isp=301.7, tb=261.0)
STAGE2 = dict(mp=16820.0, ms=2480.0, isp=467.2, tb=700.0)
M_PAYLOAD = 4164.0


def _thrust(motor):
    return motor['isp'] * G0 * motor['mp'] / motor['tb']


def _liftoff_state():
    lat = np.radians(28.5)
    r0 = 6378137.0 * np.array([np.cos(lat), 0.0, np.sin(lat)])
    v0 = np.cross([0.0, 0.0, OMEGA_EARTH], r0)
    return r0, v0


def _ode(nn, **opts):
    prob = om.Problem()
    prob.model.add_subsystem('ode', AscentODE(num_nodes=nn, **opts), promotes=['*'])
    prob.setup()
    return prob


def test_delta3_liftoff_state():
    m0 = (9 * (BOOSTER['mp'] + BOOSTER['ms']) + STAGE1['mp'] + STAGE1['ms']
          + STAGE2['mp'] + STAGE2['ms'] + M_PAYLOAD)
    assert m0 == pytest.approx(301454.0)
    thrust = 6 * _thrust(BOOSTER) + _thrust(STAGE1)                      # Eq. 4.44
    mdot = 6 * BOOSTER['mp'] / BOOSTER['tb'] + STAGE1['mp'] / STAGE1['tb']  # Eq. 4.45
    isp_eff = thrust / (mdot * G0)
    r0, v0 = _liftoff_state()
    u = r0 / np.linalg.norm(r0)  # vertical

    prob = _ode(2)
    prob.set_val('r', np.tile(r0, (2, 1)))
    prob.set_val('v', np.tile(v0, (2, 1)))
    prob.set_val('m', m0)
    prob.set_val('u', np.tile(u, (2, 1)))
    prob.set_val('thrust_vac', thrust)
    prob.set_val('isp', isp_eff)
    prob.set_val('cd', 0.5)             # Sec. 4.2.3
    prob.set_val('s_ref', 4.0 * np.pi)  # Sec. 4.2.3: 4 m fairing diameter
    prob.run_model()

    g = -MU_EARTH * r0 / np.linalg.norm(r0) ** 3                          # Eq. 4.21
    expected = g + thrust * u / m0                                       # Eq. 4.2, D = 0
    np.testing.assert_allclose(prob.get_val('h'), 0.0, atol=1e-6)
    np.testing.assert_allclose(prob.get_val('v_rel'), 0.0, atol=1e-9)
    np.testing.assert_allclose(prob.get_val('q'), 0.0, atol=1e-12)
    np.testing.assert_allclose(prob.get_val('drag'), 0.0, atol=1e-9)
    np.testing.assert_allclose(prob.get_val('rho'), 1.225)
    np.testing.assert_allclose(prob.get_val('v_dot')[0], expected, rtol=1e-12)
    np.testing.assert_allclose(prob.get_val('m_dot'), -mdot, rtol=1e-12)
    np.testing.assert_allclose(prob.get_val('axial_accel'), thrust / m0, rtol=1e-12)
    np.testing.assert_allclose(prob.get_val('u_norm'), 1.0, rtol=1e-14)
    np.testing.assert_allclose(prob.get_val('alpha'), 0.0, atol=1e-12)
    # thrust-to-weight about 1.64 off the pad: ~6.3 m/s**2 net upward (inertial)
    assert 6.0 < np.dot(prob.get_val('v_dot')[0], u) < 6.6


def test_inflight_state_by_hand():
    """A climbing state at 10 km altitude: drag, q, Mach, heat flux, alpha, axial accel."""
    r = (R_EQUATOR + 1.0e4) * np.array([0.6, 0.0, 0.8])
    w = np.array([0.0, 0.0, OMEGA_EARTH])
    v_rel = np.array([300.0, 150.0, 400.0])
    v = v_rel + np.cross(w, r)
    u = np.array([0.5, 0.3, 0.8])
    u = u / np.linalg.norm(u)
    m, thrust_vac, isp, cd, s, a_e = 2.0e5, 4.0e6, 290.0, 0.5, 4.0 * np.pi, 3.0

    prob = _ode(1, thrust_model='pressure_corrected')
    for name, val in dict(r=r, v=v, u=u, m=m, thrust_vac=thrust_vac, isp=isp, cd=cd,
                          s_ref=s, exit_area=a_e).items():
        prob.set_val(name, val)
    prob.run_model()

    rho = 1.225 * np.exp(-1.0e4 / 7200.0)
    p = 101325.0 * np.exp(-1.0e4 / 7200.0)
    vm = np.linalg.norm(v_rel)
    q = 0.5 * rho * vm ** 2
    drag = -0.5 * rho * s * cd * vm * v_rel                       # Eq. 4.15
    thrust = thrust_vac - p * a_e                                 # Eq. 4.7
    g = -MU_EARTH * r / np.linalg.norm(r) ** 3
    alpha = np.arccos(np.dot(u, v_rel) / vm)
    sos = np.sqrt(1.4 * 287.05287 * 288.15)

    np.testing.assert_allclose(prob.get_val('h'), 1.0e4, rtol=1e-9)
    np.testing.assert_allclose(prob.get_val('v_rel')[0], v_rel, rtol=1e-9)
    np.testing.assert_allclose(prob.get_val('q'), q, rtol=1e-9)
    np.testing.assert_allclose(prob.get_val('drag')[0], drag, rtol=1e-9)
    np.testing.assert_allclose(prob.get_val('thrust'), thrust, rtol=1e-12)
    np.testing.assert_allclose(prob.get_val('v_dot')[0], g + (thrust * u + drag) / m, rtol=1e-9)
    np.testing.assert_allclose(prob.get_val('m_dot'), -thrust_vac / (isp * G0), rtol=1e-12)
    np.testing.assert_allclose(prob.get_val('mach'), vm / sos, rtol=1e-9)
    np.testing.assert_allclose(prob.get_val('heat_flux'), 0.5 * rho * vm ** 3, rtol=1e-9)  # Eq. 4.39
    np.testing.assert_allclose(prob.get_val('axial_accel'),
                               (thrust - np.linalg.norm(drag)) / m, rtol=1e-9)           # Eq. 4.38
    # regularisation eps = 1e-3 m/s shifts alpha by ~eps/|v_rel| = 2e-6 rad here
    np.testing.assert_allclose(prob.get_val('alpha'), alpha, atol=1e-5)
    np.testing.assert_allclose(prob.get_val('q_alpha'), q * alpha, rtol=1e-4)


def test_no_aero_has_no_drag():
    r0, v0 = _liftoff_state()
    prob = _ode(1, aero=False)
    prob.set_val('r', r0 * 1.1)
    prob.set_val('v', v0 + [100.0, 7000.0, 0.0])
    prob.set_val('u', [0.0, 1.0, 0.0])
    prob.set_val('m', 1.0e4)
    prob.set_val('thrust_vac', 1.1e5)
    prob.set_val('isp', 467.2)
    prob.run_model()
    g = -MU_EARTH * r0 * 1.1 / np.linalg.norm(r0 * 1.1) ** 3
    np.testing.assert_allclose(prob.get_val('v_dot')[0], g + [0.0, 11.0, 0.0], rtol=1e-12)
    with pytest.raises(KeyError):
        prob.get_val('drag')


@pytest.mark.parametrize('pos, expected', [
    # standard J2 results: equator -mu/Re^2 (1 + 3/2 J2), pole -mu/Re^2 (1 - 3 J2)
    ([R_EQUATOR, 0.0, 0.0], [-(1 + 1.5 * J2_EARTH), 0.0, 0.0]),
    ([0.0, 0.0, R_EQUATOR], [0.0, 0.0, -(1 - 3.0 * J2_EARTH)]),
])
def test_j2_gravity_equator_and_pole(pos, expected):
    prob = om.Problem()
    prob.model.add_subsystem('g', GravityComp(num_nodes=1, gravity='j2'), promotes=['*'])
    prob.setup()
    prob.set_val('r', pos)
    prob.run_model()
    np.testing.assert_allclose(prob.get_val('g')[0],
                               np.array(expected) * MU_EARTH / R_EQUATOR ** 2, rtol=1e-12, atol=1e-12)
