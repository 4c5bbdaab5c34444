"""Benchmark: Dymos brachistochrone (Radau, order 3) with lvmdo's IPOPT driver vs SLSQP.

Usage: python benchmarks/drivers.py [--repeats N] [--segments 20 100] [--drivers ipopt slsqp]
Writes benchmarks/results/drivers.json. The known optimum is t_f = 1.8016 s. The total
coloring is computed once per mesh and given to both drivers (use_fixed_coloring); its cost
is reported separately as coloring_s.
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

os.environ.setdefault('OPENMDAO_REPORTS', '0')


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import peak_rss_mb, repeat, write_results  # noqa: E402

from lvmdo.drivers import make_driver  # noqa: E402
from lvmdo.drivers.examples import BRACHISTOCHRONE_TF as TF_KNOWN  # noqa: E402
from lvmdo.drivers.examples import brachistochrone


def _driver(name, coloring):
    if name == 'ipopt':
        # IPOPT's own defaults (the drop-in for pyOptSparseDriver) at SLSQP's tolerance
        d = make_driver('ipopt', coloring=False, tol=1e-6, print_results=False)
    else:
        d = make_driver('slsqp', coloring=False, max_iter=500, print_level=0, tol=1e-6)
    d.use_fixed_coloring(coloring)
    return d


def shared_coloring(num_segments):
    """Compute the total coloring once (both drivers use it); returns (coloring, seconds)."""
    p, _ = brachistochrone(num_segments, make_driver('ipopt'))
    p.final_setup()
    p.run_model()
    t0 = time.perf_counter()
    coloring = p.driver._get_coloring(run_model=False)
    return coloring, time.perf_counter() - t0


def _dense_costs(driver):
    """Per-call seconds of dense m x n operations on the driver's total-Jacobian array."""
    import scipy.sparse as sp
    J = driver._nl_total_jac.J
    out = {}
    for key, fn in (('openmdao_zero_fill_s', lambda: J.fill(0.0)),
                    ('naive_dense_to_coo_s', lambda: sp.coo_matrix(J)),
                    ('sparse_take_s', lambda: driver._sparse.extract(J))):
        reps = 20
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        out[key] = (time.perf_counter() - t0) / reps
    return out


def run_case(num_segments, driver_name, coloring):
    """Set up and solve once with the shared fixed coloring; solve_s is run_driver only."""
    p, _ = brachistochrone(num_segments, _driver(driver_name, coloring))
    t0 = time.perf_counter()
    res = p.run_driver()
    solve = time.perf_counter() - t0
    tf = float(p.get_val('traj.phase0.timeseries.time')[-1, 0])
    out = {'solve_s': solve, 'success': bool(res.success), 'iterations': int(res.iter_count),
           'model_evals': int(res.model_evals), 'deriv_evals': int(res.deriv_evals),
           't_f': tf, 't_f_error': abs(tf - TF_KNOWN)}
    if driver_name == 'ipopt':
        d = p.driver
        tm = res.timing
        calls = max(tm['extract_n'], 1)
        out.update(n=d.nlp_info['n'], m=d.nlp_info['m'], nnz=d.nlp_info['nnz'],
                   status=res.status, ipopt_wall_s=res.wall_time,
                   model_s=tm['model_s'], totals_s=tm['totals_s'], extract_s=tm['extract_s'],
                   jac_calls=tm['extract_n'],
                   totals_s_per_call=tm['totals_s'] / calls,
                   extract_s_per_call=tm['extract_s'] / calls,
                   extract_fraction_of_solve=tm['extract_s'] / res.wall_time,
                   extract_fraction_of_jacobian=tm['extract_s'] / (tm['totals_s'] +
                                                                   tm['extract_s']),
                   **_dense_costs(d))
    p.cleanup()
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--repeats', type=int, default=3)
    ap.add_argument('--segments', type=int, nargs='+', default=[20, 100])
    ap.add_argument('--drivers', nargs='+', default=['ipopt', 'slsqp'])
    args = ap.parse_args(argv)
    cases = []
    with tempfile.TemporaryDirectory() as tmp:  # coloring files etc. stay out of the tree
        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            for nseg in args.segments:
                coloring, coloring_s = shared_coloring(nseg)
                print(f"{nseg:4d} seg: total coloring {coloring_s:.2f} s (shared, not timed "
                      "below)", flush=True)
                for name in args.drivers:
                    runs = []
                    med, times, _ = repeat(lambda: runs.append(run_case(nseg, name, coloring)),
                                           args.repeats)
                    last = runs[-1]
                    solve = [r['solve_s'] for r in runs]
                    case = {'segments': nseg, 'driver': name, 'repeats': args.repeats,
                            'solve_s_median': statistics.median(solve), 'solve_s_all': solve,
                            'wall_s_median': med, 'wall_s_all': times,
                            'coloring_s': coloring_s, 'peak_rss_mb': peak_rss_mb(), **last}
                    cases.append(case)
                    print(f"{nseg:4d} seg {name:6s} run_driver median "
                          f"{case['solve_s_median']:8.3f} s (with setup {med:7.3f} s)  iters "
                          f"{last['iterations']:4d}  t_f {last['t_f']:.5f}  "
                          f"success {last['success']}  rss {case['peak_rss_mb']:.0f} MB",
                          flush=True)
        finally:
            os.chdir(cwd)
    speedups = {}
    for nseg in args.segments:
        by = {c['driver']: c for c in cases if c['segments'] == nseg}
        if 'ipopt' in by and 'slsqp' in by:
            speedups[str(nseg)] = by['slsqp']['solve_s_median'] / by['ipopt']['solve_s_median']
    path = write_results('drivers', {'t_f_known': TF_KNOWN, 'cases': cases,
                                     'speedup_ipopt_over_slsqp': speedups,
                                     'note': 'solve_s = run_driver (speedup uses its median); '
                                             'wall_s = problem setup + run_driver; both with a '
                                             'fixed, shared total coloring (coloring_s is '
                                             'the one-time cost of computing it); '
                                             'peak_rss_mb is the process peak so far '
                                             '(monotone over cases)'})
    print('speedup IPOPT/SLSQP:', {k: round(v, 1) for k, v in speedups.items()})
    print('wrote', path)


if __name__ == '__main__':
    main()
