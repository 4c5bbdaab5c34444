"""3-DOF point-mass ascent ODE in ECI Cartesian coordinates (thesis Sec. 4.1.1).

States r, v, m with rates v (Eq. 4.1), v_dot (Eq. 4.2) and m_dot (Eq. 4.9);
control u (thrust direction, |u| = 1 by the path constraint on u_norm, Eq. 4.36).

Options for the real missions (Sec. 4.3): ``thrust_table`` (a solid motor's T_vac(t) read at
``t_phase`` + ``ignition_time``, scaled by ``thrust_units``; replaces the ``thrust_vac``
input), ``thrust_knots`` (n: a designed solid stage's piecewise-linear T_vac from the static
input ``thrust_knots`` (n+1,) at τ = ``t_phase`` / ``t_duration``, Sec. 5.2.1), ``cd_table``
(C_D(Mach), Mach from the speed of sound, replaces the ``cd`` input) and ``atmosphere='nrlmsis'``
with ``atmosphere_table`` (a precomputed NRLMSISE-00 corridor table).
"""
import numpy as np
import openmdao.api as om

from lvmdo.aero.cd_table import CdMachComp
from lvmdo.aero.drag import DragComp
from lvmdo.aero.dynamic_pressure import DynamicPressureComp
from lvmdo.aero.flight_conditions import FlightConditionsComp
from lvmdo.atmosphere.exponential import ExponentialAtmosphereComp
from lvmdo.atmosphere.nrlmsis_table import NRLMSISTableAtmosphereComp
from lvmdo.atmosphere.us76 import US76AtmosphereComp
from lvmdo.constants import EXP_SCALE_HEIGHT, OMEGA_EARTH, R_EQUATOR, RHO0_SEA_LEVEL
from lvmdo.ode.angle_of_attack import AngleOfAttackComp
from lvmdo.ode.axial_accel import AxialAccelComp
from lvmdo.ode.control_norm import ControlNormComp
from lvmdo.ode.earth_relative import EarthRelativeComp
from lvmdo.ode.eom import EOMComp
from lvmdo.ode.fused import AscentModel, AscentODEComp
from lvmdo.ode.gravity import GravityComp
from lvmdo.ode.path_terms import AlphaPolygonComp
from lvmdo.propulsion.thrust import PropulsionComp
from lvmdo.propulsion.thrust_shape import PiecewiseLinearThrustComp
from lvmdo.propulsion.thrust_table_comp import ThrustTableComp

ATMOSPHERE_OUTPUTS = ['rho', 'p', 'T', 'sos']


class AscentODE(om.Group):
    """Ascent dynamics for Dymos; every variable is promoted to the group level."""

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('atmosphere', default='exponential', values=('exponential', 'us76', 'nrlmsis'))
        self.options.declare('atmosphere_table', default=None, allow_none=True,
                             desc='NRLMSISTable for atmosphere="nrlmsis"')
        self.options.declare('thrust_table', default=None, allow_none=True,
                             desc='ThrustTable of one unit: T_vac(t_phase) replaces the thrust_vac input')
        self.options.declare('thrust_units', default=1, types=int, desc='units burning the thrust table')
        self.options.declare('thrust_knots', default=None, types=int, allow_none=True,
                             desc='n: piecewise-linear T_vac from inputs thrust_knots (n+1,) at '
                                  't_phase / t_duration (replaces the thrust_vac input)')
        self.options.declare('cd_table', default=None, allow_none=True,
                             desc='CdTable: C_D(Mach) replaces the cd input')
        self.options.declare('gravity', default='spherical', values=('spherical', 'j2'))
        self.options.declare('aero', default=True, types=bool,
                             desc='include drag; if False cd/s_ref/drag/drag_mag do not exist')
        self.options.declare('thrust_model', default='vacuum_fixed',
                             values=('vacuum_fixed', 'pressure_corrected'))
        self.options.declare('earth_radius', default=R_EQUATOR, types=float, desc='m')
        self.options.declare('altitude', default='spherical', values=('spherical', 'geodetic'),
                             desc="h of the atmosphere, q, heat flux: |r| - earth_radius or the height "
                                  "above the WGS-84 ellipsoid (site_definition = 'geodetic_oblate')")
        self.options.declare('omega_earth', default=OMEGA_EARTH, types=float, desc='rad/s')
        self.options.declare('exp_rho0', default=RHO0_SEA_LEVEL, types=float, desc='kg/m**3')
        self.options.declare('exp_scale_height', default=EXP_SCALE_HEIGHT, types=float, desc='m')
        self.options.declare('alpha_limits', default=True, types=bool,
                             desc='compute the α / qα polygon terms (only phases that constrain them)')
        self.options.declare('density_scale', default=1.0, types=float,
                             desc='air density times this (a dispersed atmosphere); fused only')
        self.options.declare('wind_speed', default=0.0, types=float,
                             desc='m/s, a horizontal wind (lvmdo.ode.earth_relative.wind_velocity); fused only')
        self.options.declare('wind_toward', default=0.0, types=float, desc='rad from north, where the wind blows')
        self.options.declare('body', default=None, allow_none=True,
                             desc='drag from geometry: the lvmdo.aero.buildup.BodyGeometry (its values are the '
                                  'default of the static input body_geometry); fused only')
        self.options.declare('jet_on', default=False, types=bool,
                             desc='body: the motor burns (base drag on the base less the nozzle exit area)')
        self.options.declare('fused', default=True, types=bool,
                             desc='one component (lvmdo.ode.fused.AscentODEComp) instead of one per discipline')
        self.options.declare('extra_outputs', default=True, types=bool,
                             desc='fused: also output g, v_rel, p, T, sos, drag, … (a phase needs none of them)')

    def model(self):
        """The options as an :class:`lvmdo.ode.fused.AscentModel`."""
        o = self.options
        return AscentModel(atmosphere=o['atmosphere'], atmosphere_table=o['atmosphere_table'],
                           thrust_table=o['thrust_table'], thrust_units=o['thrust_units'],
                           thrust_knots=o['thrust_knots'], cd_table=o['cd_table'], gravity=o['gravity'],
                           aero=o['aero'], thrust_model=o['thrust_model'], earth_radius=o['earth_radius'],
                           altitude=o['altitude'],
                           omega_earth=o['omega_earth'], exp_rho0=o['exp_rho0'],
                           exp_scale_height=o['exp_scale_height'], alpha_limits=o['alpha_limits'],
                           body=o['body'], jet_on=o['jet_on'], density_scale=o['density_scale'],
                           wind_speed=o['wind_speed'], wind_toward=o['wind_toward'])

    def setup(self):
        nn = self.options['num_nodes']
        aero = self.options['aero']
        if self.options['fused']:
            self.add_subsystem('ode', AscentODEComp(num_nodes=nn, model=self.model(),
                                                    extra_outputs=self.options['extra_outputs']),
                               promotes=['*'])
            return
        if self.options['body'] is not None:
            raise ValueError('AscentODE: drag from geometry (body) needs the fused ODE')
        if self.options['density_scale'] != 1.0 or self.options['wind_speed'] != 0.0:
            raise ValueError('AscentODE: a density scale or a wind needs the fused ODE')

        self.add_subsystem('earth_relative',
                           EarthRelativeComp(num_nodes=nn,
                                             earth_radius=self.options['earth_radius'],
                                             omega_earth=self.options['omega_earth'],
                                             altitude=self.options['altitude']),
                           promotes=['*'])
        # J2 is normalised by the WGS-84 equatorial radius whatever earth_radius is used for h
        self.add_subsystem('gravity', GravityComp(num_nodes=nn, gravity=self.options['gravity']),
                           promotes=['*'])
        self.add_subsystem('atmosphere', self._make_atmosphere(nn),
                           promotes_inputs=['h'], promotes_outputs=ATMOSPHERE_OUTPUTS)
        self.add_subsystem('dynamic_pressure', DynamicPressureComp(num_nodes=nn), promotes=['*'])
        cd_table = self.options['cd_table']
        if cd_table is not None:  # Mach before drag (Eqs 4.17-4.18)
            self.add_subsystem('flight_conditions', FlightConditionsComp(num_nodes=nn), promotes=['*'])
            if aero:
                self.add_subsystem('cd_mach', CdMachComp(num_nodes=nn, table=cd_table), promotes=['*'])
        if aero:
            self.add_subsystem('drag', DragComp(num_nodes=nn), promotes=['*'])
        table = self.options['thrust_table']
        knots = self.options['thrust_knots']
        if knots is not None:
            if table is not None:
                raise ValueError('AscentODE: thrust_table and thrust_knots are exclusive')
            self.add_subsystem('thrust_shape', PiecewiseLinearThrustComp(num_nodes=nn, segments=knots),
                               promotes=['*'])
        if table is not None:
            units = self.options['thrust_units']
            self.add_subsystem('thrust_table', ThrustTableComp(num_nodes=nn, table=table),
                               promotes_inputs=[('time', 't_phase'), 'ignition_time'],
                               promotes_outputs=[('thrust_vac', 'thrust_vac_unit')] if units != 1
                               else ['thrust_vac'])
            if units != 1:
                self.add_subsystem('thrust_units', om.ExecComp('thrust_vac = n * thrust_vac_unit', n=float(units),
                                                               thrust_vac={'shape': (nn,), 'units': 'N'},
                                                               thrust_vac_unit={'shape': (nn,), 'units': 'N'},
                                                               has_diag_partials=True), promotes=['*'])
        self.add_subsystem('propulsion',
                           PropulsionComp(num_nodes=nn, thrust_model=self.options['thrust_model']),
                           promotes=['*'])
        self.add_subsystem('eom', EOMComp(num_nodes=nn, include_drag=aero), promotes=['*'])
        self.add_subsystem('axial_accel', AxialAccelComp(num_nodes=nn, include_drag=aero),
                           promotes=['*'])
        if cd_table is None:
            self.add_subsystem('flight_conditions', FlightConditionsComp(num_nodes=nn), promotes=['*'])
        self.add_subsystem('angle_of_attack', AngleOfAttackComp(num_nodes=nn), promotes=['*'])
        if self.options['alpha_limits']:
            self.add_subsystem('alpha_polygon', AlphaPolygonComp(num_nodes=nn), promotes=['*'])
        self.add_subsystem('control_norm', ControlNormComp(num_nodes=nn), promotes=['*'])

        self.set_input_defaults('r', val=np.tile([R_EQUATOR, 0.0, 0.0], (nn, 1)), units='m')
        self.set_input_defaults('u', val=np.tile([1.0, 0.0, 0.0], (nn, 1)), units=None)
        self.set_input_defaults('m', val=np.ones(nn), units='kg')

    def _make_atmosphere(self, nn):
        if self.options['atmosphere'] == 'nrlmsis':
            return NRLMSISTableAtmosphereComp(num_nodes=nn, table=self.options['atmosphere_table'])
        if self.options['atmosphere'] == 'us76':
            return US76AtmosphereComp(num_nodes=nn)
        return ExponentialAtmosphereComp(num_nodes=nn, rho0=self.options['exp_rho0'],
                                         scale_height=self.options['exp_scale_height'])
