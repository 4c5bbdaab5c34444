"""Optimization drivers: an OpenMDAO IPOPT driver on cyipopt, and driver selection by name."""
from lvmdo.drivers.ipopt_driver import DYMOS_DEFAULTS, IpoptDriver
from lvmdo.drivers.result import IpoptResult, classify_status
from lvmdo.drivers.factory import (DRIVER_NAMES, DriverError, DriverNotAvailable, UnknownDriver,
                                   make_driver, pyoptsparse_available)

__all__ = ['IpoptDriver', 'IpoptResult', 'DYMOS_DEFAULTS', 'classify_status', 'make_driver',
           'DRIVER_NAMES', 'DriverError', 'DriverNotAvailable', 'UnknownDriver',
           'pyoptsparse_available']
