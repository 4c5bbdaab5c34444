"""What each of lvmdo.upstream's speed-ups of OpenMDAO / Dymos gains (docs/upstream.md).

Two measures:

- per patch, at each mission's guess (one process per mission): the total coloring
  (``compute_total_coloring``, 1 Jacobian as ``STUDY_COLORING``) with OpenMDAO's sparsity and
  with ``structural_sparsity``; one colored total Jacobian (median of ``--repeats``, unscaled as
  lvmdo's IPOPT driver asks for it) with none of the patches, with ``dymos_kron`` alone, with
  ``colored_scatter`` alone and with both, and a check that all four Jacobians are identical;
- end to end: ``lvmdo run`` of each mission, ``--runs`` times with the speed-ups and as many with
  ``LVMDO_NO_SPEEDUPS=1`` (alternating, so that the shared machine's load falls on both), the
  coloring cache off; wall time of the process and of the NLP solve, IPOPT iterations.

    python benchmarks/upstream.py [--missions delta3_gto vega_peo] [--repeats 10] [--runs 3]

Results: benchmarks/results/upstream.json (with the load averages while it ran).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault('OPENMDAO_REPORTS', '0')
os.environ.setdefault('OPENMDAO_USE_MPI', '0')
HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from _common import child_result, load_average, write_results  # noqa: E402

MISSIONS = ['delta3_gto', 'vega_peo']


def _problem(name):
    from lvmdo.drivers.study_driver import make_study_driver
    from lvmdo.study import load_study
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    study = load_study(ROOT / 'studies' / f'{name}.toml')
    tp = build_trajectory_problem(study, driver=make_study_driver(study.driver))
    prob = tp.prob
    prob.final_setup()
    apply_guess(study, tp)
    prob.run_model()
    return prob


def per_patch(name, repeats):
    import numpy as np
    from openmdao.utils.coloring import compute_total_coloring

    from lvmdo import upstream

    prob = _problem(name)
    out = {'mission': name}
    patterns = []
    for label, patches in (('openmdao', ()), ('structural_sparsity', (upstream.STRUCTURAL_SPARSITY,))):
        assert all(p.install() for p in patches)
        try:
            t0 = time.perf_counter()
            coloring = compute_total_coloring(prob, num_full_jacs=1)
            out[f'coloring_{label}_s'] = time.perf_counter() - t0
            out[f'sparsity_{label}_s'] = coloring._meta['sparsity_time']
            out[f'colors_{label}'] = coloring.total_solves()
            patterns.append(set(zip(coloring._nzrows.tolist(), coloring._nzcols.tolist())))
        finally:
            for p in patches:
                p.uninstall()
    out['same_sparsity'] = patterns[0] == patterns[1]
    driver = prob.driver
    of, wrt = driver._get_ordered_nl_responses(), list(driver._designvars)
    configs = {'none': (), 'dymos_kron': (upstream.DYMOS_KRON,), 'colored_scatter': (upstream.COLORED_SCATTER,),
               'both': (upstream.DYMOS_KRON, upstream.COLORED_SCATTER)}
    jacobians, times = {}, {label: [] for label in configs}
    driver._coloring_info.coloring = coloring
    driver._total_jac = None
    for r in range(repeats + 1):  # the configurations take turns, so that the load falls on all
        for label, patches in configs.items():
            assert all(p.install() for p in patches)
            try:
                t0 = time.perf_counter()
                J = driver._compute_totals(of=of, wrt=wrt, return_format='array', driver_scaling=False)
                if r > 0:  # the first round builds the total-Jacobian structure and caches: not timed
                    times[label].append(time.perf_counter() - t0)
                jacobians[label] = J.copy()
            finally:
                for p in patches:
                    p.uninstall()
    for label in configs:
        out[f'jacobian_{label}_ms'] = 1e3 * statistics.median(times[label])
    out['jacobians_identical'] = all(np.array_equal(J, jacobians['none']) for J in jacobians.values())
    prob.cleanup()
    return out


def solves(name, runs):
    rows = {'on': [], 'off': []}
    for _ in range(runs):
        for label in ('on', 'off'):
            env = dict(os.environ, LVMDO_NO_COLORING_CACHE='1', OPENMDAO_USE_MPI='0')
            env.pop('LVMDO_NO_SPEEDUPS', None)
            if label == 'off':
                env['LVMDO_NO_SPEEDUPS'] = '1'
            with tempfile.TemporaryDirectory() as tmp:
                load = load_average()
                t0 = time.perf_counter()
                proc = subprocess.run([sys.executable, '-m', 'lvmdo', 'run', f'studies/{name}.toml', '--json', '--quiet',
                                       '--out', tmp], cwd=ROOT, env=env, capture_output=True, text=True, check=False)
                wall = time.perf_counter() - t0
            if proc.returncode != 0:
                raise SystemExit(f'{name} ({label}): exit {proc.returncode}\n{proc.stderr[-3000:]}')
            s = json.loads(proc.stdout)
            rows[label].append({'wall_s': wall, 'solve_s': s['nlp']['wall_time'], 'iterations': s['nlp']['iterations'],
                                'objective': s['objective'], 'load_1min': load[0] if load else None})
    out = {'mission': name, 'runs': rows}
    for label in rows:
        for key in ('wall_s', 'solve_s'):
            out[f'{key}_median_{label}'] = statistics.median(r[key] for r in rows[label])
    out['solve_ratio_off_over_on'] = out['solve_s_median_off'] / out['solve_s_median_on']
    out['wall_ratio_off_over_on'] = out['wall_s_median_off'] / out['wall_s_median_on']
    out['same_iterations'] = len({r['iterations'] for r in rows['on'] + rows['off']}) == 1
    out['same_objective'] = len({r['objective'] for r in rows['on'] + rows['off']}) == 1
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--missions', nargs='+', default=MISSIONS)
    ap.add_argument('--repeats', type=int, default=10)
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument('--child', help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print('RESULT ' + json.dumps(per_patch(args.child, args.repeats)))
        return
    patch_rows, solve_rows = [], []
    for name in args.missions:
        row = child_result(__file__, name, args.repeats, ROOT)
        patch_rows.append(row)
        print(json.dumps(row))
    for name in args.missions:
        row = solves(name, args.runs)
        solve_rows.append(row)
        print(json.dumps({k: v for k, v in row.items() if k != 'runs'}))
    path = write_results('upstream', {'repeats': args.repeats, 'runs': args.runs,
                                      'per_patch': patch_rows, 'solves': solve_rows})
    print(f'written: {path}')


if __name__ == '__main__':
    main()
