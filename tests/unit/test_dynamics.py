"""The numpy equations of motion (guess and re-simulation) agree with the OpenMDAO ODE."""
import numpy as np
import openmdao.api as om
import pytest

from lvmdo.constants import G0, MU_EARTH, OMEGA_EARTH, R_EQUATOR
from lvmdo.ode.ascent_ode import AscentODE
from lvmdo.ode.fused import AscentModel
from lvmdo.study.schema import EnvironmentSpec
from lvmdo.trajectory.dynamics import PhaseForces, density_function, pressure_function, state_derivative


@pytest.mark.parametrize("atmosphere", ["exponential", "us76"])
@pytest.mark.parametrize("pressure_corrected", [False, True])
def test_numpy_rhs_matches_ode_and_hand_formula(atmosphere, pressure_corrected):
    rng = np.random.default_rng(3)
    nn = 4
    # states spread from 2 km to 120 km altitude with Earth-relative speeds of a few km/s
    r = rng.normal(size=(nn, 3))
    r = r / np.linalg.norm(r, axis=1, keepdims=True) * (R_EQUATOR + np.array([2e3, 15e3, 60e3, 120e3]))[:, None]
    v = np.cross([0, 0, OMEGA_EARTH], r) + rng.normal(scale=1500.0, size=(nn, 3))
    u = rng.normal(size=(nn, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    m = np.array([2e5, 1.5e5, 8e4, 3e4])
    thrust, isp, area, cd, s_ref = 4.8e6, 290.0, 3.2, 0.5, 4 * np.pi
    env = EnvironmentSpec(atmosphere=atmosphere)
    model = dict(atmosphere=atmosphere, thrust_model="pressure_corrected" if pressure_corrected else "vacuum_fixed")
    p = om.Problem(reports=None)
    p.model.add_subsystem("ode", AscentODE(num_nodes=nn, **model), promotes=["*"])
    p.setup()
    for name, val in dict(r=r, v=v, u=u, m=m, thrust_vac=np.full(nn, thrust), isp=np.full(nn, isp), cd=np.full(nn, cd),
                          s_ref=np.full(nn, s_ref)).items():
        p.set_val(name, val)
    if pressure_corrected:
        p.set_val("exit_area", np.full(nn, area))
    p.run_model()
    forces = PhaseForces(AscentModel(**model), thrust, thrust / (isp * G0), isp, area, cd, s_ref)
    rho_f, p_f = density_function(env), pressure_function(env)
    for k in range(nn):
        _, vdot, mdot = state_derivative(r[k], v[k], m[k], u[k], forces)
        # the guess / re-simulation right-hand side is the ODE's (same functions, one node)
        np.testing.assert_allclose(vdot, p.get_val("v_dot")[k], rtol=1e-13, atol=1e-12)
        assert mdot == pytest.approx(-thrust / (isp * G0), rel=1e-14)
        # and an independent hand evaluation of Eqs 4.2, 4.7, 4.15, 4.16, 4.21
        h = np.linalg.norm(r[k]) - R_EQUATOR
        v_rel = v[k] - np.cross([0.0, 0.0, OMEGA_EARTH], r[k])
        t_act = thrust - (p_f(h) * area if pressure_corrected else 0.0)
        drag = -0.5 * rho_f(h) * cd * s_ref * np.linalg.norm(v_rel) * v_rel
        ref = -MU_EARTH * r[k] / np.linalg.norm(r[k]) ** 3 + (t_act * u[k] + drag) / m[k]
        np.testing.assert_allclose(vdot, ref, rtol=1e-11, atol=1e-10)


def test_scalar_atmosphere_calls_share_one_evaluation():
    """ρ(h), p(h), a(h) for a scalar h share one evaluation of the US76 model (dynamics'
    last-call cache, used by the guess and the re-simulation): every scalar value equals the
    model's vectorised value at that h, also when h alternates (the cache must not go stale)."""
    from lvmdo.atmosphere.us76 import us76
    from lvmdo.trajectory.dynamics import sos_function

    env = EnvironmentSpec(atmosphere="us76")
    rho, p, a = density_function(env), pressure_function(env), sos_function(env)
    hs = np.array([0.0, 11.0e3, 11.0e3, 47.5e3, 0.0, 86.0e3])
    ref = us76(hs)
    got = np.array([[rho(float(h)), p(float(h)), a(float(h))] for h in hs])
    assert got == pytest.approx(np.stack([ref[0], ref[1], ref[3]], axis=1), rel=1e-15)
    assert rho(hs) == pytest.approx(ref[0], rel=1e-15)  # arrays bypass the cache
