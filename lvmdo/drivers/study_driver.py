"""The driver of a study (``[driver]`` of the TOML): :func:`make_driver` plus lvmdo's preferences.

:func:`~lvmdo.drivers.factory.make_driver` gives IPOPT's and pyOptSparse's defaults (a drop-in
for ``om.pyOptSparseDriver(optimizer='IPOPT')``). A study's trajectory NLP is solved with the
IPOPT options of :data:`STUDY_IPOPT_SETTINGS` on top; a key in the study's
``driver.settings`` overrides them.
"""
import cyipopt

from lvmdo.drivers.factory import make_driver
from lvmdo.drivers.names import canonical_name

#: IPOPT options lvmdo's studies are solved with (either IPOPT backend), unless the study's
#: driver.settings say otherwise. Measured on the five missions (IPOPT iterations Delta III GTO /
#: Vega LETO / PEO / SSO / Taurus SSO, `lvmdo run`, tol 1e-6, max_iter 500; every run optimal,
#: payloads within 0.03 kg of 7529.70 / 2112.31 / 1503.27 / 1390.13 / 804.07 kg), switching
#: one of them back to IPOPT's / pyOptSparseDriver's default:
#:
#: - all four (as here):                      28 /  94 / 178 / 198 / 52  (550 in all)
#: - mu_strategy monotone:                    51 / 128 / 161 / 178 / 55  (573)
#: - nlp_scaling_method user-scaling:         28 /  95 / 195 / 391 / 64  (773)
#: - bound_mult_init_method constant:         34 /  91 / 218 / 222 / 49  (614)
#: - none of them (IPOPT + pyOptSparse):      42 / 143 / 150 / 201 / 69  (605)
#:
#: acceptable_tol never decides these five (all end optimal); it lets a hard case end
#: 'acceptable' instead of running to max_iter. 'm-ampl' bound-multiplier initialisation only
#: exists from Ipopt 3.14.12 on (the cyipopt-wheels build is 3.14.11: constant/mu-based).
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


#: total coloring of a study's NLP: the sparsity from ONE total Jacobian instead of OpenMDAO's
#: three. While the sparsity is computed OpenMDAO fills every partial with random numbers in
#: [1, 2); a trajectory model is explicit (feed-forward, no solver inverses), so a total derivative
#: is a sum of products of positive numbers and is non-zero exactly where a path exists: the
#: sparsity of one Jacobian is the sparsity of three (checked equal on Delta III, Vega PEO and
#: Taurus SSO) at a third of the cost (Delta III: 1.27 -> 0.40 s). The same fact lets
#: lvmdo.upstream's ``structural_sparsity`` find that pattern from the declared partials without
#: any solve (inside :func:`lvmdo.upstream.speedups`; OpenMDAO's computation stays for models it
#: does not cover), so ``num_full_jacs`` only matters where that falls back.
STUDY_COLORING = {'num_full_jacs': 1}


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
    driver = make_driver(spec.name, **settings)
    driver.declare_coloring(**STUDY_COLORING)
    return driver
