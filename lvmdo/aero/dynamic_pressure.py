"""Dynamic pressure q = 1/2 rho v_rel^2 (thesis Eq. 4.37)."""
import numpy as np
import openmdao.api as om


def dynamic_pressure(rho, vm):
    """(q, dq/drho, dq/d|v_rel|) with q = rho |v_rel|^2 / 2 (Eq 4.37)."""
    return 0.5 * rho * vm ** 2, 0.5 * vm ** 2, rho * vm


class DynamicPressureComp(om.ExplicitComponent):

    def initialize(self):
        self.options.declare('num_nodes', types=int)

    def setup(self):
        nn = self.options['num_nodes']
        ar = np.arange(nn)
        self.add_input('rho', shape=(nn,), units='kg/m**3', desc='air density')
        self.add_input('v_rel_mag', shape=(nn,), units='m/s', desc='air-relative speed')
        self.add_output('q', shape=(nn,), units='Pa', desc='dynamic pressure')
        self.declare_partials('q', ['rho', 'v_rel_mag'], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        outputs['q'] = dynamic_pressure(inputs['rho'], inputs['v_rel_mag'])[0]

    def compute_partials(self, inputs, partials):
        _, partials['q', 'rho'], partials['q', 'v_rel_mag'] = dynamic_pressure(inputs['rho'], inputs['v_rel_mag'])
