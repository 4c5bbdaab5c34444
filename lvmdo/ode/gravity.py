"""Gravitational acceleration in the ECI frame.

'spherical': Newtonian point-mass gravity, thesis Eq. 4.21, g = -mu r / |r|^3.
'j2': adds the second zonal harmonic (not used in the thesis's equations of motion,
offered for the oblate-Earth option):

    g_J2 = -(3/2) mu J2 Re^2 [ r (1/|r|^5 - 5 z^2/|r|^7) + 2 z e_z / |r|^5 ]
"""
import numpy as np
import openmdao.api as om

from lvmdo.constants import J2_EARTH, MU_EARTH, R_EQUATOR
from lvmdo.numerics import vec_block


def gravity_acceleration(r, model='spherical', mu=MU_EARTH, j2=J2_EARTH, r_equator=R_EQUATOR, jac=True):
    """(g, dg/dr) for ECI positions r (n, 3): g (n, 3), dg/dr (n, 3, 3) (None if not ``jac``)."""
    r2 = (r * r).sum(-1)
    rn = np.sqrt(r2)
    g = -mu * r / (rn ** 3)[..., None]
    if model == 'j2':
        z = r[..., 2]
        c = 1.5 * mu * j2 * r_equator ** 2
        f = rn ** -5 - 5.0 * z ** 2 * rn ** -7
        g = g - c * r * f[..., None]
        g[..., 2] = g[..., 2] - c * 2.0 * z * rn ** -5
    if not jac:
        return g, None
    eye = np.eye(3)
    rrT = r[..., :, None] * r[..., None, :]
    # d(-mu r / |r|^3)/dr = -mu (I/|r|^3 - 3 r r^T/|r|^5)
    d = -mu * (eye * (rn ** -3)[..., None, None] - 3.0 * rrT * (rn ** -5)[..., None, None])
    if model == 'j2':
        # grad f = (-5/|r|^7 + 35 z^2/|r|^9) r - 10 z/|r|^7 e_z
        grad_f = r * (-5.0 * rn ** -7 + 35.0 * z ** 2 * rn ** -9)[..., None]
        grad_f[..., 2] = grad_f[..., 2] - 10.0 * z * rn ** -7
        d_rf = eye * f[..., None, None] + r[..., :, None] * grad_f[..., None, :]
        # d(2 z e_z / |r|^5)/dr: row z only = 2 e_z^T/|r|^5 - 10 z r^T/|r|^7
        d_ez = np.zeros_like(d)
        d_ez[..., 2, :] = -10.0 * z[..., None] * r * (rn ** -7)[..., None]
        d_ez[..., 2, 2] = d_ez[..., 2, 2] + 2.0 * rn ** -5
        d = d - c * (d_rf + d_ez)
    return g, d


class GravityComp(om.ExplicitComponent):
    """g (nn, 3) from the ECI position r (nn, 3)."""

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('gravity', default='spherical', values=('spherical', 'j2'))
        self.options.declare('mu', default=MU_EARTH, types=float, desc='m**3/s**2')
        self.options.declare('j2', default=J2_EARTH, types=float)
        self.options.declare('r_equator', default=R_EQUATOR, types=float, desc='m, J2 reference radius')

    def setup(self):
        nn = self.options['num_nodes']
        r0 = np.tile([R_EQUATOR, 0.0, 0.0], (nn, 1))
        self.add_input('r', val=r0, shape=(nn, 3), units='m', desc='ECI position')
        self.add_output('g', shape=(nn, 3), units='m/s**2', desc='gravitational acceleration')
        rows, cols = vec_block(nn)
        self.declare_partials('g', 'r', rows=rows, cols=cols)

    def _eval(self, inputs, jac):
        o = self.options
        return gravity_acceleration(inputs['r'], o['gravity'], o['mu'], o['j2'], o['r_equator'], jac=jac)

    def compute(self, inputs, outputs):
        outputs['g'] = self._eval(inputs, False)[0]

    def compute_partials(self, inputs, partials):
        partials['g', 'r'] = self._eval(inputs, True)[1].ravel()
