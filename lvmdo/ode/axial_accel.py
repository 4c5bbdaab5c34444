"""Axial (non-gravitational) acceleration, thesis Eq. 4.38: a = (T - D) / m,
with D the drag magnitude (omitted if include_drag is False)."""
import numpy as np
import openmdao.api as om


class AxialAccelComp(om.ExplicitComponent):

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('include_drag', default=True, types=bool)

    def setup(self):
        nn = self.options['num_nodes']
        ar = np.arange(nn)
        self.add_input('thrust', shape=(nn,), units='N', desc='thrust magnitude')
        self.add_input('m', val=np.ones(nn), units='kg', desc='vehicle mass')
        self.add_output('axial_accel', shape=(nn,), units='m/s**2', desc='axial acceleration')
        self.declare_partials('axial_accel', ['thrust', 'm'], rows=ar, cols=ar)
        if self.options['include_drag']:
            self.add_input('drag_mag', shape=(nn,), units='N', desc='drag magnitude')
            self.declare_partials('axial_accel', 'drag_mag', rows=ar, cols=ar)

    def _net(self, inputs):
        if self.options['include_drag']:
            return inputs['thrust'] - inputs['drag_mag']
        return inputs['thrust']

    def compute(self, inputs, outputs):
        outputs['axial_accel'] = self._net(inputs) / inputs['m']

    def compute_partials(self, inputs, partials):
        m = inputs['m']
        partials['axial_accel', 'thrust'] = 1.0 / m
        partials['axial_accel', 'm'] = -self._net(inputs) / m ** 2
        if self.options['include_drag']:
            partials['axial_accel', 'drag_mag'] = -1.0 / m
