"""Ascent ODE (3-DOF, ECI Cartesian) and its components.

Names are resolved lazily (PEP 562): importing one component module (``lvmdo.ode.gravity``)
does not import the whole ODE. Inside lvmdo, modules import from the defining module.
"""
from lvmdo._lazy import lazy_exports

_EXPORTS = {
    'AscentODE': 'lvmdo.ode.ascent_ode',
    'AngleOfAttackComp': 'lvmdo.ode.angle_of_attack',
    'AxialAccelComp': 'lvmdo.ode.axial_accel',
    'ControlNormComp': 'lvmdo.ode.control_norm',
    'EarthRelativeComp': 'lvmdo.ode.earth_relative',
    'EOMComp': 'lvmdo.ode.eom',
    'GravityComp': 'lvmdo.ode.gravity',
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
