"""Mach number (Eq. 4.17) and aerothermal heat flux q_dot = q v_rel (Eq. 4.39)."""
import numpy as np
import openmdao.api as om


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
        outputs['mach'] = vm / inputs['sos']
        outputs['heat_flux'] = inputs['q'] * vm

    def compute_partials(self, inputs, partials):
        vm, sos = inputs['v_rel_mag'], inputs['sos']
        partials['mach', 'v_rel_mag'] = 1.0 / sos
        partials['mach', 'sos'] = -vm / sos ** 2
        partials['heat_flux', 'v_rel_mag'] = inputs['q']
        partials['heat_flux', 'q'] = vm
