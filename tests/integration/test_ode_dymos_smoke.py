"""Smoke test: AscentODE inside a Dymos Radau phase, run_model and simulate().

10 s of Delta III phase-1 flight (thesis Table 4.2, Eqs. 4.44-4.45, 4.59-4.60), thrust
fixed along the local vertical; no optimisation.
"""
import dymos as dm
import numpy as np
import openmdao.api as om

from lvmdo.constants import G0, OMEGA_EARTH
from lvmdo.ode import AscentODE

M0 = 301454.0
THRUST = 6 * 283.3 * G0 * 17010.0 / 75.2 + 301.7 * G0 * 95550.0 / 261.0
MDOT = 6 * 17010.0 / 75.2 + 95550.0 / 261.0


def test_radau_phase_run_model_and_simulate():
    lat = np.radians(28.5)
    r0 = 6378137.0 * np.array([np.cos(lat), 0.0, np.sin(lat)])
    v0 = np.cross([0.0, 0.0, OMEGA_EARTH], r0)
    up = r0 / np.linalg.norm(r0)

    prob = om.Problem()
    phase = dm.Phase(ode_class=AscentODE,
                     transcription=dm.Radau(num_segments=5, order=3, compressed=True))
    phase.set_time_options(fix_initial=True, fix_duration=True, units='s')
    phase.add_state('r', rate_source='v', units='m', shape=(3,), fix_initial=True)
    phase.add_state('v', rate_source='v_dot', units='m/s', shape=(3,), fix_initial=True)
    phase.add_state('m', rate_source='m_dot', units='kg', fix_initial=True)
    phase.add_control('u', units=None, shape=(3,), opt=False)
    for name, units in [('thrust_vac', 'N'), ('isp', 's'), ('cd', None), ('s_ref', 'm**2')]:
        phase.add_parameter(name, units=units, opt=False, static_target=False)
    phase.add_timeseries_output(['h', 'q', 'mach', 'alpha', 'axial_accel'])
    traj = dm.Trajectory()
    traj.add_phase('lift_off', phase)
    prob.model.add_subsystem('traj', traj)
    prob.setup()

    phase.set_time_val(initial=0.0, duration=10.0)
    phase.set_state_val('r', [r0, r0 + 300.0 * up])
    phase.set_state_val('v', [v0, v0 + 60.0 * up])
    phase.set_state_val('m', [M0, M0 - 10.0 * MDOT])
    phase.set_control_val('u', [up, up])
    phase.set_parameter_val('thrust_vac', THRUST)
    phase.set_parameter_val('isp', THRUST / (MDOT * G0))
    phase.set_parameter_val('cd', 0.5)
    phase.set_parameter_val('s_ref', 4.0 * np.pi)
    prob.run_model()

    sim = traj.simulate(times_per_seg=10)
    t = sim.get_val('traj.lift_off.timeseries.time')[:, 0]
    h = sim.get_val('traj.lift_off.timeseries.h')[:, 0]
    m = sim.get_val('traj.lift_off.timeseries.m')[:, 0]
    assert np.all(np.isfinite(h))
    np.testing.assert_allclose(t[-1], 10.0)
    np.testing.assert_allclose(m[-1], M0 - 10.0 * MDOT, rtol=1e-8)
    # constant-acceleration estimate of the climb, 1/2 a t^2 with a ~ T/m0 - g ~ 6.3 m/s**2
    assert 250.0 < h[-1] < 400.0
    assert np.all(np.diff(h) > -1e-6)

    # independent integration of Eqs. 4.1, 4.2, 4.9 with scipy, hand-written right-hand side
    from scipy.integrate import solve_ivp

    from lvmdo.constants import MU_EARTH

    def rhs(_t, y):
        r, v, mass = y[:3], y[3:6], y[6]
        v_rel = v - np.cross([0.0, 0.0, OMEGA_EARTH], r)
        rho = 1.225 * np.exp(-(np.linalg.norm(r) - 6378137.0) / 7200.0)
        drag = -0.5 * rho * 4.0 * np.pi * 0.5 * np.linalg.norm(v_rel) * v_rel
        a = -MU_EARTH * r / np.linalg.norm(r) ** 3 + (THRUST * up + drag) / mass
        return np.concatenate([v, a, [-MDOT]])

    ref = solve_ivp(rhs, (0.0, 10.0), np.concatenate([r0, v0, [M0]]), rtol=1e-11, atol=1e-6)
    r_sim = sim.get_val('traj.lift_off.timeseries.r')[-1]
    v_sim = sim.get_val('traj.lift_off.timeseries.v')[-1]
    np.testing.assert_allclose(r_sim, ref.y[:3, -1], atol=1e-3)
    np.testing.assert_allclose(v_sim, ref.y[3:6, -1], atol=1e-4)
