"""check_partials (complex step as reference) for every ascent-ODE component."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.aero import DragComp, DynamicPressureComp, FlightConditionsComp
from lvmdo.atmosphere.exponential import ExponentialAtmosphereComp
from lvmdo.ode import (
    AngleOfAttackComp,
    AscentODE,
    AxialAccelComp,
    ControlNormComp,
    EarthRelativeComp,
    EOMComp,
    GravityComp,
)
from lvmdo.propulsion.thrust import PropulsionComp

NN = 5
RNG = np.random.default_rng(1234)


def _random_inputs(nn):
    """Plausible ascent states, v_rel well away from zero."""
    r = np.array([6.4e6, 3.0e5, 2.9e6]) + RNG.normal(scale=2.0e5, size=(nn, 3))
    return {
        'r': r,
        'v': np.array([-500.0, 2500.0, 300.0]) + RNG.normal(scale=300.0, size=(nn, 3)),
        'v_rel': np.array([200.0, 900.0, 100.0]) + RNG.normal(scale=200.0, size=(nn, 3)),
        'v_rel_mag': RNG.uniform(100.0, 3000.0, nn),
        'u': RNG.normal(size=(nn, 3)),
        'm': RNG.uniform(2.0e4, 3.0e5, nn),
        'g': RNG.normal(scale=5.0, size=(nn, 3)),
        'h': RNG.uniform(0.0, 8.0e4, nn),
        'rho': RNG.uniform(1e-4, 1.2, nn),
        'p': RNG.uniform(1.0, 1.0e5, nn),
        'sos': RNG.uniform(280.0, 340.0, nn),
        'q': RNG.uniform(1.0e3, 5.0e4, nn),
        'thrust': RNG.uniform(1.0e5, 5.0e6, nn),
        'thrust_vac': RNG.uniform(1.0e5, 5.0e6, nn),
        'isp': RNG.uniform(250.0, 470.0, nn),
        'exit_area': RNG.uniform(0.5, 10.0, nn),
        'cd': RNG.uniform(0.2, 1.0, nn),
        's_ref': RNG.uniform(3.0, 15.0, nn),
        'drag': RNG.normal(scale=1.0e5, size=(nn, 3)),
        'drag_mag': RNG.uniform(0.0, 2.0e5, nn),
    }


CASES = [
    (GravityComp, {'gravity': 'spherical'}),
    (GravityComp, {'gravity': 'j2'}),
    (EarthRelativeComp, {}),
    (ExponentialAtmosphereComp, {}),
    (DynamicPressureComp, {}),
    (DragComp, {}),
    (FlightConditionsComp, {}),
    (PropulsionComp, {'thrust_model': 'vacuum_fixed'}),
    (PropulsionComp, {'thrust_model': 'pressure_corrected'}),
    (EOMComp, {'include_drag': True}),
    (EOMComp, {'include_drag': False}),
    (AxialAccelComp, {'include_drag': True}),
    (AxialAccelComp, {'include_drag': False}),
    (AngleOfAttackComp, {}),
    (ControlNormComp, {}),
]


def _run(comp, nn=NN, inputs=None):
    prob = om.Problem()
    prob.model.add_subsystem('comp', comp, promotes=['*'])
    prob.setup(force_alloc_complex=True)
    vals = _random_inputs(nn) if inputs is None else inputs
    for path in prob.model.comp.get_io_metadata(iotypes='input'):
        name = path.rsplit('.', 1)[-1]  # promoted with '*': variable name
        prob.set_val(name, vals[name])
    prob.run_model()
    return prob


@pytest.mark.parametrize('cls, opts', CASES, ids=lambda x: getattr(x, '__name__', str(x)))
def test_component_partials(cls, opts):
    prob = _run(cls(num_nodes=NN, **opts))
    assert_partials(prob, method='cs', compact_print=True, atol=1e-8, rtol=1e-8)


@pytest.mark.parametrize('opts', [
    {},
    {'gravity': 'j2', 'thrust_model': 'pressure_corrected'},
    {'aero': False},
])
def test_ascent_ode_totals(opts):
    """Chain rule through the whole group against complex step."""
    nn = 4
    prob = om.Problem()
    prob.model.add_subsystem('ode', AscentODE(num_nodes=nn, **opts), promotes=['*'])
    prob.setup(force_alloc_complex=True)
    vals = _random_inputs(nn)
    wrt = ['r', 'v', 'm', 'u', 'thrust_vac', 'isp']
    if opts.get('aero', True):
        wrt += ['cd', 's_ref']
    if opts.get('thrust_model') == 'pressure_corrected':
        wrt += ['exit_area']
    for name in wrt:
        prob.set_val(name, vals[name])
    prob.run_model()
    of = ['v_dot', 'm_dot', 'h', 'v_rel', 'v_rel_mag', 'rho', 'p', 'mach', 'q', 'thrust',
          'heat_flux', 'axial_accel', 'alpha', 'q_alpha', 'u_norm', 'g']
    if opts.get('aero', True):
        of += ['drag']
    data = prob.check_totals(of=of, wrt=wrt, method='cs', out_stream=None)
    for key, val in data.items():
        ref = val['J_fd']
        scale = max(np.max(np.abs(ref)), 1e-30)
        assert np.max(np.abs(val['J_fwd'] - ref)) <= 1e-9 * scale, key


def test_liftoff_partials_finite():
    """At v_rel = 0 (lift-off) every output and partial is finite; alpha = 0."""
    nn = 3
    prob = om.Problem()
    prob.model.add_subsystem('ode', AscentODE(num_nodes=nn), promotes=['*'])
    prob.setup()
    r = np.tile([6.0e6, 1.0e6, 2.0e6], (nn, 1))
    w = prob.model.ode.options['omega_earth']
    prob.set_val('r', r)
    prob.set_val('v', np.cross([0.0, 0.0, w], r))
    prob.set_val('u', r / np.linalg.norm(r, axis=1)[:, None])
    prob.set_val('m', 3.0e5)
    prob.set_val('thrust_vac', 4.0e6)
    prob.set_val('isp', 280.0)
    prob.set_val('cd', 0.5)
    prob.set_val('s_ref', 4 * np.pi)
    prob.run_model()
    np.testing.assert_allclose(prob.get_val('v_rel'), 0.0, atol=1e-9)
    np.testing.assert_allclose(prob.get_val('alpha'), 0.0, atol=1e-12)
    totals = prob.compute_totals(of=['v_dot', 'alpha', 'q_alpha', 'mach', 'q', 'drag',
                                     'heat_flux', 'v_rel_mag', 'axial_accel'],
                                 wrt=['r', 'v', 'u', 'm'])
    for key, jac in totals.items():
        assert np.all(np.isfinite(jac)), key
