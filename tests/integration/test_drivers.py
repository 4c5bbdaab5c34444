"""Tests of lvmdo.drivers: IpoptDriver (cyipopt) and make_driver."""
import os

os.environ['OPENMDAO_REPORTS'] = '0'

import numpy as np  # noqa: E402
import openmdao.api as om  # noqa: E402
import pytest  # noqa: E402
from openmdao.test_suite.components.sellar import SellarDerivatives  # noqa: E402

from lvmdo.drivers import (  # noqa: E402
    STUDY_IPOPT_SETTINGS,
    DriverNotAvailable,
    IpoptDriver,
    UnknownDriver,
    make_driver,
    make_study_driver,
    pyoptsparse_available,
)
from lvmdo.drivers.examples import brachistochrone as _brachistochrone  # noqa: E402
from lvmdo.errors import LvmdoError  # noqa: E402


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path, monkeypatch):
    """OpenMDAO writes coloring files and *_out dirs into cwd: keep them in tmp_path."""
    monkeypatch.chdir(tmp_path)


def paraboloid(lin=None, nl=None, x0=0.0, y0=0.0, dv_scaling=None, obj_scaling=None):
    """f = (x-3)^2 + x*y + (y+4)^2 - 3 (OpenMDAO's Paraboloid) with c = x + y, d = (x - y)^2."""
    p = om.Problem(reports=None)
    ivc = p.model.add_subsystem('ivc', om.IndepVarComp(), promotes=['*'])
    ivc.add_output('x', x0)
    ivc.add_output('y', y0)
    p.model.add_subsystem('f', om.ExecComp('f = (x-3.0)**2 + x*y + (y+4.0)**2 - 3.0'),
                          promotes=['*'])
    p.model.add_subsystem('c', om.ExecComp(['c = x + y', 'w = x - y']), promotes=['*'])
    p.model.add_subsystem('d', om.ExecComp('d = (x - y)**2'), promotes=['*'])
    sx, sy = dv_scaling or ({}, {})
    p.model.add_design_var('x', lower=-50.0, upper=50.0, **sx)
    p.model.add_design_var('y', lower=-50.0, upper=50.0, **sy)
    p.model.add_objective('f', **(obj_scaling or {}))
    for name, kw in (lin or {}).items():
        p.model.add_constraint(name, linear=True, **kw)
    for name, kw in (nl or {}).items():
        p.model.add_constraint(name, **kw)
    return p


def quiet(**kw):
    return IpoptDriver(print_level=0, print_results=False, **kw)


def test_paraboloid_linear_inequality():
    # x - y <= 10 active; substituting x = y + 10 gives f = 3y^2 + 32y + 62 (hand derivation):
    # y = -16/3, x = 14/3, f = -70/3; grad f = (-2, 2) = -lambda * (1, -1) -> lambda = 2.
    p = paraboloid(lin={'w': {'upper': 10.0}})
    p.driver = quiet()
    p.setup()
    res = p.run_driver()
    assert res.success and res.status == 'optimal'
    assert p.get_val('x')[0] == pytest.approx(14.0 / 3.0, abs=1e-5)
    assert p.get_val('y')[0] == pytest.approx(-16.0 / 3.0, abs=1e-5)
    assert res.objective == pytest.approx(-70.0 / 3.0, abs=1e-6)
    assert res.multipliers['w'][0] == pytest.approx(2.0, abs=1e-4)


def test_paraboloid_linear_equality_and_nonlinear_constraint():
    # x + y = 0 (linear) and (x - y)^2 <= 100: on y = -x, f = x^2 - 14x + 22 is minimised at
    # x = 7 where (x-y)^2 = 196 > 100, so x - y = 10 is active: x = 5, y = -5, f = -23
    # (hand derivation). KKT: -grad f = (1, -3) = l_c (1, 1) + l_d * 20 (1, -1) ->
    # l_c = -1, l_d = 0.1.
    p = paraboloid(lin={'c': {'equals': 0.0}}, nl={'d': {'upper': 100.0}}, x0=1.0, y0=1.0)
    p.driver = quiet()
    p.setup()
    res = p.run_driver()
    assert res.success
    assert p.get_val('x')[0] == pytest.approx(5.0, abs=1e-5)
    assert p.get_val('y')[0] == pytest.approx(-5.0, abs=1e-5)
    assert res.objective == pytest.approx(-23.0, abs=1e-5)
    assert res.multipliers['c'][0] == pytest.approx(-1.0, abs=1e-4)
    assert res.multipliers['d'][0] == pytest.approx(0.1, abs=1e-5)
    assert res.max_constraint_violation < 1e-6  # IPOPT constr_viol_tol-level feasibility
    assert p.driver.nlp_info['g_names'] == ['d', 'c']  # nonlinear rows first, then linear


def test_sellar_mdf():
    # Optimum from OpenMDAO's Sellar MDF documentation / test suite: obj 3.18339,
    # z = (1.9776, 0), x = 0.
    p = om.Problem(model=SellarDerivatives(), reports=None)
    p.model.nonlinear_solver = om.NonlinearBlockGS(iprint=-1)
    p.model.add_design_var('z', lower=np.array([-10.0, 0.0]), upper=np.array([10.0, 10.0]))
    p.model.add_design_var('x', lower=0.0, upper=10.0)
    p.model.add_objective('obj')
    p.model.add_constraint('con1', upper=0.0)
    p.model.add_constraint('con2', upper=0.0)
    p.driver = make_driver('ipopt', print_level=0, print_results=False)
    p.setup()
    res = p.run_driver()
    assert res.success
    assert p.get_val('obj')[0] == pytest.approx(3.18339, abs=1e-4)
    assert p.get_val('z') == pytest.approx([1.9776, 0.0], abs=1e-3)
    assert p.get_val('x')[0] == pytest.approx(0.0, abs=1e-4)


def _scaled_problem(driver):
    p = paraboloid(lin={}, nl={'c': {'lower': 1.0, 'upper': 2.0, 'ref': 3.0}},
                   dv_scaling=({'ref': 10.0, 'ref0': 1.0}, {'scaler': 0.5, 'adder': 2.0}),
                   obj_scaling={'ref': 5.0})
    p.driver = driver
    p.setup()
    return p, p.run_driver()


def test_scaled_design_vars_and_double_sided_constraint_match_slsqp():
    # 1 <= x + y <= 2; the unconstrained optimum has x + y = -2/3, so x + y = 1 is active and
    # f = x^2 - 15x + 31 on it (hand derivation): x = 7.5, y = -6.5, f = -25.25.
    p_ip, r_ip = _scaled_problem(quiet())
    p_sl, r_sl = _scaled_problem(make_driver('slsqp', print_level=0, tol=1e-10, coloring=False))
    assert r_ip.success and r_sl.success
    for name, expected in (('x', 7.5), ('y', -6.5), ('f', -25.25)):
        assert p_ip.get_val(name)[0] == pytest.approx(expected, abs=1e-5)
        # IPOPT equals SLSQP (same scaled problem) to well within both tolerances
        assert p_ip.get_val(name)[0] == pytest.approx(p_sl.get_val(name)[0], abs=1e-5)
    assert r_ip.objective == pytest.approx(-25.25, abs=1e-5)
    assert r_ip.objective_scaled == pytest.approx(-25.25 / 5.0, abs=1e-6)  # ref=5 on f


def brachistochrone(num_segments, driver):
    return _brachistochrone(num_segments, driver)[0]


def test_brachistochrone_and_sparsity_structure(tmp_path):
    seen = []
    p = brachistochrone(20, make_driver('ipopt', print_level=0, print_results=False,
                                        iter_callback=seen.append))
    p.driver.add_recorder(om.SqliteRecorder(str(tmp_path / 'cases.sql')))
    res = p.run_driver()
    assert res.success
    # t_f = 1.8016 s: Dymos brachistochrone documentation
    assert p.get_val('traj.phase0.timeseries.time')[-1, 0] == pytest.approx(1.8016, abs=1e-3)

    # structure handed to IPOPT == the total coloring's nonzeros minus the objective row
    col = p.driver._coloring_info.coloring
    nzr, nzc = np.asarray(col._nzrows), np.asarray(col._nzcols)
    keep = nzr > 0
    expected = set(zip((nzr[keep] - 1).tolist(), nzc[keep].tolist()))
    info = p.driver.nlp_info
    got = list(zip(info['jac_rows'].tolist(), info['jac_cols'].tolist()))
    assert len(got) == len(set(got)) == len(expected) and set(got) == expected
    assert info['nnz'] < 0.05 * info['m'] * info['n']  # sparse (coloring says 2.7% nonzero)

    # the extracted (driver-scaled) values equal OpenMDAO's dense scaled totals at x*
    J = p.compute_totals(of=p.driver._get_ordered_nl_responses(),
                         wrt=list(p.driver._designvars), return_format='array',
                         driver_scaling=True).copy()
    p.driver._x_lin = None
    assert p.driver._linearize(p.driver._x_eval)
    vals = p.driver._jvals
    assert np.allclose(vals, J[1:][info['jac_rows'], info['jac_cols']], rtol=1e-12, atol=1e-14)
    assert np.allclose(p.driver._grad, J[0], rtol=1e-12, atol=1e-14)  # objective scaler 10
    mask = np.ones(J[1:].shape, dtype=bool)
    mask[info['jac_rows'], info['jac_cols']] = False
    assert np.abs(J[1:][mask]).max() == 0.0  # nothing outside the pattern

    # iteration callback: one call per IPOPT iteration incl. iteration 0
    assert [s['iteration'] for s in seen] == list(range(res.iter_count + 1))
    assert set(seen[-1]) >= {'iteration', 'objective', 'inf_pr', 'inf_du', 'step'}
    assert seen[-1]['objective'] == pytest.approx(10 * 1.8016, abs=1e-2)  # scaled obj

    # recorder: driver cases present, last one is the optimum
    cr = om.CaseReader(str(tmp_path / 'cases.sql'))
    cases = cr.list_cases('driver', out_stream=None)
    assert len(cases) == res.model_evals  # every model evaluation recorded
    last = cr.get_case(cases[-1])
    assert np.ravel(last.get_objectives()['traj.phase0.t'])[0] == pytest.approx(1.8016, abs=1e-3)


class _Guarded(om.ExplicitComponent):
    """f = (x - 2)^2, but the 'analysis' fails for x > 3 (counts the failures)."""

    def setup(self):
        self.add_input('x', 0.0)
        self.add_output('f', 0.0)
        self.declare_partials('f', 'x')
        self.failures = 0

    def compute(self, inputs, outputs):
        if inputs['x'][0] > 3.0:
            self.failures += 1
            raise om.AnalysisError('x outside the analysable range')
        outputs['f'] = (inputs['x'] - 2.0) ** 2

    def compute_partials(self, inputs, J):
        J['f', 'x'] = 2.0 * (inputs['x'] - 2.0)


def test_analysis_error_backs_off():
    p = om.Problem(reports=None)
    p.model.add_subsystem('ivc', om.IndepVarComp('x', -6.0), promotes=['*'])
    comp = p.model.add_subsystem('g', _Guarded(), promotes=['*'])
    p.model.add_design_var('x', lower=-10.0, upper=10.0)
    p.model.add_objective('f')
    p.driver = quiet()
    p.setup()
    res = p.run_driver()
    assert comp.failures >= 1  # IPOPT's first full step lands in x > 3
    assert res.success
    assert p.get_val('x')[0] == pytest.approx(2.0, abs=1e-4)  # argmin of (x-2)^2


def test_max_iter_reports_not_converged():
    p = brachistochrone(5, make_driver('ipopt', print_level=0, print_results=False,
                                       max_iter=3))
    res = p.run_driver()
    assert res.status == 'not_converged'
    assert res.ipopt_status == -1  # IPOPT Maximum_Iterations_Exceeded
    assert res.success is False
    assert res.iter_count == 3
    assert p.driver.get_exit_status() == 'FAIL (not_converged)'


def test_not_converged_keeps_the_best_feasible_iterate():
    """Brachistochrone, 5 segments, 4 iterations (measured history on the pyOptSparse/IPOPT
    defaults: iterate 3 objective 18.04276 at inf_pr 2.1e-7, iterate 4 18.01412 at 4.6e-3):
    with best_feasible_tol 1e-3 the
    run ends at iterate 3, still not_converged; with None at the last iterate."""
    out = {}
    for tol in (1e-3, None):
        hist = []
        p = brachistochrone(5, make_driver('ipopt', print_level=0, print_results=False, max_iter=4,
                                           best_feasible_tol=tol, iter_callback=hist.append))
        res = p.run_driver()
        assert res.status == 'not_converged'
        out[tol] = (res, {h['iteration']: h for h in hist})
    res, hist = out[1e-3]
    assert hist[4]['inf_pr'] > 1e-3 and hist[3]['inf_pr'] <= 1e-3  # the case this test is about
    assert res.best_feasible_iteration == 3 and 'best feasible iterate (3' in res.ipopt_message
    assert res.objective_scaled == pytest.approx(hist[3]['objective'], rel=1e-12)
    res, hist = out[None]
    assert res.best_feasible_iteration is None
    assert res.objective_scaled == pytest.approx(hist[4]['objective'], rel=1e-12)


class _Interrupting(om.ExplicitComponent):
    """f = (x-3)^2 + (y+1)^2 that raises KeyboardInterrupt on evaluation number `at`."""

    def initialize(self):
        self.options.declare('at', types=int)

    def setup(self):
        self.add_input('x', 0.0)
        self.add_input('y', 0.0)
        self.add_output('f', 0.0)
        self.declare_partials('f', ['x', 'y'])
        self.calls = 0

    def compute(self, inputs, outputs):
        self.calls += 1
        if self.calls == self.options['at']:
            raise KeyboardInterrupt
        outputs['f'] = (inputs['x'] - 3.0) ** 2 + (inputs['y'] + 1.0) ** 2

    def compute_partials(self, inputs, J):
        J['f', 'x'] = 2.0 * (inputs['x'] - 3.0)
        J['f', 'y'] = 2.0 * (inputs['y'] + 1.0)


@pytest.mark.parametrize('where', ['model', 'callback'])
def test_ctrl_c_stops_cleanly_and_records_last_iterate(tmp_path, where):
    p = om.Problem(reports=None)
    ivc = p.model.add_subsystem('ivc', om.IndepVarComp(), promotes=['*'])
    ivc.add_output('x', 0.0)
    ivc.add_output('y', 0.0)
    p.model.add_subsystem('f', _Interrupting(at=4 if where == 'model' else 10 ** 6),
                          promotes=['*'])
    p.model.add_design_var('x', lower=-10.0, upper=10.0)
    p.model.add_design_var('y', lower=-10.0, upper=10.0)
    p.model.add_objective('f')

    def cb(info):
        if where == 'callback' and info['iteration'] == 2:
            raise KeyboardInterrupt

    p.driver = quiet(iter_callback=cb)
    p.driver.add_recorder(om.SqliteRecorder(str(tmp_path / 'c.sql')))
    p.setup()
    res = p.run_driver()  # must return, not raise
    assert res.status == 'interrupted' and res.success is False
    assert 'Interrupted' in res.ipopt_message
    cr = om.CaseReader(str(tmp_path / 'c.sql'))
    last = cr.get_case(cr.list_cases('driver', out_stream=None)[-1])
    # the model is left at the last accepted IPOPT iterate, consistently evaluated, and that
    # point is the last recorded case
    x, y = p.get_val('x')[0], p.get_val('y')[0]
    assert np.allclose([x, y], p.driver._last_x, rtol=0.0, atol=0.0)
    assert res.objective == pytest.approx((x - 3.0) ** 2 + (y + 1.0) ** 2, rel=1e-14)
    assert last.get_design_vars()['x'][0] == pytest.approx(x, abs=0.0)
    assert last.get_objectives()['f'][0] == pytest.approx(res.objective, rel=1e-14)


def test_constraint_without_design_vars_is_dropped():
    p = paraboloid(lin={'w': {'upper': 10.0}})
    p.model.add_subsystem('k', om.ExecComp('k = 2.0'))
    p.model.add_constraint('k.k', upper=5.0)
    p.driver = quiet()
    p.setup()
    with pytest.warns(UserWarning, match=r"k\.k.*do not depend on any design variables"):
        res = p.run_driver()
    assert res.success and 'k.k' not in p.driver.nlp_info['g_names']
    assert res.objective == pytest.approx(-70.0 / 3.0, abs=1e-6)  # as the test above


def test_make_driver_names_and_settings():
    d = make_driver('ipopt', tol=1e-9, max_iter=50, print_level=0, mu_init=1e-3,
                    opt_settings={'max_cpu_time': 10.0})
    assert isinstance(d, IpoptDriver)
    assert d.options['tol'] == 1e-9 and d.options['max_iter'] == 50
    assert d.opt_settings == {'mu_init': 1e-3, 'max_cpu_time': 10.0}  # unknown -> IPOPT
    assert d._coloring_info.dynamic  # declare_coloring() called
    s = make_driver('SLSQP', max_iter=7, tol=1e-8)
    assert isinstance(s, om.ScipyOptimizeDriver)
    assert s.options['maxiter'] == 7 and s.options['optimizer'] == 'SLSQP'
    with pytest.raises(UnknownDriver, match="Unknown driver 'snopt'.*ipopt"):
        make_driver('snopt')
    with pytest.raises(LvmdoError):
        make_driver('slsqp', iter_callback=print)


#: what the driver gives IPOPT whatever the settings: infinite-bound markers (IPOPT's own default
#: values, stated because the driver maps inf to them) and sb (banner, from print_level)
_ALWAYS = {'nlp_lower_bound_inf': -1e19, 'nlp_upper_bound_inf': 1e19, 'sb': 'yes'}


def test_ipopt_starts_from_the_pyoptsparse_defaults():
    """With no settings IPOPT gets exactly what om.pyOptSparseDriver(optimizer='IPOPT') adds to
    IPOPT's defaults: OpenMDAO's DEFAULT_OPT_SETTINGS['IPOPT'] (limited-memory Hessian,
    user-scaling, mumps) and pyOptSparse's print_level 0 (pyoptsparse/pyIPOPT/pyIPOPT.py,
    _getDefaultOptions); nothing of lvmdo's own (no mu_strategy, bound_mult_init_method, tol,
    acceptable_tol, max_iter). opt_settings names win over everything, as in pyOptSparseDriver."""
    from openmdao.drivers.pyoptsparse_driver import DEFAULT_OPT_SETTINGS

    opts = make_driver('ipopt')._ipopt_options()
    assert opts == {**_ALWAYS, **DEFAULT_OPT_SETTINGS['IPOPT'], 'print_level': 0}
    d = make_driver('ipopt', opt_settings={'mu_strategy': 'adaptive', 'linear_solver': 'ma27',
                                           'nlp_scaling_method': 'gradient-based'})
    assert d._ipopt_options() == {**_ALWAYS, 'hessian_approximation': 'limited-memory',
                                  'print_level': 0, 'mu_strategy': 'adaptive',
                                  'linear_solver': 'ma27', 'nlp_scaling_method': 'gradient-based'}
    assert make_driver('ipopt').options['best_feasible_tol'] is None  # the last iterate, as pyOptSparse


def test_study_driver_adds_the_study_preferences():
    """A study's driver: its tol/max_iter/print_level, STUDY_IPOPT_SETTINGS, best_feasible_tol
    1e-6; driver.settings override them."""
    from lvmdo.study.schema import DriverSpec

    opts = make_study_driver(DriverSpec())._ipopt_options()
    assert {k: opts[k] for k in STUDY_IPOPT_SETTINGS} == STUDY_IPOPT_SETTINGS
    assert (opts['tol'], opts['max_iter'], opts['print_level']) == (1e-6, 500, 0)
    d = make_study_driver(DriverSpec(settings={'bound_mult_init_method': 'constant', 'mu_init': 0.1}))
    opts = d._ipopt_options()
    assert opts['bound_mult_init_method'] == 'constant' and opts['mu_init'] == 0.1
    assert opts['mu_strategy'] == STUDY_IPOPT_SETTINGS['mu_strategy']
    assert d.options['best_feasible_tol'] == 1e-6 and d.options['print_results'] is False
    slsqp = make_study_driver(DriverSpec(name='slsqp'))  # the IPOPT preferences are IPOPT's only
    assert 'mu_strategy' not in slsqp.opt_settings and slsqp.options['maxiter'] == 500


@pytest.mark.skipif(pyoptsparse_available(), reason='pyoptsparse is installed here')
def test_make_driver_pyoptsparse_missing():
    with pytest.raises(DriverNotAvailable, match=r'conda install -c conda-forge pyoptsparse'):
        make_driver('pyoptsparse:SNOPT')
    with pytest.raises(ValueError):  # DriverNotAvailable is a ValueError too
        make_driver('pyoptsparse:IPOPT')


def _lvmdo_imports(path):
    """Every lvmdo module a source file imports, at any scope (function-level imports too)."""
    import ast

    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith('lvmdo'):
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith('lvmdo'))
    return out


def test_study_driver_lives_with_the_drivers():
    """make_study_driver is in lvmdo.drivers, which imports nothing of the study layers above it,
    so approaches.trajectory_study -> trajectory.strategy no longer comes back
    (trajectory.strategy imported make_study_driver from approaches.trajectory_study)."""
    from pathlib import Path

    import lvmdo
    root = Path(lvmdo.__file__).parent
    strategy = _lvmdo_imports(root / 'trajectory' / 'strategy.py')
    assert not any(m.startswith('lvmdo.approaches') for m in strategy), strategy
    for path in (root / 'drivers').glob('*.py'):
        above = {m for m in _lvmdo_imports(path)
                 if (m.split('.') + [''])[1] in ('approaches', 'trajectory', 'study', 'pipeline', 'cli')}
        assert not above, (path.name, above)


def test_warm_start_from_a_solved_problem_converges_at_once():
    """IpoptDriver.warm_start: the brachistochrone solved cold, then a second problem started at
    that optimum with its constraint and bound multipliers (warm_start_from) converges in a few
    iterations to the same t_f (Dymos documentation: 1.8016 s), where a cold start from the same
    point takes about as many iterations as from the guess (the barrier starts again at mu = 0.1).
    A driver that has not solved, or has no bound multipliers, gives no warm start.
    Measured (Dec 2026): 13 iterations from the guess; from the optimum 2 warm, 20 cold."""
    from lvmdo.drivers.ipopt_driver import warm_start_from
    from lvmdo.trajectory.strategy import copy_design_values

    first = brachistochrone(10, quiet(tol=1e-8))
    assert warm_start_from(first.driver, mu=1e-9) is None  # not solved yet
    assert first.run_driver().success
    cold_iters = first.driver.result.iter_count
    ws = warm_start_from(first.driver, mu=1e-9)
    assert set(ws['bounds']) == set(first.driver._designvars)
    assert all(np.all(zl >= 0) and np.all(zu >= 0) for zl, zu in ws['bounds'].values())

    def restart(warm):
        p = brachistochrone(10, quiet(tol=1e-8))
        copy_design_values(first, p)
        p.driver.warm_start = warm
        assert p.run_driver().success
        return p

    warm, cold = restart(ws), restart(None)
    tf = warm.get_val('traj.phase0.timeseries.time')[-1, 0]
    assert tf == pytest.approx(1.8016, abs=1e-3)
    assert tf == pytest.approx(first.get_val('traj.phase0.timeseries.time')[-1, 0], rel=1e-7)
    assert warm.driver.result.iter_count <= 3 < cold.driver.result.iter_count
    assert cold.driver.result.iter_count >= cold_iters // 3
    assert warm_start_from(om.ScipyOptimizeDriver(), mu=1e-9) is None
