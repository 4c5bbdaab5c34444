"""Norm of the thrust-direction control, for the path constraint |u| = 1 (Eq. 4.36)."""
import numpy as np
import openmdao.api as om

from lvmdo.numerics import vec_to_scalar
from lvmdo.ode.earth_relative import vector_norm


class ControlNormComp(om.ExplicitComponent):

    def initialize(self):
        self.options.declare('num_nodes', types=int)

    def setup(self):
        nn = self.options['num_nodes']
        self.add_input('u', val=np.tile([1.0, 0.0, 0.0], (nn, 1)), units=None,
                       desc='thrust direction (ECI)')
        self.add_output('u_norm', shape=(nn,), units=None, desc='|u|')
        rows, cols = vec_to_scalar(nn)
        self.declare_partials('u_norm', 'u', rows=rows, cols=cols)

    def compute(self, inputs, outputs):
        outputs['u_norm'] = vector_norm(inputs['u'], jac=False)[0]

    def compute_partials(self, inputs, partials):
        # zero subgradient at u = 0 (e.g. an all-zero initial guess) instead of NaN
        partials['u_norm', 'u'] = vector_norm(inputs['u'])[1].ravel()
