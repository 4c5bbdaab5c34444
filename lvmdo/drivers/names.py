"""Driver names and errors (no OpenMDAO): what ``[driver] name`` accepts and how it is spelt
canonically, read by the study schema; :func:`lvmdo.drivers.factory.make_driver` builds the driver."""
import importlib.util

import numpy as np

from lvmdo.errors import LvmdoError

#: Names make_driver accepts (case-insensitive).
DRIVER_NAMES = ('ipopt', 'pyoptsparse:IPOPT', 'pyoptsparse:SNOPT', 'slsqp')

class DriverError(LvmdoError, ValueError):
    """A driver was asked for by a name or with settings lvmdo cannot honour."""


class DriverNotAvailable(DriverError):
    """The requested driver needs a package that is not installed."""


class UnknownDriver(DriverError):
    """No driver of that name."""


def canonical_name(name):
    """The DRIVER_NAMES entry ``name`` stands for (aliases, any case); UnknownDriver if none."""
    key = name.strip().lower()
    aliases = {'ipopt': 'ipopt', 'lvmdo:ipopt': 'ipopt', 'cyipopt': 'ipopt',
               'slsqp': 'slsqp', 'scipy:slsqp': 'slsqp',
               'pyoptsparse:ipopt': 'pyoptsparse:IPOPT', 'pyoptsparse:snopt': 'pyoptsparse:SNOPT'}
    if key not in aliases:
        raise UnknownDriver(f"Unknown driver {name!r}; choose one of {', '.join(DRIVER_NAMES)}.")
    return aliases[key]


_canonical = canonical_name


def pyoptsparse_available():
    """True if pyoptsparse can be imported."""
    return importlib.util.find_spec('pyoptsparse') is not None


def validate_driver_name(name):
    """The canonical form of ``name`` (one of :data:`DRIVER_NAMES`); :class:`UnknownDriver` if none."""
    return _canonical(name)


def ipopt_value(v):
    """Python/numpy value -> what cyipopt's add_option accepts (str, int or float)."""
    if isinstance(v, (bool, np.bool_)):
        return 'yes' if v else 'no'
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    return str(v)
