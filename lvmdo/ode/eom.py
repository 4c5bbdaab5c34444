"""Translational equation of motion in ECI, thesis Eq. 4.2 / 4.25:

    v_dot = g + (T u + D) / m

with g from GravityComp, the thrust direction u used as given (|u| = 1 is a path
constraint, Eq. 4.36) and D the drag force vector of Eq. 4.15 (omitted if include_drag
is False).
"""
import numpy as np
import openmdao.api as om

from lvmdo.numerics import scalar_to_vec, vec_diag


def acceleration(g, thrust, u, m, drag=None):
    """v_dot = g + (T u + D) / m (Eq 4.2) for (n, 3) g, u, D and (n,) T, m.

    Returns ``(v_dot, force)`` with ``force = T u + D``; the partials are dv_dot/dg = I,
    dv_dot/du = (T/m) I, dv_dot/dT = u/m, dv_dot/dm = -force/m², dv_dot/dD = I/m.
    """
    force = thrust[..., None] * u
    if drag is not None:
        force = force + drag
    return g + force / m[..., None], force


class EOMComp(om.ExplicitComponent):

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('include_drag', default=True, types=bool)

    def setup(self):
        nn = self.options['num_nodes']
        self.add_input('g', shape=(nn, 3), units='m/s**2', desc='gravitational acceleration')
        self.add_input('thrust', shape=(nn,), units='N', desc='thrust magnitude')
        self.add_input('u', val=np.tile([1.0, 0.0, 0.0], (nn, 1)), units=None,
                       desc='thrust direction (ECI)')
        self.add_input('m', val=np.ones(nn), units='kg', desc='vehicle mass')
        self.add_output('v_dot', shape=(nn, 3), units='m/s**2', desc='ECI acceleration')

        rows, cols = vec_diag(nn)
        self.declare_partials('v_dot', 'g', rows=rows, cols=cols, val=1.0)
        self.declare_partials('v_dot', 'u', rows=rows, cols=cols)
        rows, cols = scalar_to_vec(nn)
        self.declare_partials('v_dot', ['thrust', 'm'], rows=rows, cols=cols)
        if self.options['include_drag']:
            self.add_input('drag', shape=(nn, 3), units='N', desc='drag force vector')
            rows, cols = vec_diag(nn)
            self.declare_partials('v_dot', 'drag', rows=rows, cols=cols)

    def _eval(self, inputs):
        drag = inputs['drag'] if self.options['include_drag'] else None
        return acceleration(inputs['g'], inputs['thrust'], inputs['u'], inputs['m'], drag)

    def compute(self, inputs, outputs):
        outputs['v_dot'] = self._eval(inputs)[0]

    def compute_partials(self, inputs, partials):
        m = inputs['m']
        partials['v_dot', 'u'] = np.repeat(inputs['thrust'] / m, 3)
        partials['v_dot', 'thrust'] = (inputs['u'] / m[:, None]).ravel()
        partials['v_dot', 'm'] = (-self._eval(inputs)[1] / (m ** 2)[:, None]).ravel()
        if self.options['include_drag']:
            partials['v_dot', 'drag'] = np.repeat(1.0 / m, 3)
