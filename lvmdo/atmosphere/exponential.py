"""Isothermal exponential atmosphere (thesis Eq. 4.41, Delta III example).

rho = rho0 exp(-h/H); the pressure uses the same scale height, p = p0 exp(-h/H),
so that the pressure-corrected thrust (Eq. 4.7) can be used with this model.
Temperature is constant and the speed of sound is a = sqrt(k R T) (Eq. 4.18).
"""
import math

import numpy as np
import openmdao.api as om

from lvmdo.constants import EXP_SCALE_HEIGHT, GAMMA_AIR, P0_SEA_LEVEL, R_AIR, RHO0_SEA_LEVEL, T0_SEA_LEVEL


def exponential_atmosphere(h, rho0=RHO0_SEA_LEVEL, scale_height=EXP_SCALE_HEIGHT, p0=P0_SEA_LEVEL,
                           temperature=T0_SEA_LEVEL):
    """``(rho, p, T, sos, drho/dh, dp/dh, dT/dh, dsos/dh)`` at altitudes h, the interface of
    :func:`lvmdo.atmosphere.us76.us76_with_derivatives`."""
    h = np.asarray(h)
    e = np.exp(-h / scale_height)
    zero = np.zeros(h.shape)
    temp, sos = zero + temperature, zero + math.sqrt(GAMMA_AIR * R_AIR * temperature)
    return rho0 * e, p0 * e, temp, sos, -rho0 * e / scale_height, -p0 * e / scale_height, zero, zero


class ExponentialAtmosphereComp(om.ExplicitComponent):
    """rho, p, T, sos as functions of the altitude h."""

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('rho0', default=RHO0_SEA_LEVEL, types=float, desc='kg/m**3')
        self.options.declare('scale_height', default=EXP_SCALE_HEIGHT, types=float, desc='m')
        self.options.declare('p0', default=P0_SEA_LEVEL, types=float, desc='Pa')
        self.options.declare('temperature', default=T0_SEA_LEVEL, types=float, desc='K')

    def setup(self):
        nn = self.options['num_nodes']
        temp = self.options['temperature']
        self.add_input('h', shape=(nn,), units='m', desc='altitude')
        self.add_output('rho', shape=(nn,), units='kg/m**3', desc='air density')
        self.add_output('p', shape=(nn,), units='Pa', desc='static pressure')
        self.add_output('T', val=np.full(nn, temp), units='K', desc='temperature (constant)')
        self.add_output('sos', val=np.full(nn, np.sqrt(GAMMA_AIR * R_AIR * temp)), units='m/s',
                        desc='speed of sound (constant)')
        ar = np.arange(nn)
        self.declare_partials(['rho', 'p'], 'h', rows=ar, cols=ar)

    def _eval(self, inputs):
        o = self.options
        return exponential_atmosphere(inputs['h'], o['rho0'], o['scale_height'], o['p0'], o['temperature'])

    def compute(self, inputs, outputs):
        outputs['rho'], outputs['p'], outputs['T'], outputs['sos'] = self._eval(inputs)[:4]

    def compute_partials(self, inputs, partials):
        d = self._eval(inputs)
        partials['rho', 'h'], partials['p', 'h'] = d[4], d[5]
