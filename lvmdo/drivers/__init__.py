"""Optimization drivers: an OpenMDAO IPOPT driver on cyipopt, and driver selection by name.

Names are resolved lazily (PEP 562), like :mod:`lvmdo.ode`: the study schema reads the driver names
(:mod:`lvmdo.drivers.names`) without importing OpenMDAO. Inside lvmdo, modules import from the
defining module.
"""
from lvmdo._lazy import lazy_exports

_EXPORTS = {
    'IpoptDriver': 'lvmdo.drivers.ipopt_driver', 'PYOPTSPARSE_DEFAULTS': 'lvmdo.drivers.ipopt_driver',
    'IpoptResult': 'lvmdo.drivers.result', 'classify_status': 'lvmdo.drivers.result',
    'make_driver': 'lvmdo.drivers.factory',
    'DRIVER_NAMES': 'lvmdo.drivers.names', 'DriverError': 'lvmdo.drivers.names',
    'DriverNotAvailable': 'lvmdo.drivers.names', 'UnknownDriver': 'lvmdo.drivers.names',
    'canonical_name': 'lvmdo.drivers.names', 'pyoptsparse_available': 'lvmdo.drivers.names',
    'STUDY_IPOPT_SETTINGS': 'lvmdo.drivers.study_driver', 'make_study_driver': 'lvmdo.drivers.study_driver',
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
