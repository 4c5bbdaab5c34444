"""Earth-relative quantities: altitude over the spherical Earth and air-relative velocity.

h = |r| - Re (spherical Earth, thesis Eq. 4.41 "h = r - Re"),
v_rel = v - omega_e x r with omega_e = omega k (thesis Eq. 4.16).
"""
import numpy as np
import openmdao.api as om

from lvmdo.constants import OMEGA_EARTH, R_EQUATOR
from lvmdo.ode._sparsity import vec_diag, vec_to_scalar


class EarthRelativeComp(om.ExplicitComponent):
    """h, v_rel and |v_rel| from the ECI state (r, v)."""

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('earth_radius', default=R_EQUATOR, types=float, desc='m')
        self.options.declare('omega_earth', default=OMEGA_EARTH, types=float, desc='rad/s')

    def setup(self):
        nn = self.options['num_nodes']
        w = self.options['omega_earth']
        r0 = np.tile([R_EQUATOR, 0.0, 0.0], (nn, 1))
        self.add_input('r', val=r0, shape=(nn, 3), units='m', desc='ECI position')
        self.add_input('v', shape=(nn, 3), units='m/s', desc='ECI velocity')
        self.add_output('h', shape=(nn,), units='m', desc='altitude over the spherical Earth')
        self.add_output('v_rel', shape=(nn, 3), units='m/s', desc='air-relative velocity (ECI axes)')
        self.add_output('v_rel_mag', shape=(nn,), units='m/s', desc='air-relative speed')

        rows, cols = vec_to_scalar(nn)
        self.declare_partials('h', 'r', rows=rows, cols=cols)
        self.declare_partials('v_rel_mag', ['r', 'v'], rows=rows, cols=cols)
        rows, cols = vec_diag(nn)
        self.declare_partials('v_rel', 'v', rows=rows, cols=cols, val=1.0)
        # omega x r = w (-r_y, r_x, 0): v_rel_x += w r_y, v_rel_y -= w r_x
        i3 = 3 * np.arange(nn)
        self.declare_partials('v_rel', 'r', rows=np.concatenate([i3, i3 + 1]),
                              cols=np.concatenate([i3 + 1, i3]),
                              val=np.concatenate([np.full(nn, w), np.full(nn, -w)]))

    def _v_rel(self, r, v):
        w = self.options['omega_earth']
        v_rel = v.copy()
        v_rel[:, 0] = v[:, 0] + w * r[:, 1]
        v_rel[:, 1] = v[:, 1] - w * r[:, 0]
        return v_rel

    def compute(self, inputs, outputs):
        r = inputs['r']
        v_rel = self._v_rel(r, inputs['v'])
        outputs['h'] = np.sqrt(np.sum(r * r, axis=1)) - self.options['earth_radius']
        outputs['v_rel'] = v_rel
        outputs['v_rel_mag'] = np.sqrt(np.sum(v_rel * v_rel, axis=1))

    def compute_partials(self, inputs, partials):
        r = inputs['r']
        w = self.options['omega_earth']
        v_rel = self._v_rel(r, inputs['v'])
        partials['h', 'r'] = (r / np.sqrt(np.sum(r * r, axis=1))[:, None]).ravel()
        vm = np.sqrt(np.sum(v_rel * v_rel, axis=1))
        # |v_rel| is not differentiable at v_rel = 0 (lift-off); use the zero subgradient there.
        vm_safe = np.where(vm.real > 0.0, vm, 1.0)
        dvm_dvrel = v_rel / vm_safe[:, None]
        partials['v_rel_mag', 'v'] = dvm_dvrel.ravel()
        dvm_dr = np.zeros_like(dvm_dvrel)
        dvm_dr[:, 0] = -w * dvm_dvrel[:, 1]
        dvm_dr[:, 1] = w * dvm_dvrel[:, 0]
        partials['v_rel_mag', 'r'] = dvm_dr.ravel()
