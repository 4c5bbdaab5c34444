"""An OpenMDAO driver that solves with IPOPT through cyipopt's low-level ``cyipopt.Problem``.

All vectors handed to IPOPT are in driver-scaled space (ref/ref0/scaler/adder), like
pyOptSparseDriver. The constraint Jacobian structure is the total coloring's nonzero
pattern (``declare_coloring`` / ``use_fixed_coloring``); linear constraints
(``linear=True``) get their Jacobian computed once.
"""
import time

import cyipopt
import numpy as np
from openmdao.core.analysis_error import AnalysisError
from openmdao.core.driver import Driver, RecordingDebugging
from openmdao.utils.om_warnings import DriverWarning, issue_warning
from openmdao.vectors.optimizer_vector import OptimizerVector

from lvmdo.drivers._layout import IPOPT_INF, LinearBlock, SparseTotals, ipopt_bounds, voi_size
from lvmdo.drivers.names import ipopt_value as _ipopt_value
from lvmdo.drivers.result import INTERRUPTED, NOT_CONVERGED, IpoptResult, classify_status, ipopt_code_name

#: What ``om.pyOptSparseDriver(optimizer='IPOPT')`` gives IPOPT on top of IPOPT's own defaults,
#: and so what this driver starts from (``opt_settings`` and the options below override it):
#:
#: - ``hessian_approximation``, ``nlp_scaling_method``, ``linear_solver``: OpenMDAO's
#:   ``DEFAULT_OPT_SETTINGS['IPOPT']`` (openmdao/drivers/pyoptsparse_driver.py), applied when the
#:   user's opt_settings do not name them; cyipopt also sets the limited-memory Hessian itself when
#:   the problem object has no ``hessian`` callback, as pyOptSparse's has not. 'user-scaling' with
#:   no scaling factors given (pyOptSparse gives none) is IPOPT without its own NLP scaling: the
#:   problem is seen in OpenMDAO's driver scaling (ref/ref0/scaler/adder), as here.
#: - ``print_level``, ``sb``, ``linear_solver``: pyOptSparse's IPOPT defaults
#:   (pyoptsparse/pyIPOPT/pyIPOPT.py, ``_getDefaultOptions``); its ``file_print_level``,
#:   ``print_user_options`` and ``output_file`` only write IPOPT.out (see the option output_file).
#:
#: Everything else (tol 1e-8, acceptable_tol 1e-6, max_iter 3000, mu_strategy monotone,
#: bound_mult_init_method constant, ...) is IPOPT's default. The settings lvmdo's studies prefer
#: are in :mod:`lvmdo.drivers.study_driver`.
PYOPTSPARSE_DEFAULTS = {
    'hessian_approximation': 'limited-memory',
    'nlp_scaling_method': 'user-scaling',
    'linear_solver': 'mumps',
    'print_level': 0,
}


class IpoptDriver(Driver):
    """Gradient-based optimization of an OpenMDAO problem with IPOPT (cyipopt).

    A drop-in for ``om.pyOptSparseDriver(optimizer='IPOPT')``: IPOPT starts from its own
    defaults plus :data:`PYOPTSPARSE_DEFAULTS`. Any IPOPT option can be given through the
    ``opt_settings`` dict attribute (the same names pyOptSparse passes on to IPOPT); it
    overrides the declared options. An option declared here whose value is None is not given to
    IPOPT (IPOPT's default holds). Results are in ``self.result`` (an
    :class:`~lvmdo.drivers.result.IpoptResult`).
    """

    _inf_bound = IPOPT_INF

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        s = self.supports
        s['optimization'] = True
        s['inequality_constraints'] = True
        s['equality_constraints'] = True
        s['two_sided_constraints'] = True
        s['linear_constraints'] = True
        s['simultaneous_derivatives'] = True
        s['total_jac_sparsity'] = True
        s['gradients'] = True
        s['multiple_objectives'] = False
        s['integer_design_vars'] = False
        s['distributed_design_vars'] = False
        s['linear_only_designvars'] = False
        s._read_only = True
        self.opt_settings = {}
        self.result = IpoptResult(self)
        #: after a run: n, m, nnz, jac_rows, jac_cols (the structure given to IPOPT), g_names
        self.nlp_info = {}
        self._nlp = None
        #: an IPOPT warm start from an earlier solve of a problem sharing variables and
        #: constraints (a strategy's previous step): None, or a :func:`warm_start_from` dict
        #: ('constraints' {name: multipliers}, 'bounds' {design var: (z_L, z_U)}, 'mu': the
        #: barrier parameter to start from, optional 'push'); the start x is the model's as always
        self.warm_start = None

    def _declare_options(self):
        o = self.options
        o.declare('tol', default=None, types=float, lower=0.0, allow_none=True,
                  desc='IPOPT tol (scaled NLP error for convergence; None: IPOPT default 1e-8)')
        o.declare('acceptable_tol', default=None, types=float, lower=0.0, allow_none=True,
                  desc='IPOPT acceptable_tol (None: IPOPT default 1e-6)')
        o.declare('constr_viol_tol', default=None, types=float, allow_none=True,
                  desc='IPOPT constr_viol_tol (None: IPOPT default 1e-4)')
        o.declare('max_iter', default=None, types=int, lower=0, allow_none=True,
                  desc='IPOPT max_iter (None: IPOPT default 3000)')
        o.declare('max_wall_time', default=None, types=float, allow_none=True,
                  desc='IPOPT max_wall_time in seconds (None: unlimited)')
        o.declare('print_level', default=PYOPTSPARSE_DEFAULTS['print_level'], types=int,
                  lower=0, upper=12,
                  desc='IPOPT print_level (pyOptSparse default 0: silent); >= 6 also prints '
                       'its banner')
        o.declare('hessian_approximation', default=PYOPTSPARSE_DEFAULTS['hessian_approximation'],
                  values=['limited-memory'],
                  desc='IPOPT hessian_approximation (no exact Hessians from OpenMDAO)')
        o.declare('mu_strategy', default=None, values=[None, 'monotone', 'adaptive'],
                  desc='IPOPT mu_strategy (None: IPOPT default monotone)')
        o.declare('nlp_scaling_method', default=PYOPTSPARSE_DEFAULTS['nlp_scaling_method'],
                  values=['none', 'user-scaling', 'gradient-based', 'equilibration-based'],
                  desc="IPOPT nlp_scaling_method (pyOptSparseDriver's user-scaling: the "
                       "driver-scaled problem as it is)")
        o.declare('bound_mult_init_method', default=None,
                  values=[None, 'constant', 'mu-based', 'm-ampl'],
                  desc='IPOPT bound_mult_init_method (None: IPOPT default constant)')
        o.declare('linear_solver', default=PYOPTSPARSE_DEFAULTS['linear_solver'], types=str,
                  allow_none=True,
                  desc='IPOPT linear_solver (pyOptSparse: mumps; None: the build default)')
        o.declare('output_file', default=None, types=str, allow_none=True,
                  desc='IPOPT output_file (written at file_print_level = print_level)')
        o.declare('iter_callback', default=None, allow_none=True,
                  check_valid=_check_callable,
                  desc='Called after each IPOPT iteration with a dict: iteration, objective, '
                       'inf_pr, inf_du, mu, step (alpha_pr), alpha_du, ls_trials, '
                       'restoration. Returning False stops the solve (status interrupted).')
        o.declare('print_results', default=True, types=bool,
                  desc='Print a one-line outcome after the solve')
        o.declare('best_feasible_tol', default=None, allow_none=True, types=float,
                  desc='A solve that does not converge ends at the best (lowest objective) '
                       'iterate whose scaled constraint violation was <= this, if the '
                       'last iterate is worse or less feasible; the status stays not_converged '
                       'and the message says which iterate it is. None (as pyOptSparseDriver): '
                       'the last iterate.')

    def _get_name(self):
        return 'IPOPT'

    def _setup_driver(self, problem):
        super()._setup_driver(problem)
        if len(self._objs) != 1:
            raise RuntimeError(f'{self.msginfo}: IpoptDriver needs exactly one objective, '
                               f'got {len(self._objs)}.')
        obj = next(iter(self._objs.values()))
        if voi_size(obj) != 1:
            raise RuntimeError(f'{self.msginfo}: the objective must be a scalar '
                               f'(size {voi_size(obj)}).')

    # ------------------------------------------------------------------ run
    def run(self):
        """Solve with IPOPT. Returns the OpenMDAO failure flag (True if not successful)."""
        self.result.reset()
        self._ipopt_iter_final = 0
        prob = self._problem()
        model = prob.model
        self.iter_count = 0
        self._total_jac = None
        self._total_jac_linear = None
        self._check_for_missing_objective()
        self._check_for_invalid_desvar_values()

        with RecordingDebugging(self._get_name(), self.iter_count, self):
            with model._relevance.nonlinear_active('iter'):
                self._run_solve_nonlinear()
            self.iter_count += 1

        self._drop_constraints_without_dvs()
        coloring = prob.get_total_coloring(self._coloring_info, run_model=False)
        if coloring is None:
            coloring = self._coloring_info.coloring
        self._build_layout(coloring)

        nlp = cyipopt.Problem(n=int(self._n), m=int(self._m), problem_obj=_Callbacks(self),
                              lb=self._xl, ub=self._xu, cl=self._cl, cu=self._cu)
        self._nlp = nlp
        for key, val in self._ipopt_options().items():
            try:
                nlp.add_option(key, val)
            except TypeError as exc:
                version = '.'.join(map(str, cyipopt.IPOPT_VERSION))
                raise ValueError(f'{self.msginfo}: IPOPT {version} rejected option '
                                 f'{key}={val!r} (see the message IPOPT printed).') from exc

        x0 = self._x0.copy()
        warm = {}
        if self.warm_start is not None:
            warm = self._warm_start_vectors(self.warm_start)
            for key, val in self._warm_start_options(self.warm_start).items():
                if key not in self.opt_settings:
                    nlp.add_option(key, _ipopt_value(val))
        t0 = time.perf_counter()
        info = None
        try:
            _, info = nlp.solve(x0, **warm)
        except KeyboardInterrupt:
            self._interrupted = True
        finally:
            self._wall = time.perf_counter() - t0
            self._nlp = None
        return self._finish(info)

    def _warm_start_vectors(self, ws):
        """lagrange, zl, zu in this NLP's order from the multipliers of an earlier solve, matched
        by name and size; a constraint or bound without one starts as IPOPT's mu-based
        initialisation would (0 for a constraint, mu / slack for a finite bound)."""
        mu = float(ws['mu'])
        lam = np.zeros(self._m)
        for name, sl in self._g_slices.items():
            val = ws['constraints'].get(name)
            if val is not None and np.size(val) == sl.stop - sl.start:
                lam[sl] = val
        finite_l, finite_u = self._xl > -IPOPT_INF, self._xu < IPOPT_INF
        zl = np.where(finite_l, mu / np.maximum(self._x0 - self._xl, 1e-8), 0.0)
        zu = np.where(finite_u, mu / np.maximum(self._xu - self._x0, 1e-8), 0.0)
        for name, sl in self._x_slices.items():
            val = ws['bounds'].get(name)
            if val is not None and np.size(val[0]) == sl.stop - sl.start:
                zl[sl] = np.where(finite_l[sl], val[0], 0.0)
                zu[sl] = np.where(finite_u[sl], val[1], 0.0)
        return dict(lagrange=lam, zl=zl, zu=zu)

    @staticmethod
    def _warm_start_options(ws):
        """IPOPT's warm-start options: the given point and multipliers are moved off their
        bounds by at most ``push`` (IPOPT's defaults, 1e-3, would undo most of the start)."""
        push = float(ws.get('push', 1e-6))
        return {'warm_start_init_point': 'yes', 'mu_init': float(ws['mu']),
                'warm_start_bound_push': push, 'warm_start_bound_frac': push,
                'warm_start_slack_bound_push': push, 'warm_start_slack_bound_frac': push,
                'warm_start_mult_bound_push': push}

    def _drop_constraints_without_dvs(self):
        """Remove constraints no design variable influences (as pyOptSparseDriver does)."""
        no_dv = self._problem().model._relevance._no_dv_responses
        bad = [n for n, m in self._cons.items() if m['source'] in no_dv]
        if not bad:
            return
        issue_warning(f"Constraint(s) {sorted(bad)} do not depend on any design variables and "
                      "were not added to the optimization.", category=DriverWarning)
        for name in bad:
            del self._cons[name]
            del self._responses[name]
        # the constraint vector and the cached scaled bounds were built with the old set
        self._vectors['constraint'] = OptimizerVector.create_from_model(
            voi_type='constraint', driver=self, driver_scaling=False)
        self._autoscaler._scaled_bounds['constraint'] = \
            self._autoscaler._compute_scaled_bounds('constraint')

    def _build_layout(self, coloring):
        """x, bounds, g ordering, Jacobian structure and the linear block."""
        dvs = self._designvars
        dv_bounds = self._autoscaler.get_bounds_scaling('design_var')
        con_bounds = self._autoscaler.get_bounds_scaling('constraint')
        x0 = self.get_design_var_values()
        self._x0 = np.concatenate([np.atleast_1d(x0[n]).ravel() for n in dvs]).astype(float)
        self._n = self._x0.size
        lo, hi = zip(*(ipopt_bounds(dv_bounds[n].lower, dv_bounds[n].upper, voi_size(m))
                       for n, m in dvs.items()))
        self._xl, self._xu = np.concatenate(lo), np.concatenate(hi)
        sizes = np.cumsum([0] + [voi_size(m) for m in dvs.values()])
        self._x_slices = {n: slice(a, b) for n, a, b in zip(dvs, sizes[:-1], sizes[1:])}

        self._obj_name = next(iter(self._objs))
        self._nl_names = [n for n in self._get_ordered_nl_responses() if n in self._cons]
        self._lin_names = [n for n, m in self._cons.items() if m['linear']]
        g_names = self._nl_names + self._lin_names
        cl, cu, self._g_slices, start = [], [], {}, 0
        for name in g_names:
            size = voi_size(self._cons[name])
            b = con_bounds[name]
            if b.equals is not None:
                lo_, hi_ = ipopt_bounds(b.equals, b.equals, size)
            else:
                lo_, hi_ = ipopt_bounds(b.lower, b.upper, size)
            cl.append(lo_)
            cu.append(hi_)
            self._g_slices[name] = slice(start, start + size)
            start += size
        self._m = start
        self._cl = np.concatenate(cl) if cl else np.zeros(0)
        self._cu = np.concatenate(cu) if cu else np.zeros(0)

        nl_metas = [self._cons[n] for n in self._nl_names]
        if coloring is None and sum(voi_size(m) for m in nl_metas) * self._n > 100000:
            issue_warning(f'{self.msginfo}: no total coloring; IPOPT gets a dense constraint '
                          'Jacobian. Call driver.declare_coloring().', category=DriverWarning)
        self._sparse = SparseTotals(self._objs[self._obj_name], nl_metas,
                                    list(dvs.values()), coloring, driver_scaled=False)
        self._m_nl = self._sparse.m
        rows, cols = [self._sparse.rows], [self._sparse.cols]
        self._lin = None
        if self._lin_names:
            A = self._compute_totals(of=self._lin_names, wrt=list(dvs), return_format='array')
            vals = self.get_constraint_values(lintype='linear')
            self._lin = LinearBlock(A, np.concatenate([vals[n] for n in self._lin_names]),
                                    self._x0, self._m_nl)
            rows.append(self._lin.rows + self._m_nl)
            cols.append(self._lin.cols)
        self._jrows = np.concatenate(rows).astype(np.int32)
        self._jcols = np.concatenate(cols).astype(np.int32)
        self._jvals = np.zeros(self._jrows.size)
        if self._lin is not None:
            self._jvals[self._sparse.nnz:] = self._lin.vals
        self.nlp_info = dict(n=int(self._n), m=int(self._m), nnz=int(self._jrows.size),
                             jac_rows=self._jrows.copy(), jac_cols=self._jcols.copy(),
                             g_names=list(g_names), g_slices=dict(self._g_slices),
                             colored=coloring is not None)

        # evaluation caches and bookkeeping
        self._x_eval = None      # x at which the model was last run
        self._eval_ok = False
        self._f = 0.0
        self._g = np.zeros(self._m)
        self._x_lin = None       # x at which grad/jac were last computed
        self._nl_total_jac = None
        self._grad = np.zeros(self._n)
        self._interrupted = False
        self._user_stop = False
        self._ipopt_iter = 0
        self._last_x = self._x0.copy()
        self._last_mult_g = np.zeros(self._m)
        self._best = None  # (objective, iteration, x, mult_g) of the best feasible iterate
        self._last_info = None  # (objective, inf_pr) of the last iterate
        self._timing = {'model_s': 0.0, 'model_n': 0, 'totals_s': 0.0, 'totals_n': 0,
                        'extract_s': 0.0, 'extract_n': 0}

    def _ipopt_options(self):
        o = self.options
        opts = {'print_level': o['print_level'],
                'hessian_approximation': o['hessian_approximation'],
                'nlp_scaling_method': o['nlp_scaling_method'],
                'nlp_lower_bound_inf': -1e19, 'nlp_upper_bound_inf': 1e19,
                'sb': 'no' if o['print_level'] >= 6 else 'yes'}
        for key in ('tol', 'acceptable_tol', 'constr_viol_tol', 'max_iter', 'max_wall_time',
                    'mu_strategy', 'bound_mult_init_method', 'linear_solver', 'output_file'):
            if o[key] is not None:
                opts[key] = o[key]
        if o['output_file'] is not None:
            opts['file_print_level'] = max(o['print_level'], 5)
        opts.update(self.opt_settings)
        return {k: _ipopt_value(v) for k, v in opts.items()}

    # ------------------------------------------------------------ evaluation
    def _evaluate(self, x):
        """Run the model at driver-scaled x unless it was the last point run."""
        if self._x_eval is not None and np.array_equal(x, self._x_eval):
            return self._eval_ok
        model = self._problem().model
        t0 = time.perf_counter()
        self._x_eval = self._x_lin = None  # an interrupted run leaves the model state unknown
        self._vectors['design_var'].set_data(x, driver_scaling=True)
        self._set_design_vars(driver_scaling=True)
        ok = True
        with RecordingDebugging(self._get_name(), self.iter_count, self):
            self.iter_count += 1
            try:
                with model._relevance.nonlinear_active('iter'):
                    self._run_solve_nonlinear()
            except AnalysisError:
                model._clear_iprint()
                ok = False
        self._x_eval = x.copy()
        self._eval_ok = ok
        if ok:
            self._f = float(self.get_objective_values()[self._obj_name][0])
            if self._nl_names:
                cons = self.get_constraint_values(lintype='nonlinear')
                for name in self._nl_names:
                    self._g[self._g_slices[name]] = cons[name]
            if self._lin is not None:
                self._g[self._m_nl:] = self._lin.values(x)
            ok = bool(np.isfinite(self._f) and np.all(np.isfinite(self._g)))
            self._eval_ok = ok
        self._timing['model_s'] += time.perf_counter() - t0
        self._timing['model_n'] += 1
        return ok

    def _linearize(self, x):
        """Objective gradient and constraint Jacobian values at x (cached)."""
        if self._x_lin is not None and np.array_equal(x, self._x_lin):
            return True
        if not self._evaluate(x):
            return False
        t0 = time.perf_counter()
        # our totals are unscaled (scaling is applied to the nonzeros only): keep that
        # _TotalJacInfo private so driver._compute_totals() callers still get scaled ones
        saved, self._total_jac = self._total_jac, self._nl_total_jac
        try:
            totals = self._compute_totals(of=[self._obj_name] + self._nl_names,
                                          wrt=list(self._designvars), return_format='array',
                                          driver_scaling=False)
        except AnalysisError:
            self._problem().model._clear_iprint()
            return False
        finally:
            self._nl_total_jac, self._total_jac = self._total_jac, saved
        t1 = time.perf_counter()
        grad, jac = self._sparse.extract(totals)
        self._grad[:] = grad
        self._jvals[:self._sparse.nnz] = jac
        t2 = time.perf_counter()
        tm = self._timing
        tm['totals_s'] += t1 - t0
        tm['extract_s'] += t2 - t1
        tm['totals_n'] += 1
        tm['extract_n'] += 1
        self._x_lin = x.copy()
        return bool(np.all(np.isfinite(self._grad)) and np.all(np.isfinite(self._jvals)))

    # ----------------------------------------------------------------- finish
    def _finish(self, info):
        """Put the final point in the model (recorded) and fill self.result."""
        res = self.result
        if info is not None:
            x, code = np.asarray(info['x'], dtype=float), int(info['status'])
            message = info['status_msg']
            message = message.decode() if isinstance(message, bytes) else str(message)
            mult_g = np.asarray(info['mult_g'], dtype=float)
            if code == 5 and self._interrupted:
                message = 'Interrupted (KeyboardInterrupt); last iterate kept. ' + message
        else:  # KeyboardInterrupt propagated out of cyipopt
            x, code, mult_g = self._last_x, None, self._last_mult_g
            message = 'Interrupted (KeyboardInterrupt); last accepted iterate kept.'
        status = INTERRUPTED if code is None else classify_status(code)
        best, last = self._best, self._last_info
        if (status == NOT_CONVERGED and best is not None and last is not None
                and (last[1] > self.options['best_feasible_tol'] or last[0] > best[0])):
            x, mult_g = best[2], best[3]
            message += (f' The best feasible iterate ({best[1]}, objective {best[0]:.10g}) is kept: '
                        f'the last had objective {last[0]:.10g}, violation {last[1]:.2e}.')
            res.best_feasible_iteration = best[1]
        self._evaluate(x)  # no-op if the model is already at x
        res.status = status
        res.ipopt_status = code
        res.ipopt_message = message
        res.wall_time = self._wall
        res.multipliers = {n: mult_g[s].copy() for n, s in self._g_slices.items()}
        if info is not None:
            zl, zu = np.asarray(info['mult_x_L'], dtype=float), np.asarray(info['mult_x_U'], dtype=float)
            res.bound_multipliers = {n: (zl[sl].copy(), zu[sl].copy()) for n, sl in self._x_slices.items()}
        if self._eval_ok:
            res.objective_scaled = self._f
            res.objective = float(self.get_objective_values(driver_scaling=False)
                                  [self._obj_name][0])
            viol = np.maximum(np.maximum(self._cl - self._g, self._g - self._cu), 0.0)
            res.max_constraint_violation = float(viol.max()) if viol.size else 0.0
        tm = dict(self._timing)
        tm['ipopt_iterations'] = self._ipopt_iter
        res.timing = tm
        self._ipopt_iter_final = self._ipopt_iter
        fail = status not in ('optimal', 'acceptable')
        if self.options['print_results'] and self._problem().comm.rank == 0:
            print(f'IPOPT {"FAILED" if fail else "finished"}: {status} '
                  f'({ipopt_code_name(code)}) after {self._ipopt_iter} iterations, '
                  f'objective {res.objective:.10g}, max violation '
                  f'{res.max_constraint_violation:.2e}, {self._wall:.3g} s')
        return fail

    def _update_result(self, result):
        """Called by OpenMDAO after run(): the iteration count is IPOPT's, not model runs."""
        result.iter_count = getattr(self, '_ipopt_iter_final', result.iter_count)

    def get_exit_status(self):
        """'SUCCESS' or 'FAIL' plus the IPOPT status."""
        base = 'SUCCESS' if self.result.success else 'FAIL'
        return f'{base} ({self.result.status})'


def warm_start_from(driver, mu: float, push: float = 1e-6):
    """The ``warm_start`` dict for a new :class:`IpoptDriver` from one that has solved (its
    result's constraint and bound multipliers, matched by name in the new problem), or None
    when ``driver`` is not lvmdo's IPOPT driver or has no multipliers."""
    res = getattr(driver, 'result', None)
    if not isinstance(driver, IpoptDriver) or res is None or not res.bound_multipliers:
        return None
    return {'constraints': dict(res.multipliers), 'bounds': dict(res.bound_multipliers),
            'mu': float(mu), 'push': float(push)}


class _Callbacks:
    """The problem object cyipopt calls; forwards to the driver, handles Ctrl-C."""

    def __init__(self, driver):
        self.d = driver

    def _guard(self):
        if self.d._interrupted:
            raise KeyboardInterrupt

    def _call(self, step, x, value):
        """Run ``step(x)`` (model evaluation or linearization) and return ``value()``.

        A failed evaluation becomes an IPOPT evaluation error (IPOPT cuts the step); a Ctrl-C
        is remembered so IPOPT is stopped cleanly at the next callback.
        """
        self._guard()
        try:
            ok = step(x)
        except KeyboardInterrupt:
            self.d._interrupted = True
            raise
        if not ok:
            raise cyipopt.CyIpoptEvaluationError()
        return value()

    def objective(self, x):
        return self._call(self.d._evaluate, x, lambda: self.d._f)

    def constraints(self, x):
        return self._call(self.d._evaluate, x, lambda: self.d._g)

    def gradient(self, x):
        return self._call(self.d._linearize, x, lambda: self.d._grad)

    def jacobian(self, x):
        return self._call(self.d._linearize, x, lambda: self.d._jvals)

    def jacobianstructure(self):
        return self.d._jrows, self.d._jcols

    def intermediate(self, alg_mod, iter_count, obj_value, inf_pr, inf_du, mu, d_norm,
                     regularization_size, alpha_du, alpha_pr, ls_trials):
        d = self.d
        try:
            d._ipopt_iter = int(iter_count)
            it = d._nlp.get_current_iterate() if d._nlp is not None else None
            if it is not None:
                d._last_x = np.array(it['x'], dtype=float)
                if d._m:
                    d._last_mult_g = np.array(it['mult_g'], dtype=float)
                tol = d.options['best_feasible_tol']
                # the largest driver-scaled bound violation at the iterate, as the result reports
                # it (IPOPT's inf_pr measures c(x) and d(x) - s against its slacks, in its own
                # scaling, and the callback's inf_pr is unscaled): the model is usually already
                # at the accepted trial point, so this is a cache hit
                viol = np.inf
                if tol is not None and alg_mod == 0 and d._evaluate(d._last_x):
                    v = np.maximum(np.maximum(d._cl - d._g, d._g - d._cu), 0.0)
                    viol = float(v.max()) if v.size else 0.0
                d._last_info = (float(obj_value), viol)
                if (tol is not None and viol <= tol
                        and (d._best is None or obj_value < d._best[0])):
                    d._best = (float(obj_value), int(iter_count), d._last_x.copy(), d._last_mult_g.copy())
            cb = d.options['iter_callback']
            if cb is not None:
                ret = cb({'iteration': int(iter_count), 'objective': float(obj_value),
                          'inf_pr': float(inf_pr), 'inf_du': float(inf_du), 'mu': float(mu),
                          'step': float(alpha_pr), 'alpha_du': float(alpha_du),
                          'ls_trials': int(ls_trials), 'restoration': alg_mod == 1})
                if ret is False:
                    d._user_stop = True
        except KeyboardInterrupt:
            d._interrupted = True
        return not (d._interrupted or d._user_stop)


def _check_callable(name, value):
    if value is not None and not callable(value):
        raise ValueError(f"Option '{name}' must be callable or None, got {value!r}.")
