"""Mach number (Eq. 4.17) and aerothermal heat flux q_dot = q v_rel (Eq. 4.39)."""
import numpy as np
import openmdao.api as om


def mach_number(vm, sos):
    """(M, dM/d|v_rel|, dM/da) with M = |v_rel| / a (Eq 4.17)."""
    return vm / sos, 1.0 / sos, -vm / sos ** 2


def heat_flux(q, vm):
    """(q_dot, dq_dot/dq, dq_dot/d|v_rel|) with q_dot = q |v_rel| (Eq 4.39)."""
    return q * vm, vm, q


class FlightConditionsComp(om.ExplicitComponent):

    def initialize(self):
        self.options.declare('num_nodes', types=int)

    def setup(self):
        nn = self.options['num_nodes']
        ar = np.arange(nn)
        self.add_input('v_rel_mag', shape=(nn,), units='m/s', desc='air-relative speed')
        self.add_input('sos', val=np.ones(nn), units='m/s', desc='speed of sound')
        self.add_input('q', shape=(nn,), units='Pa', desc='dynamic pressure')
        self.add_output('mach', shape=(nn,), units=None, desc='Mach number')
        self.add_output('heat_flux', shape=(nn,), units='W/m**2', desc='aerothermal heat flux')
        self.declare_partials('mach', ['v_rel_mag', 'sos'], rows=ar, cols=ar)
        self.declare_partials('heat_flux', ['v_rel_mag', 'q'], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        vm = inputs['v_rel_mag']
        outputs['mach'] = mach_number(vm, inputs['sos'])[0]
        outputs['heat_flux'] = heat_flux(inputs['q'], vm)[0]

    def compute_partials(self, inputs, partials):
        vm = inputs['v_rel_mag']
        _, partials['mach', 'v_rel_mag'], partials['mach', 'sos'] = mach_number(vm, inputs['sos'])
        _, partials['heat_flux', 'q'], partials['heat_flux', 'v_rel_mag'] = heat_flux(inputs['q'], vm)
