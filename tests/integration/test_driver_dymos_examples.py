"""Dymos's own example problems, solved by ``make_driver('ipopt')`` in place of pyOptSparseDriver.

Each test runs the installed Dymos example's own code (its problem set-up, its opt_settings, its
asserts with its tolerances) with ``om.pyOptSparseDriver`` replaced by lvmdo's driver: the
driver is a drop-in for ``pyOptSparseDriver(optimizer='IPOPT')`` when the published answers come
out. The examples skip themselves without pyOptSparse (``require_pyoptsparse``); the functions
under that decorator are called through ``__wrapped__``, and a class-level skip does not stop a
test method called directly.
"""
import pytest

pytest.importorskip('dymos')


@pytest.fixture
def drivers(monkeypatch, tmp_path):
    """Replace om.pyOptSparseDriver by make_driver('ipopt'); yields the drivers it made."""
    import dymos as dm
    import openmdao.api as om

    from lvmdo.drivers import make_driver

    made = []

    def as_pyoptsparse(optimizer='IPOPT', **options):
        # the examples call declare_coloring() themselves (or not), as for pyOptSparseDriver
        driver = make_driver('ipopt', coloring=False, **options)
        # the examples write driver.options['optimizer']; the driver is IPOPT only
        driver.options.declare('optimizer', default='IPOPT', values=['IPOPT'])
        made.append(driver)
        return driver

    monkeypatch.setattr(om, 'pyOptSparseDriver', as_pyoptsparse)
    # the examples' plots are not part of their answers and cost most of a run's time
    run_problem = dm.run_problem
    monkeypatch.setattr(dm, 'run_problem',
                        lambda *args, **kw: run_problem(*args, **dict(kw, make_plots=False)))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv('OPENMDAO_WORKDIR', str(tmp_path))
    monkeypatch.setenv('TESTFLO_RUNNING', '1')  # the examples' "show the plots" switch
    import matplotlib
    matplotlib.use('Agg')
    yield made


def _unwrapped(func):
    """The function under require_pyoptsparse's skip wrapper (itself if pyOptSparse is there)."""
    return getattr(func, '__wrapped__', func)


def _solved(made):
    assert len(made) == 1 and made[0].result.status == 'optimal', \
        [(d.result.status, d.result.ipopt_message) for d in made]


def test_water_rocket_range(drivers):
    """dymos/examples/water_rocket/test/test_water_rocket.py, test_water_rocket_range_for_docs:
    launch angle 46 deg (2 %), flight angle at burnout 38 deg (2 %), empty mass 0.189 kg, water
    1.026 L, range 85.11 m, height 23.08 m, velocity 41.31 m/s (1 % each), with the example's
    opt_settings (max_iter 1000, mu_strategy adaptive, gradient-based scaling, alpha_for_y
    safer-min-dual-infeas). With the driver's former own defaults on top (bound_mult_init_method
    mu-based, acceptable_tol 1e-4) it stopped at max_iter 1000 with a 57.3 deg launch angle."""
    from dymos.examples.water_rocket.test.test_water_rocket import TestWaterRocketForDocs

    case = TestWaterRocketForDocs('test_water_rocket_range_for_docs')
    case.test_water_rocket_range_for_docs()  # asserts the published answers itself
    _solved(drivers)


def test_brachistochrone_radau(drivers):
    """dymos/examples/brachistochrone/test/test_ex_brachistochrone.py (run_asserts): t_f = 1.8016 s
    (4 decimals), x_f = 10, y_f = 5, v_f = 9.902 m/s (3 decimals), final theta 100.12 deg (0
    decimals); the problem of ex_brachistochrone.brachistochrone_min_time with optimizer IPOPT
    (print_level 0, otherwise pyOptSparse's defaults), Radau, 8 segments, order 3."""
    from dymos.examples.brachistochrone.test import ex_brachistochrone
    from dymos.examples.brachistochrone.test.test_ex_brachistochrone import TestBrachistochroneExample

    p = _unwrapped(ex_brachistochrone.brachistochrone_min_time)(transcription='radau-ps',
                                                                 optimizer='IPOPT', compressed=True)
    TestBrachistochroneExample('test_ex_brachistochrone_radau_compressed').run_asserts(p)
    _solved(drivers)


def test_min_time_climb(drivers):
    """dymos/examples/min_time_climb/test/test_ex_min_time_climb.py, test_results_gauss_lobatto:
    the supersonic interceptor's minimum time to climb, t_f = 321 s within 2 %, final Mach 1
    within 1 % (_test_results; 12 Gauss-Lobatto segments, order 3; the example's IPOPT settings
    tol 1e-5, mu_strategy monotone, bound_mult_init_method mu-based, mu_init 0.01). Without the
    explicit simulation, which does not enter those asserts."""
    from dymos.examples.min_time_climb.test.test_ex_min_time_climb import TestMinTimeClimb, min_time_climb

    p = min_time_climb(optimizer='IPOPT', num_seg=12, transcription_order=3,
                       transcription='gauss-lobatto', simulate=False)
    TestMinTimeClimb('test_results_gauss_lobatto')._test_results(p)
    _solved(drivers)


def test_cannonball_implicit_duration(drivers):
    """dymos/examples/cannonball/doc/test_doc_cannonball_implicit_duration.py: the maximum-range
    cannonball (radius a design variable, duration from a boundary balance, Picard shooting),
    final range 3183.25 m within 1 %; the example sets only tol 1e-4 and declares no coloring,
    so IPOPT runs on its defaults plus pyOptSparse's, on a dense Jacobian."""
    from dymos.examples.cannonball.doc.test_doc_cannonball_implicit_duration import TestCannonballImplicitDuration

    case = TestCannonballImplicitDuration('test_cannonball_implicit_duration')
    _unwrapped(TestCannonballImplicitDuration.test_cannonball_implicit_duration)(case)
    _solved(drivers)


@pytest.mark.slow
@pytest.mark.validation
def test_goddard_rocket(drivers):
    """dymos/examples/goddard_rocket_problem/test/test_goddard_rocket_problem.py (LGL): the
    Goddard rocket's maximum altitude 18745 ft within 1e-4, with no opt_settings at all: IPOPT's
    defaults plus pyOptSparse's (tol 1e-8, monotone mu, user-scaling): 137 iterations, ends
    'acceptable'. 35-65 s on an idle machine, 220 s on the shared one: not in the default run
    (``-m validation``)."""
    import dymos as dm
    from dymos.examples.goddard_rocket_problem.test.test_goddard_rocket_problem import (
        TestGoddardRocketProblem,
        goddard_rocket_direct_collocation,
    )

    p = _unwrapped(goddard_rocket_direct_collocation)(grid_type='lgl')
    dm.run_problem(p)
    TestGoddardRocketProblem._assert_results(p)
    assert len(drivers) == 1 and drivers[0].result.status in ('optimal', 'acceptable')
