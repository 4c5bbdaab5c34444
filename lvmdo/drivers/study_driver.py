"""The driver of a study (``[driver]`` of the TOML): :func:`make_driver` plus lvmdo's preferences.

:func:`~lvmdo.drivers.factory.make_driver` gives IPOPT's and pyOptSparse's defaults (a drop-in
for ``om.pyOptSparseDriver(optimizer='IPOPT')``). A study's trajectory NLP is solved with the
IPOPT options of :data:`STUDY_IPOPT_SETTINGS` on top; a key in the study's
``driver.settings`` overrides them.
"""
import cyipopt

from lvmdo.drivers.factory import canonical_name, make_driver

#: IPOPT options lvmdo's studies are solved with (either IPOPT backend), unless the study's
#: driver.settings say otherwise. 'm-ampl' bound-multiplier initialisation only exists from
#: Ipopt 3.14.12 on (the cyipopt-wheels build is 3.14.11, whose choices are constant/mu-based).
STUDY_IPOPT_SETTINGS = {
    'mu_strategy': 'adaptive',
    'nlp_scaling_method': 'gradient-based',
    'bound_mult_init_method': 'm-ampl' if tuple(cyipopt.IPOPT_VERSION) >= (3, 14, 12)
                              else 'mu-based',
    'acceptable_tol': 1e-4,
}

#: lvmdo IpoptDriver options a study sets: a solve that stops unconverged ends at its best
#: feasible iterate (the status stays not_converged).
STUDY_DRIVER_OPTIONS = {'best_feasible_tol': 1e-6, 'print_results': False}


def make_study_driver(spec, progress=None):
    """The driver of a study's ``[driver]`` table (a :class:`~lvmdo.study.schema.DriverSpec`).

    ``progress`` (lvmdo's IPOPT driver only) is called after each IPOPT iteration.
    """
    canon = canonical_name(spec.name)
    settings = dict(tol=spec.tol, max_iter=spec.max_iter, print_level=spec.print_level)
    if canon in ('ipopt', 'pyoptsparse:IPOPT'):
        settings.update(STUDY_IPOPT_SETTINGS)
    if canon == 'ipopt':
        settings.update(STUDY_DRIVER_OPTIONS)
        if progress is not None:
            settings['iter_callback'] = progress
    settings.update(spec.settings)
    return make_driver(spec.name, **settings)
