"""Optimization drivers: an OpenMDAO IPOPT driver on cyipopt, and driver selection by name."""
from lvmdo.drivers.ipopt_driver import PYOPTSPARSE_DEFAULTS, IpoptDriver
from lvmdo.drivers.result import IpoptResult, classify_status
from lvmdo.drivers.factory import (DRIVER_NAMES, DriverError, DriverNotAvailable, UnknownDriver,
                                   canonical_name, make_driver, pyoptsparse_available)
from lvmdo.drivers.study_driver import STUDY_IPOPT_SETTINGS, make_study_driver

__all__ = ['IpoptDriver', 'IpoptResult', 'PYOPTSPARSE_DEFAULTS', 'STUDY_IPOPT_SETTINGS',
           'classify_status', 'make_driver', 'make_study_driver', 'canonical_name',
           'DRIVER_NAMES', 'DriverError', 'DriverNotAvailable', 'UnknownDriver',
           'pyoptsparse_available']
