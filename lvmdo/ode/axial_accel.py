"""Axial (non-gravitational) acceleration, thesis Eq. 4.38: a = (T - D) / m,
with D the drag magnitude (omitted if include_drag is False)."""
import numpy as np
import openmdao.api as om


def axial_acceleration(thrust, m, drag_mag=None):
    """``(a, da/dT, da/dm, da/d|D|)`` with a = (T - |D|) / m (Eq 4.38)."""
    net = thrust if drag_mag is None else thrust - drag_mag
    return net / m, 1.0 / m, -net / m ** 2, -1.0 / m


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

    def _eval(self, inputs):
        drag = inputs['drag_mag'] if self.options['include_drag'] else None
        return axial_acceleration(inputs['thrust'], inputs['m'], drag)

    def compute(self, inputs, outputs):
        outputs['axial_accel'] = self._eval(inputs)[0]

    def compute_partials(self, inputs, partials):
        _, partials['axial_accel', 'thrust'], partials['axial_accel', 'm'], d_drag = self._eval(inputs)
        if self.options['include_drag']:
            partials['axial_accel', 'drag_mag'] = d_drag
