"""What one total Jacobian of a mission's NLP costs, and what OpenMDAO's options change (issue 11).

For each mission, at its initial guess (a fixed point, so every option sees the same numbers):

- the total sparsity: the number of non-zeros, the densest row (a lower bound on the forward
  colors) and column (on the reverse colors), and the time to compute it from 1 and from 3 full
  Jacobians (OpenMDAO's default; ``STUDY_COLORING`` asks for 1), and from the declared partials
  without solves (lvmdo.upstream's structural_sparsity, what a study's coloring uses), with a
  check that all three give the same pattern;
- the coloring: solves and time in forward mode (lvmdo's problems are set up in 'fwd') and in
  'auto' (OpenMDAO tries bidirectional, forward and reverse), and the reverse solves;
- the cost of one colored total Jacobian, median of ``--repeats``, with the model's default
  ``LinearRunOnce`` and with ``DirectSolver(assemble_jac=True)`` on the model (an assembled CSC
  Jacobian, one LU per Jacobian), and the largest difference between the two Jacobians.

    python benchmarks/totals.py [--missions delta3_gto vega_leto vega_peo vega_sso taurus_sso] [--repeats 10]

Results: benchmarks/results/totals.json. Each mission runs in its own process, inside
``lvmdo.upstream.speedups()`` as a study's solve (``LVMDO_NO_SPEEDUPS=1``: OpenMDAO's and Dymos's
own code; each row lists the patches in place).
"""
import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault('OPENMDAO_REPORTS', '0')
os.environ.setdefault('OPENMDAO_USE_MPI', '0')
HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from _common import child_result, write_results  # noqa: E402

MISSIONS = ['delta3_gto', 'vega_leto', 'vega_peo', 'vega_sso', 'taurus_sso']


def _problem(name, mode, direct):
    import openmdao.api as om

    from lvmdo.drivers.study_driver import make_study_driver
    from lvmdo.study import load_study
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    study = load_study(ROOT / 'studies' / f'{name}.toml')
    setup = om.Problem.setup

    def patched(self, *a, **k):  # the builder's setup, with this run's mode and linear solver
        k['mode'] = mode
        if direct:
            self.model.linear_solver = om.DirectSolver(assemble_jac=True)
        return setup(self, *a, **k)

    om.Problem.setup = patched
    try:
        tp = build_trajectory_problem(study, driver=make_study_driver(study.driver))
    finally:
        om.Problem.setup = setup
    prob = tp.prob
    prob.final_setup()
    apply_guess(study, tp)
    prob.run_model()
    return prob


def _jacobian_cost(prob, coloring, repeats):
    """Median seconds of one colored total Jacobian (linearize + solves), and the last Jacobian."""
    driver = prob.driver
    driver._coloring_info.coloring = coloring
    driver._total_jac = None
    times, J = [], None
    for _ in range(repeats + 1):  # the first call builds the total-Jacobian structure: not timed
        t0 = time.perf_counter()
        # unscaled, as lvmdo's IPOPT driver asks for them (it scales only the non-zeros)
        J = driver._compute_totals(of=driver._get_ordered_nl_responses(),
                                   wrt=list(driver._designvars), return_format='array',
                                   driver_scaling=False)
        times.append(time.perf_counter() - t0)
    return statistics.median(times[1:]), J.copy()


def measure(name, repeats):
    import numpy as np
    from openmdao.utils.coloring import _get_total_jac_sparsity, compute_total_coloring

    out = {'mission': name}
    prob = _problem(name, 'fwd', False)
    t0 = time.perf_counter()
    one = _get_total_jac_sparsity(prob, num_full_jacs=1)[0].tocsr()
    out['sparsity_1_jacobian_s'] = time.perf_counter() - t0
    t0 = time.perf_counter()
    three = _get_total_jac_sparsity(prob, num_full_jacs=3)[0].tocsr()
    out['sparsity_3_jacobians_s'] = time.perf_counter() - t0
    out['same_sparsity'] = bool((one != three).nnz == 0)
    from lvmdo.upstream import total_sparsity

    ofs, wrts, _ = prob.model._get_totals_metadata(prob.driver, None, None)
    t0 = time.perf_counter()
    structural = total_sparsity(prob, ofs, wrts).tocsr()
    out['sparsity_structural_s'] = time.perf_counter() - t0
    out['same_sparsity_structural'] = bool((one != structural).nnz == 0)
    out['shape'] = list(one.shape)
    out['nonzeros'] = int(one.nnz)
    out['max_row_nonzeros'] = int(np.diff(one.indptr).max())
    out['max_col_nonzeros'] = int(np.diff(one.tocsc().indptr).max())
    t0 = time.perf_counter()
    fwd = compute_total_coloring(prob, num_full_jacs=1)
    out['coloring_fwd'] = {'solves': fwd.total_solves(), 'seconds': time.perf_counter() - t0}
    out['jacobian_runonce_s'], J_run = _jacobian_cost(prob, fwd, repeats)
    prob.cleanup()

    prob = _problem(name, 'auto', False)
    t0 = time.perf_counter()
    auto = compute_total_coloring(prob, num_full_jacs=1)
    out['coloring_auto'] = {'solves': auto.total_solves(), 'seconds': time.perf_counter() - t0}
    prob.cleanup()
    prob = _problem(name, 'rev', False)
    rev = compute_total_coloring(prob, num_full_jacs=1)
    out['coloring_rev'] = {'solves': rev.total_solves()}
    prob.cleanup()

    prob = _problem(name, 'fwd', True)
    out['jacobian_direct_s'], J_dir = _jacobian_cost(prob, fwd, repeats)
    scale = np.maximum(np.abs(J_run), 1e-300)
    big = np.abs(J_run) > 1e-12 * np.abs(J_run).max()
    out['direct_max_rel_difference'] = float((np.abs(J_dir - J_run)[big] / scale[big]).max())
    prob.cleanup()
    out['direct_to_runonce'] = out['jacobian_direct_s'] / out['jacobian_runonce_s']
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--missions', nargs='+', default=MISSIONS)
    ap.add_argument('--repeats', type=int, default=10)
    ap.add_argument('--child', help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        from lvmdo import upstream

        with upstream.speedups():
            row = measure(args.child, args.repeats)
            row['speedups'] = [s.name for s in upstream.status() if s.active]
        print('RESULT ' + json.dumps(row))
        return
    rows = []
    for name in args.missions:
        row = child_result(__file__, name, args.repeats, ROOT)
        rows.append(row)
        print(json.dumps(row))
    path = write_results('totals', {'repeats': args.repeats, 'missions': rows})
    print(f'written: {path}')


if __name__ == '__main__':
    main()
