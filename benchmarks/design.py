"""Benchmark: the vehicle-design studies of thesis Ch. 5 through the full design pipeline.

Usage: python benchmarks/design.py [--studies design_vega_peo_coupled_const ...] [--repeats 3] [--name design]
Writes benchmarks/results/<name>.json (default design.json): per study the status, GLOM, iterations (every NLP of the
study: strategy steps, inner optimizations), wall time of the whole solve (setup, guesses, NLPs,
re-simulation) and the peak RSS of a fresh process per study, as medians over the repeats. Each
repeat round also solves the embedded default study (Delta III to GTO) as a baseline beside the
studies; ``ratio_to_baseline`` = median study wall / median baseline wall.
Thesis run times (GPOPS-II/SNOPT, Sec 5.1-5.2): decoupled 369 s, coupled constant 28 s, shaped
constrained 530 s, unconstrained 132 s.

``--against CHECKOUT``: every child also runs in another checkout of lvmdo (its own studies and
code, e.g. a git worktree of an earlier commit), alternating A (this tree) and B run by run, so
both see the same machine state; ``against`` in the JSON holds B's medians and
``ratio_to_against`` the median over the rounds of A/B per study.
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
os.environ.setdefault('OPENMDAO_USE_MPI', '0')  # as lvmdo.cli: OpenMDAO serial, no MPI_Init
HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from _common import peak_rss_mb, write_results  # noqa: E402

STUDIES = ['design_vega_peo_coupled_const', 'design_vega_peo_coupled_shaped',
           'design_vega_peo_coupled_shaped_unconstrained', 'design_taurus_sso_coupled',
           'design_vega_peo_decoupled', 'design_delta3_2slv_decoupled', 'design_vega_peo_coupled_motors',
           'design_vega_peo_coupled_physical']
THESIS_SECONDS = {'design_vega_peo_decoupled': 369.0, 'design_vega_peo_coupled_const': 28.0,
                  'design_vega_peo_coupled_shaped': 530.0, 'design_vega_peo_coupled_shaped_unconstrained': 132.0}
THESIS_GLOM = {'design_vega_peo_coupled_const': 127245.0, 'design_vega_peo_coupled_shaped': 126285.0,
               'design_vega_peo_coupled_shaped_unconstrained': 119860.0, 'design_taurus_sso_coupled': 71728.0,
               'design_vega_peo_decoupled': 128013.0, 'design_delta3_2slv_decoupled': 213492.0}
BASELINE = 'delta3_default'


def run_one(name):
    """In this process: solve one study (cold coloring cache), return its numbers."""
    from lvmdo.study import default_study_path, load_study

    study = load_study(default_study_path() if name == BASELINE else ROOT / 'studies' / f'{name}.toml')
    with tempfile.TemporaryDirectory() as tmp:
        os.environ['LVMDO_CACHE'] = os.path.join(tmp, 'cache')
        if study.study.kind == 'design':
            from lvmdo.approaches.design_study import solve
        else:
            from lvmdo.approaches.trajectory_study import solve
        t0 = time.perf_counter()
        res = solve(study, Path(tmp))
        wall = time.perf_counter() - t0
    s = res.summary
    d = s.get('design', {})
    iters = s['nlp']['iterations']
    if d.get('strategy_steps'):
        iters = sum(x['iterations'] for x in d['strategy_steps'])
    if d.get('loop'):
        iters = sum(x.get('iterations', 0) for x in d['loop'])
    return {'status': s['status'], 'glom_kg': s.get('glom'), 'thesis_glom_kg': THESIS_GLOM.get(name),
            'iterations': iters, 'wall_time_s': wall, 'loop_evaluations': len(d.get('loop', [])) or None,
            'thesis_time_s': THESIS_SECONDS.get(name), 'peak_rss_mb': peak_rss_mb()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--studies', nargs='+', default=STUDIES)
    ap.add_argument('--repeats', type=int, default=3, help='repeat rounds (medians are reported)')
    ap.add_argument('--child', help=argparse.SUPPRESS)
    ap.add_argument('--against', help='another lvmdo checkout, run alternately beside this one')
    ap.add_argument('--name', default='design', help='results file benchmarks/results/<name>.json')
    args = ap.parse_args()
    if args.child:
        print(json.dumps(run_one(args.child)))
        return
    trees = [('A', ROOT)] + ([('B', Path(args.against).resolve())] if args.against else [])
    runs = {tag: {name: [] for name in [BASELINE] + args.studies} for tag, _ in trees}
    for k in range(args.repeats):
        for name in runs['A']:
            for tag, tree in trees:
                env = dict(os.environ, PYTHONPATH=str(tree))
                proc = subprocess.run([sys.executable, str(tree / 'benchmarks' / 'design.py'), '--child', name],
                                      capture_output=True, text=True, cwd=tempfile.gettempdir(), env=env)
                lines = [ln for ln in proc.stdout.splitlines() if ln.startswith('{')]
                row = json.loads(lines[-1]) if lines else {'status': 'error', 'stderr': proc.stderr[-2000:]}
                runs[tag][name].append(row)
                print(k, tag, name, row.get('status'), row.get('glom_kg'), row.get('wall_time_s'), flush=True)
    out = _medians(runs['A'], args.studies)
    payload = {'repeats': args.repeats, 'baseline': BASELINE, 'studies': out, 'runs': runs['A']}
    if args.against:
        payload['against'] = {'checkout': str(trees[1][1]), 'commit': _commit(trees[1][1]),
                              'studies': _medians(runs['B'], args.studies), 'runs': runs['B']}
        payload['commit'] = _commit(ROOT)
        for name in [BASELINE] + args.studies:
            pairs = [a['wall_time_s'] / b['wall_time_s'] for a, b in zip(runs['A'][name], runs['B'][name])
                     if 'wall_time_s' in a and 'wall_time_s' in b]
            if pairs:
                out[name]['ratio_to_against'] = statistics.median(pairs)
                out[name]['ratios_to_against'] = pairs
    print(write_results(args.name, payload))


def _commit(tree):
    proc = subprocess.run(['git', '-C', str(tree), 'rev-parse', 'HEAD'], capture_output=True, text=True)
    return proc.stdout.strip() or None


def _medians(runs, studies):
    out = {}
    for name, rows in runs.items():
        ok = [r for r in rows if 'wall_time_s' in r]
        if not ok:
            out[name] = {'status': rows[-1].get('status'), 'stderr': rows[-1].get('stderr')}
            continue
        out[name] = {key: statistics.median(r[key] for r in ok if r[key] is not None)
                     for key in ('wall_time_s', 'iterations', 'peak_rss_mb')}
        out[name].update(status=sorted({r['status'] for r in ok}), glom_kg=ok[-1]['glom_kg'],
                         thesis_glom_kg=ok[0]['thesis_glom_kg'], thesis_time_s=ok[0]['thesis_time_s'], n=len(ok))
    base = out[BASELINE].get('wall_time_s')
    for name in studies:
        if base and out[name].get('wall_time_s'):
            out[name]['ratio_to_baseline'] = out[name]['wall_time_s'] / base
    return out


if __name__ == '__main__':
    main()
