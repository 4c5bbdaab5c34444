"""Benchmark: an architecture study serial and on MPI ranks (issue 23's goals: arch_small_launcher
in at most 15 min serial on 2 cores, at least 1.7x faster on 2 ranks).

Usage: python benchmarks/architecture.py [--study arch_small_launcher] [--ranks 2] [--skip-mpi]
Writes benchmarks/results/architecture.json: per run the wall time of the whole process
(``lvmdo doe STUDY --json --quiet``, a fresh coloring cache each), the study's own wall time, the
numbers of architectures designed / failed / infeasible, each design's status, GLOM and wall
time; ``speedup`` = serial wall / MPI wall. The case reports are written (the study's default).
"""
import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import timed_process, write_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def run(tmp: Path, study: str, tag: str, ranks: int = 0) -> dict:
    cache = tmp / f"cache_{tag}"
    shutil.rmtree(cache, ignore_errors=True)
    # OpenMDAO serial in every rank: the ranks split the architectures with mpi4py (lvmdo.doe.runner), as a DOE
    env = dict(os.environ, OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
               LVMDO_CACHE=str(cache), PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    cmd = [sys.executable, "-m", "lvmdo", "doe", str(ROOT / "studies" / f"{study}.toml"), "--quiet", "--json",
           "--out", str(tmp / tag)]
    if ranks:
        launcher = Path(sys.executable).parent / "mpirun"
        launcher = str(launcher) if launcher.is_file() else shutil.which("mpirun")
        cmd = [launcher, "-n", str(ranks), "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else []) + cmd
    load = os.getloadavg()
    wall, rss, code, out = timed_process(cmd, env=env, cwd=ROOT)
    if code not in (0, 1):
        raise RuntimeError(f"{cmd} exited {code}")
    s = json.loads(out)
    return {"wall_s": wall, "study_wall_time_s": s["wall_time"], "ranks": s["ranks"], "exit_code": code,
            "load_average_before": list(load), "n_cases": s["n_cases"], "n_failed": s["n_failed"],
            "n_infeasible": s["n_infeasible"],
            "architectures": [{"name": r["architecture"], "status": r["status"], "glom": r.get("glom"),
                               "wall_time": r.get("wall_time")} for r in s["architectures"]]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", default="arch_small_launcher")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--skip-mpi", action="store_true")
    ap.add_argument("--name", default="architecture")
    args = ap.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        t0 = time.perf_counter()
        results["serial"] = run(tmp, args.study, "serial")
        if not args.skip_mpi:
            results[f"mpi{args.ranks}"] = run(tmp, args.study, f"mpi{args.ranks}", args.ranks)
            results["speedup"] = results["serial"]["wall_s"] / results[f"mpi{args.ranks}"]["wall_s"]
        results["benchmark_wall_s"] = time.perf_counter() - t0
    path = write_results(args.name, {"study": args.study, **results})
    print(json.dumps({k: (v if not isinstance(v, dict) else {kk: vv for kk, vv in v.items() if kk != "architectures"})
                      for k, v in results.items()}, indent=2))
    print(path)


if __name__ == "__main__":
    main()
