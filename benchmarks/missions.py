"""Benchmark: the real missions of thesis Sec 4.3-4.4 through the full trajectory pipeline.

Usage: python benchmarks/missions.py [--missions vega_leto vega_peo vega_sso taurus_sso] [--max-iter N]
Writes benchmarks/results/missions.json: per mission the status, IPOPT iterations, wall time of
the whole solve (setup + guess + NLP + re-simulation), NLP time, payload, and the peak RSS of a
fresh process per mission (each mission runs in its own subprocess so the RSS is its own).
Thesis times (GPOPS-II/SNOPT, Matlab; Sec 4.3.4-4.4.3): LETO 535 s, PEO 1540 s, SSO 1085 s,
Taurus 340 s.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault('OPENMDAO_REPORTS', '0')
HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from _common import peak_rss_mb, write_results  # noqa: E402

THESIS_SECONDS = {'vega_leto': 535.0, 'vega_peo': 1540.0, 'vega_sso': 1085.0, 'taurus_sso': 340.0}
THESIS_PAYLOAD = {'vega_leto': 2086.0, 'vega_peo': 1488.0, 'vega_sso': 1354.0, 'taurus_sso': 787.0}


def run_one(name, max_iter):
    """In this process: solve one mission, return its numbers (child side)."""
    from lvmdo.approaches.trajectory_study import solve
    from lvmdo.study.loader import apply_overrides, read_study_dict, validate_study

    data = read_study_dict(ROOT / 'studies' / f'{name}.toml')
    if max_iter:
        data = apply_overrides(data, [f'driver.max_iter={max_iter}'])
    study = validate_study(data)
    with tempfile.TemporaryDirectory() as tmp:
        os.environ['LVMDO_CACHE'] = os.path.join(tmp, 'cache')  # cold coloring cache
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
    ap.add_argument('--child', help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(run_one(args.child, args.max_iter)))
        return
    out = {}
    for name in args.missions:
        if not (ROOT / 'studies' / f'{name}.toml').exists():
            out[name] = {'status': 'missing', 'message': f'studies/{name}.toml does not exist yet'}
            continue
        cmd = [sys.executable, __file__, '--child', name, '--max-iter', str(args.max_iter)]
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tempfile.gettempdir())
        lines = [ln for ln in proc.stdout.splitlines() if ln.startswith('{')]
        out[name] = json.loads(lines[-1]) if lines else {'status': 'error', 'stderr': proc.stderr[-2000:]}
        print(name, out[name].get('status'), out[name].get('iterations'), out[name].get('wall_time_s'))
    print(write_results('missions', {'missions': out}))


if __name__ == '__main__':
    main()
