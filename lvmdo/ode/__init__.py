"""Ascent ODE (3-DOF, ECI Cartesian) and its components."""
from lvmdo.ode.angle_of_attack import AngleOfAttackComp
from lvmdo.ode.ascent_ode import AscentODE
from lvmdo.ode.axial_accel import AxialAccelComp
from lvmdo.ode.control_norm import ControlNormComp
from lvmdo.ode.earth_relative import EarthRelativeComp
from lvmdo.ode.eom import EOMComp
from lvmdo.ode.gravity import GravityComp

__all__ = ['AscentODE', 'AngleOfAttackComp', 'AxialAccelComp', 'ControlNormComp',
           'EarthRelativeComp', 'EOMComp', 'GravityComp']
