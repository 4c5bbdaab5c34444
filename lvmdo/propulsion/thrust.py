"""Thrust magnitude and mass flow rate.

thrust_model = 'vacuum_fixed' (Delta III example, Sec. 4.2.3: thrust independent of
altitude):  T = T_vac,  m_dot = -T_vac / (Isp g0)                   (Eqs. 4.8-4.9)
thrust_model = 'pressure_corrected':  T = T_vac - p A_e             (Eq. 4.7)
             with the propellant flow fixed by the vacuum values,
             m_dot = -T_vac / (Isp_vac g0)                          (Eq. 4.9 with T_vac)
"""
import numpy as np
import openmdao.api as om

from lvmdo.constants import G0


def thrust_and_mass_flow(thrust_vac, isp, p=None, exit_area=None):
    """``(T, m_dot, dm_dot/dT_vac, dm_dot/dIsp)``: T = T_vac (or T_vac - p A_e if ``p`` is given,
    Eq 4.7; dT/dT_vac = 1, dT/dp = -A_e, dT/dA_e = -p) and m_dot = -T_vac / (Isp g0) (Eq 4.9)."""
    m_dot = -thrust_vac / (isp * G0)
    thrust = thrust_vac if p is None else thrust_vac - p * exit_area
    return thrust, m_dot, -1.0 / (isp * G0), thrust_vac / (isp ** 2 * G0)


class PropulsionComp(om.ExplicitComponent):
    """thrust (N) and m_dot (kg/s, negative) from thrust_vac and isp (and p, exit_area)."""

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('thrust_model', default='vacuum_fixed',
                             values=('vacuum_fixed', 'pressure_corrected'))

    def setup(self):
        nn = self.options['num_nodes']
        ar = np.arange(nn)
        self.add_input('thrust_vac', shape=(nn,), units='N', desc='vacuum thrust')
        self.add_input('isp', val=np.ones(nn), units='s', desc='(vacuum) specific impulse')
        self.add_output('thrust', shape=(nn,), units='N', desc='actual thrust magnitude')
        self.add_output('m_dot', shape=(nn,), units='kg/s', desc='mass rate (negative)')
        self.declare_partials('m_dot', ['thrust_vac', 'isp'], rows=ar, cols=ar)
        self.declare_partials('thrust', 'thrust_vac', rows=ar, cols=ar, val=1.0)
        if self.options['thrust_model'] == 'pressure_corrected':
            self.add_input('p', shape=(nn,), units='Pa', desc='ambient pressure')
            self.add_input('exit_area', shape=(nn,), units='m**2', desc='total nozzle exit area')
            self.declare_partials('thrust', ['p', 'exit_area'], rows=ar, cols=ar)

    def _eval(self, inputs):
        if self.options['thrust_model'] == 'pressure_corrected':
            return thrust_and_mass_flow(inputs['thrust_vac'], inputs['isp'], inputs['p'], inputs['exit_area'])
        return thrust_and_mass_flow(inputs['thrust_vac'], inputs['isp'])

    def compute(self, inputs, outputs):
        outputs['thrust'], outputs['m_dot'], _, _ = self._eval(inputs)

    def compute_partials(self, inputs, partials):
        _, _, partials['m_dot', 'thrust_vac'], partials['m_dot', 'isp'] = self._eval(inputs)
        if self.options['thrust_model'] == 'pressure_corrected':
            partials['thrust', 'p'] = -inputs['exit_area']
            partials['thrust', 'exit_area'] = -inputs['p']
