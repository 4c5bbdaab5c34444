"""Benchmark: how much the IPOPT path of each mission depends on its start (issue 20, item 2).

Usage: python benchmarks/robustness.py [--only STUDY ...] [--starts START ...] [--jobs 2]
                                       [--noise 1e-6] [--seed 1] [--dh 50] [--cd-scale 1.0001]

Each study (the five missions of thesis Sec 4.3-4.4 and the coupled shaped design of Sec 5.2.2.2)
is solved from its guess and from four perturbed starts, each a whole ``lvmdo run STUDY --out <tmp>
--quiet --json`` in its own process (nothing is shared between cases: a fresh interpreter, an
empty coloring cache, OPENMDAO_USE_MPI=0 as ``lvmdo run`` itself):

* ``nominal``: the study as shipped;
* ``noise``: ``--set guess.perturbation=1e-6 --set guess.seed=1``, every guessed time, state and
  control value times 1 + 1e-6 N(0, 1) (lvmdo.trajectory.guess.GuessPerturbation);
* ``altitude_plus`` / ``altitude_minus``: the target 50 m higher / lower: ``target.a`` ± 50 m where
  the study gives a semi-major axis (Delta III's GTO, PEO, SSO, the design's transfer-orbit
  apogee), else its ``perigee_altitude`` and ``apogee_altitude`` both ± 50 m (LETO, Taurus);
* ``cd``: C_D × 1.0001: every phase's ``cd_table`` replaced by a copy of its file with the C_D
  column scaled, written to a temporary directory, and ``aero.cd`` scaled where a phase reads it
  (Delta III). (The stages' ``descent_cd_table``,
  read only for the impact points after the solve, is left alone.)

Every override is checked in this process first (the study loaded with it has the new value).
Per run: status, IPOPT iterations (``nlp.iterations``: the last NLP, as ``missions.py`` reports;
``iterations_total``: summed over ``nlp.strategy_steps`` / ``design.strategy_steps``), the
objective (payload or final mass of a mission, GLOM of the design, kg), wall time and peak RSS of
the process, the 1-minute load average at its start. Per study: the spread max/min of the
iterations over the starts (issue 20 goal: <= 1.3, and every mission <= 150 iterations) and the
largest |objective - nominal|.

The iteration counts do not depend on timing or on how many cases run at once (``--jobs 2``
runs two processes side by side on a 2-core machine): every child runs one BLAS / OpenMP thread
(``--threads``), so its floating-point operations, hence IPOPT's path, are the same whatever the
load. The wall times of ``--jobs 2`` are of runs sharing the machine: compare them only with runs
made the same way. Writes benchmarks/results/robustness.json (machine with the CPU model, package
versions, date, load average; ``_common.write_results``).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import tomllib

os.environ.setdefault('OPENMDAO_USE_MPI', '0')
HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))
from _common import load_average, write_results  # noqa: E402

from lvmdo.study.load import load_study  # noqa: E402
from lvmdo.study.toml_text import toml_key, toml_value  # noqa: E402

STUDIES = ('delta3_gto', 'vega_leto', 'vega_peo', 'vega_sso', 'taurus_sso', 'design_vega_peo_coupled_shaped')
STARTS = ('nominal', 'noise', 'altitude_plus', 'altitude_minus', 'cd')
#: issue 20's goals: every mission within this many iterations, the spread over the starts within this
GOAL_ITERATIONS = 150
GOAL_SPREAD = 1.3
CONVERGED = ('optimal', 'acceptable')


# --------------------------------------------------------------------------- the perturbed starts
def altitude_overrides(study, dh: float) -> dict:
    """The target ``dh`` metres higher: its semi-major axis, else its perigee and apogee altitudes."""
    t = study.target
    if t.a is not None:
        return {'target.a': t.a + dh}
    keys = [k for k in ('perigee_altitude', 'apogee_altitude') if getattr(t, k) is not None]
    if not keys:
        raise SystemExit(f'{study.study.name}: [target] has no a, perigee_altitude or apogee_altitude to move')
    return {f'target.{k}': getattr(t, k) + dh for k in keys}


def scaled_cd_table(src: Path, scale: float, tmp: Path) -> Path:
    """A copy of the C_D(Mach) table file ``src`` with its C_D column times ``scale``, in ``tmp``."""
    data = tomllib.loads(src.read_text())
    data['cd'] = [c * scale for c in data['cd']]
    data['name'] = f"{data['name']}_x{scale:g}"
    dst = tmp / f'{src.stem}_x{scale:g}.toml'
    dst.write_text(''.join(f'{toml_key(k)} = {toml_value(v)}\n' for k, v in data.items()))
    return dst


def cd_overrides(study, scale: float, tmp: Path) -> dict:
    """Every phase's ``cd_table`` (a scaled copy) and, if a phase reads it, ``aero.cd`` times ``scale``."""
    out, copies = {}, {}
    if any(ph.aero and ph.cd_table is None for ph in study.phases):  # else lvmdo rejects [aero] cd
        out['aero.cd'] = study.aero.cd * scale
    for k, ph in enumerate(study.phases):
        if ph.cd_table is not None:
            src = Path(ph.cd_table)
            if src not in copies:
                copies[src] = scaled_cd_table(src, scale, tmp)
            out[f'phases.{k}.cd_table'] = str(copies[src])
    return out


def start_overrides(path: Path, start: str, args, tmp: Path) -> dict:
    study = load_study(path)
    if start == 'nominal':
        return {}
    if start == 'noise':
        return {'guess.perturbation': args.noise, 'guess.seed': args.seed}
    if start in ('altitude_plus', 'altitude_minus'):
        return altitude_overrides(study, args.dh if start == 'altitude_plus' else -args.dh)
    if start == 'cd':
        return cd_overrides(study, args.cd_scale, tmp)
    raise SystemExit(f'unknown start {start!r} (one of {", ".join(STARTS)})')


def checked_sets(path: Path, overrides: dict) -> list[str]:
    """The ``--set`` strings of ``overrides``, after checking that the study loaded with them has
    each new value (an override that silently did nothing would make the start the nominal one)."""
    sets = [f'{k}={toml_value(v)}' for k, v in overrides.items()]
    study = load_study(path, sets)
    for key, value in overrides.items():
        node = study
        for part in key.split('.'):
            node = node[int(part)] if part.isdigit() else getattr(node, part)
        ok = node == value if isinstance(value, (str, int)) else abs(node - value) <= 1e-12 * abs(value)
        if not ok:
            raise SystemExit(f'{path.name}: --set {key} gave {node!r}, not {value!r}')
    return sets


# --------------------------------------------------------------------------- one run
def run_case(case: dict, threads: int) -> dict:
    """``lvmdo run`` of one case in its own process; its numbers from the printed summary."""
    with tempfile.TemporaryDirectory(prefix='lvmdo_robust_') as tmp:
        tmp = Path(tmp)
        env = dict(os.environ, OPENMDAO_USE_MPI='0', LVMDO_CACHE=str(tmp / 'cache'),
                   OPENBLAS_NUM_THREADS=str(threads), OMP_NUM_THREADS=str(threads), MKL_NUM_THREADS=str(threads),
                   PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get('PYTHONPATH', '')]))
        cmd = [sys.executable, '-m', 'lvmdo', 'run', str(case['path']), '--out', str(tmp / 'reports'),
               '--quiet', '--json']
        for s in case['sets']:
            cmd += ['--set', s]
        load = load_average()
        t0 = time.perf_counter()
        with open(tmp / 'stderr.txt', 'w+') as err:
            proc = subprocess.Popen(cmd, cwd=tmp, env=env, stdout=subprocess.PIPE, stderr=err, text=True)
            out = proc.stdout.read()
            _, status, usage = os.wait4(proc.pid, 0)
            wall = time.perf_counter() - t0
            err.seek(0)
            stderr = err.read()
        row = {'study': case['study'], 'start': case['start'], 'sets': case['sets'],
               'exit_code': os.waitstatus_to_exitcode(status), 'wall_s': wall, 'peak_rss_mb': usage.ru_maxrss / 1024.0,
               'load_average_1min': load[0] if load else None}
        summaries = sorted((tmp / 'reports').glob('*/*/summary.json'))
        try:
            s = json.loads(out) if out.strip() else json.loads(summaries[-1].read_text())
        except (ValueError, IndexError):
            return dict(row, status='error', stderr=stderr[-3000:])
    return dict(row, **summary_numbers(s))


def summary_numbers(s: dict) -> dict:
    nlp = s.get('nlp', {})
    steps = nlp.get('strategy_steps') or s.get('design', {}).get('strategy_steps') or []
    steps = [{'name': st.get('name'), 'status': st.get('status'), 'iterations': st.get('iterations')} for st in steps]
    total = sum(int(st['iterations'] or 0) for st in steps) if steps else nlp.get('iterations')
    return {'status': s.get('status'), 'iterations': nlp.get('iterations'), 'iterations_total': total,
            'strategy': nlp.get('strategy') or ('constant_first' if steps and 'design' in s else None),
            'strategy_steps': steps, 'objective_kind': s.get('objective_kind'), 'objective_kg': s.get('objective'),
            'payload_mass_kg': s.get('payload_mass'), 'final_mass_kg': s.get('final_mass'), 'glom_kg': s.get('glom'),
            'nlp_wall_time_s': nlp.get('wall_time')}


# --------------------------------------------------------------------------- per study
def study_summary(name: str, rows: list[dict]) -> dict:
    by = {r['start']: r for r in rows}
    out = {'starts': [r['start'] for r in rows], 'status': {r['start']: r.get('status') for r in rows},
           'all_converged': all(r.get('status') in CONVERGED for r in rows)}
    for key in ('iterations', 'iterations_total'):
        its = {r['start']: r[key] for r in rows if isinstance(r.get(key), int) and r[key] > 0}
        out[key] = its
        out[f'{key}_spread'] = max(its.values()) / min(its.values()) if its else None
    nominal = by.get('nominal', {}).get('objective_kg')
    deltas = {r['start']: r['objective_kg'] - nominal for r in rows
              if r['start'] != 'nominal' and nominal is not None and r.get('objective_kg') is not None}
    out['objective_kind'] = next((r.get('objective_kind') for r in rows if r.get('objective_kind')), None)
    out['objective_nominal_kg'] = nominal
    out['objective_change_kg'] = deltas
    out['max_abs_objective_change_kg'] = max(map(abs, deltas.values())) if deltas else None
    spread = out['iterations_spread']
    out['goal_spread_met'] = spread is not None and spread <= GOAL_SPREAD and out['all_converged']
    if not name.startswith('design_'):
        out['goal_iterations_met'] = bool(out['iterations']) and max(out['iterations'].values()) <= GOAL_ITERATIONS
    out['wall_s'] = {r['start']: r['wall_s'] for r in rows}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--only', nargs='+', default=list(STUDIES), metavar='STUDY',
                    help='studies to run (names of studies/*.toml; default: the five missions and the design)')
    ap.add_argument('--starts', nargs='+', default=list(STARTS), choices=STARTS, help='starts to solve from')
    ap.add_argument('--jobs', type=int, default=1, help='cases run at once (2: two processes side by side)')
    ap.add_argument('--threads', type=int, default=1, help='BLAS / OpenMP threads of each child process')
    ap.add_argument('--noise', type=float, default=1.0e-6, help='relative guess perturbation of the noise start')
    ap.add_argument('--seed', type=int, default=1, help='its seed')
    ap.add_argument('--dh', type=float, default=50.0, help='target altitude change of altitude_plus/minus, m')
    ap.add_argument('--cd-scale', type=float, default=1.0001, help='C_D factor of the cd start')
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix='lvmdo_robust_cd_') as tables:
        cases = []
        for name in args.only:
            path = ROOT / 'studies' / f'{name}.toml'
            if not path.is_file():
                raise SystemExit(f'{path} does not exist')
            tmp = Path(tables) / name
            tmp.mkdir()
            for start in args.starts:
                sets = checked_sets(path, start_overrides(path, start, args, tmp))
                cases.append({'study': name, 'start': start, 'path': path, 'sets': sets})
        t0 = time.perf_counter()

        def one(case):
            row = run_case(case, args.threads)
            print(f"{row['study']:32s} {row['start']:15s} {row.get('status')!s:12s} "
                  f"it {row.get('iterations')!s:>4s} (total {row.get('iterations_total')!s:>4s}) "
                  f"obj {row.get('objective_kg') or float('nan'):12.3f} kg  {row['wall_s']:7.1f} s", flush=True)
            return row

        with ThreadPoolExecutor(max_workers=max(args.jobs, 1)) as pool:
            rows = list(pool.map(one, cases))
        wall = time.perf_counter() - t0
    studies = {name: study_summary(name, [r for r in rows if r['study'] == name]) for name in args.only}
    for name, s in studies.items():
        print(f"{name:32s} spread {s['iterations_spread'] or float('nan'):.3f} (total "
              f"{s['iterations_total_spread'] or float('nan'):.3f})  max |d obj| "
              f"{s['max_abs_objective_change_kg'] if s['max_abs_objective_change_kg'] is not None else float('nan'):.3f} kg"
              f"  all converged: {s['all_converged']}")
    settings = {'starts': args.starts, 'jobs': args.jobs, 'threads_per_child': args.threads, 'noise': args.noise,
                'seed': args.seed, 'dh_m': args.dh, 'cd_scale': args.cd_scale, 'goal_iterations': GOAL_ITERATIONS,
                'goal_spread': GOAL_SPREAD, 'total_wall_s': wall}
    for r in rows:
        r.pop('path', None)
    print(write_results('robustness', {'settings': settings, 'studies': studies, 'runs': rows}))


if __name__ == '__main__':
    main()
