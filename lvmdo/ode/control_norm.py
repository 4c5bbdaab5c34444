"""Norm of the thrust-direction control, for the path constraint |u| = 1 (Eq. 4.36)."""
import numpy as np
import openmdao.api as om

from lvmdo.ode._sparsity import vec_to_scalar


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
        u = inputs['u']
        outputs['u_norm'] = np.sqrt(np.sum(u * u, axis=1))

    def compute_partials(self, inputs, partials):
        u = inputs['u']
        un = np.sqrt(np.sum(u * u, axis=1))
        # zero subgradient at u = 0 (e.g. an all-zero initial guess) instead of NaN
        un_safe = np.where(un.real > 0.0, un, 1.0)
        partials['u_norm', 'u'] = (u / un_safe[:, None]).ravel()
