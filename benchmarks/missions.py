"""Benchmark: the real missions of thesis Sec 4.3-4.4 through the full trajectory pipeline.

Usage: python benchmarks/missions.py [--missions vega_leto vega_peo vega_sso taurus_sso]
                                     [--repeats 3] [--max-iter N] [--warm]
Writes benchmarks/results/missions.json: per mission the status, IPOPT iterations, wall time of
the whole solve (setup + guess + NLP + re-simulation), NLP time, payload, and the peak RSS of a
fresh process per mission (each mission runs in its own subprocess so the RSS is its own), as
medians over the repeats. Each repeat round also solves the embedded default study (Delta III
to GTO) as a baseline beside the missions; ``ratio_to_baseline`` = median mission wall / median
baseline wall, which is what to compare between machines or runs on a shared, noisy machine.
Each solve starts with a cold coloring cache (the first run of a study); with ``--warm`` every
mission's cache is filled by one untimed solve before the timed rounds (a study run again).
OpenMDAO stays serial (``OPENMDAO_USE_MPI=0``), as in ``lvmdo run`` (lvmdo.cli): with mpi4py
installed, OpenMDAO's ``Problem()`` would otherwise initialise MPI, 1.07 s on this machine, which
no lvmdo command pays (before 2026-12-15 this benchmark did).
Thesis times (GPOPS-II/SNOPT, Matlab; Sec 4.3.4-4.4.3): LETO 535 s, PEO 1540 s, SSO 1085 s,
Taurus 340 s.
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

THESIS_SECONDS = {'vega_leto': 535.0, 'vega_peo': 1540.0, 'vega_sso': 1085.0, 'taurus_sso': 340.0}
#: the baseline solved beside the missions in every repeat round: the embedded default study
BASELINE = 'delta3_default'
THESIS_PAYLOAD = {'vega_leto': 2086.0, 'vega_peo': 1488.0, 'vega_sso': 1354.0, 'taurus_sso': 787.0}


def run_one(name, max_iter, cache=None):
    """In this process: solve one mission, return its numbers (child side). ``cache``: the
    coloring cache directory (None: a fresh, cold one)."""
    from lvmdo.approaches.trajectory_study import solve
    from lvmdo.catalog import read_study_dict
    from lvmdo.study.loader import apply_overrides, default_study_path, validate_study

    path = default_study_path() if name == BASELINE else ROOT / 'studies' / f'{name}.toml'
    data = read_study_dict(path)
    if max_iter:
        data = apply_overrides(data, [f'driver.max_iter={max_iter}'])
    study = validate_study(data)
    with tempfile.TemporaryDirectory() as tmp:
        os.environ['LVMDO_CACHE'] = cache or os.path.join(tmp, 'cache')  # None: cold
        t0 = time.perf_counter()
        res = solve(study, Path(tmp))
        wall = time.perf_counter() - t0
    s = res.summary
    return {'status': s['status'], 'iterations': s['nlp']['iterations'], 'wall_time_s': wall,
            'nlp_time_s': s['nlp']['wall_time'], 'timing': s['nlp']['timing'],
            'n_vars': s['nlp']['n_vars'], 'n_cons': s['nlp']['n_cons'],
            'payload_kg': s['payload_mass'], 'thesis_payload_kg': THESIS_PAYLOAD.get(name),
            'thesis_time_s': THESIS_SECONDS.get(name), 'peak_rss_mb': peak_rss_mb()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--missions', nargs='+', default=['vega_leto', 'vega_peo', 'vega_sso', 'taurus_sso'])
    ap.add_argument('--max-iter', type=int, default=0, help='override driver.max_iter (0: study value)')
    ap.add_argument('--repeats', type=int, default=3, help='repeat rounds (medians are reported)')
    ap.add_argument('--warm', action='store_true',
                    help='fill each mission\'s coloring cache with one untimed solve first')
    ap.add_argument('--child', help=argparse.SUPPRESS)
    ap.add_argument('--cache', help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(run_one(args.child, args.max_iter, args.cache)))
        return
    names = [n for n in args.missions if (ROOT / 'studies' / f'{n}.toml').exists()]
    runs = {name: [] for name in [BASELINE] + names}
    caches = tempfile.TemporaryDirectory()
    cache_args = {name: (['--cache', os.path.join(caches.name, name)] if args.warm else []) for name in runs}
    if args.warm:
        for name in runs:  # untimed: fills the mission's coloring cache
            subprocess.run([sys.executable, __file__, '--child', name, '--max-iter', str(args.max_iter)]
                           + cache_args[name], capture_output=True, text=True, cwd=tempfile.gettempdir())
    for k in range(args.repeats):
        for name in runs:
            cmd = [sys.executable, __file__, '--child', name, '--max-iter', str(args.max_iter)] + cache_args[name]
            proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tempfile.gettempdir())
            lines = [ln for ln in proc.stdout.splitlines() if ln.startswith('{')]
            row = json.loads(lines[-1]) if lines else {'status': 'error', 'stderr': proc.stderr[-2000:]}
            runs[name].append(row)
            print(k, name, row.get('status'), row.get('iterations'), row.get('wall_time_s'), flush=True)
    out = {name: _medians(rows) for name, rows in runs.items()}
    base = out[BASELINE].get('wall_time_s')
    for name in names:
        if base and out[name].get('wall_time_s'):
            out[name]['ratio_to_baseline'] = out[name]['wall_time_s'] / base
    for name in args.missions:
        if name not in names:
            out[name] = {'status': 'missing', 'message': f'studies/{name}.toml does not exist'}
    caches.cleanup()
    print(write_results('missions_warm' if args.warm else 'missions', {'repeats': args.repeats, 'baseline': BASELINE, 'missions': out,
                                     'coloring_cache': 'warm' if args.warm else 'cold', 'runs': runs}))


def _medians(rows):
    """Medians of the numeric fields over the repeats; status and payload of each run kept."""
    ok = [r for r in rows if 'wall_time_s' in r]
    if not ok:
        return {'status': rows[-1].get('status'), 'stderr': rows[-1].get('stderr')}
    med = {key: statistics.median(r[key] for r in ok)
           for key in ('iterations', 'wall_time_s', 'nlp_time_s', 'peak_rss_mb', 'payload_kg')}
    return dict(med, status=sorted({r['status'] for r in ok}), n=len(ok),
                thesis_payload_kg=ok[0]['thesis_payload_kg'], thesis_time_s=ok[0]['thesis_time_s'],
                n_vars=ok[0]['n_vars'], n_cons=ok[0]['n_cons'])


if __name__ == '__main__':
    main()
