"""Driver selection by name: ``make_driver('ipopt' | 'pyoptsparse:IPOPT' | ... , **settings)``."""
import openmdao.api as om

from lvmdo.drivers.ipopt_driver import IpoptDriver
from lvmdo.drivers.names import DriverError, DriverNotAvailable, canonical_name, pyoptsparse_available

_PYOPTSPARSE_HINT = ("pyOptSparse is not installed; it is not on PyPI as a wheel. Install it with "
                     "`conda install -c conda-forge pyoptsparse` (SNOPT additionally needs a "
                     "licensed SNOPT build), or use make_driver('ipopt').")

# common setting -> per-backend name
_COMMON = {
    'pyoptsparse:IPOPT': {'tol': 'tol', 'max_iter': 'max_iter', 'print_level': 'print_level'},
    'pyoptsparse:SNOPT': {'tol': 'Major optimality tolerance',
                          'max_iter': 'Major iterations limit',
                          'print_level': 'Major print level'},
}


def make_driver(name='ipopt', *, coloring=True, **settings):
    """Build an OpenMDAO driver by name.

    Parameters
    ----------
    name : str
        'ipopt' (lvmdo's :class:`IpoptDriver`, the default; a drop-in for
        ``om.pyOptSparseDriver(optimizer='IPOPT')``: IPOPT's defaults plus what pyOptSparse
        sets, see :data:`~lvmdo.drivers.ipopt_driver.PYOPTSPARSE_DEFAULTS`), 'pyoptsparse:IPOPT',
        'pyoptsparse:SNOPT' (om.pyOptSparseDriver) or 'slsqp' (om.ScipyOptimizeDriver).
    coloring : bool
        Call ``driver.declare_coloring()`` (dynamic total coloring; what Dymos wants).
    **settings
        ``tol``, ``max_iter``, ``print_level`` work for every driver. Any other key that is
        a driver option is set as one; ``opt_settings`` (dict) is merged into the driver's
        opt_settings; remaining keys go to opt_settings (IPOPT/SNOPT/scipy option names).
    """
    canon = canonical_name(name)
    settings = dict(settings)
    extra = dict(settings.pop('opt_settings', None) or {})
    if canon == 'ipopt':
        driver = IpoptDriver()
    elif canon == 'slsqp':
        driver = om.ScipyOptimizeDriver(optimizer='SLSQP')
        if 'max_iter' in settings:
            settings['maxiter'] = settings.pop('max_iter')
        if 'print_level' in settings:
            settings['disp'] = settings.pop('print_level') > 0
    else:
        if not pyoptsparse_available():
            raise DriverNotAvailable(f"Driver {name!r} needs pyOptSparse. {_PYOPTSPARSE_HINT}")
        optimizer = canon.split(':')[1]
        try:
            driver = om.pyOptSparseDriver(optimizer=optimizer)
        except Exception as exc:  # broken install or optimizer not compiled in
            raise DriverNotAvailable(f"Driver {name!r} could not be created ({exc}). "
                                     f"{_PYOPTSPARSE_HINT}") from exc
        for common, native in _COMMON[canon].items():
            if common in settings:
                extra[native] = settings.pop(common)
    if 'iter_callback' in settings and canon != 'ipopt':
        raise DriverError(f"'iter_callback' is only supported by the 'ipopt' driver, "
                          f"not {name!r}.")
    for key, val in settings.items():
        if key in driver.options:
            driver.options[key] = val
        else:
            extra[key] = val
    driver.opt_settings.update(extra)
    if coloring:
        driver.declare_coloring()
    return driver
