"""Benchmark: a dispersion study against single runs of its base (issue 24's goals: 200 samples of
mc_vega_peo in at most 0.3x the time of 200 single runs, at least 1.7x faster on 2 MPI ranks, RSS
flat over the samples).

Usage: python benchmarks/dispersion.py [--study mc_vega_peo] [--samples 16] [--singles 2] [--ranks 2] [--skip-mpi]
Writes benchmarks/results/dispersion.json:
- ``serial``: the Monte Carlo in this process through lvmdo.pipeline.dispersion.run_dispersion (as
  ``lvmdo doe``), its wall time, the nominal's, each sample's wall time, iterations and status, and
  VmRSS after every sample (MiB, /proc/self/status): ``rss_ratio_last_to_first``;
- ``single``: ``lvmdo run BASE --json --quiet`` processes (a fresh coloring cache each is not
  wanted here: the samples reuse the nominal's coloring, so the singles run on a warm cache too),
  their wall times and median;
- ``ratio_per_sample``: (serial wall − nominal) / samples over the median single wall: the goal's
  "N samples ≤ 0.3 × N single runs" per sample;
- ``mpi<k>``: ``mpirun -n k lvmdo doe STUDY`` wall time and ``speedup`` = serial wall / MPI wall.
"""
import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import load_average, timed_process, write_results  # noqa: E402
from doe_memory import proc_status_mb  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _env(tmp: Path) -> dict:
    return dict(os.environ, OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
                LVMDO_CACHE=str(tmp / "cache"), PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))


def serial(tmp: Path, study_path: Path, samples: int) -> dict:
    os.environ["LVMDO_CACHE"] = str(tmp / "cache")
    from lvmdo.pipeline.dispersion import run_dispersion
    from lvmdo.study import load_study

    study = load_study(study_path, [f"dispersion.samples={samples}"])
    rss, t_case = [], []
    t0 = time.perf_counter()

    def on_case(record):
        rss.append(proc_status_mb()["VmRSS"])
        t_case.append(time.perf_counter() - t0)

    out = run_dispersion(study, reports_root=tmp / "serial", on_case=on_case)
    wall = time.perf_counter() - t0
    s = out.result.summary
    recs = out.result.data["records"]
    return {"wall_s": wall, "nominal_wall_s": s["nominal"]["wall_time"], "n_cases": s["n_cases"],
            "n_failed": s["n_failed"], "warm_started": s["warm_started"], "rss_mb": rss,
            "rss_ratio_last_to_first": rss[-1] / rss[0] if rss else None,
            "samples": [{"sample": r["case"], "status": r["status"], "wall_time": r.get("wall_time"),
                         "iterations": r.get("iterations"), "objective": (r.get("summary") or {}).get("objective")}
                        for r in sorted(recs.values(), key=lambda r: r["case"])],
            "median_sample_wall_s": statistics.median(r.get("wall_time") or 0.0 for r in recs.values()),
            "reserve": s.get("reserve"), "objective": s.get("objective")}


def singles(tmp: Path, base: str, n: int) -> dict:
    walls = []
    for k in range(n):
        wall, rss, code, out = timed_process([sys.executable, "-m", "lvmdo", "run", base, "--json", "--quiet", "--out",
                                              str(tmp / f"single{k}")], env=_env(tmp), cwd=ROOT)
        walls.append(wall)
    return {"walls_s": walls, "median_s": statistics.median(walls)}


def mpi(tmp: Path, study_path: Path, samples: int, ranks: int) -> dict:
    launcher = Path(sys.executable).parent / "mpirun"
    launcher = str(launcher) if launcher.is_file() else shutil.which("mpirun")
    cmd = [launcher, "-n", str(ranks), "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else []) + \
        [sys.executable, "-m", "lvmdo", "doe", str(study_path), "--quiet", "--json", "--out", str(tmp / "mpi"),
         "--set", f"dispersion.samples={samples}"]
    wall, rss, code, out = timed_process(cmd, env=_env(tmp), cwd=ROOT)
    s = json.loads(out)
    return {"wall_s": wall, "ranks": s["ranks"], "n_failed": s["n_failed"],
            "objectives": [r["objective"] for r in s["samples"]]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", default="mc_vega_peo")
    ap.add_argument("--samples", type=int, default=16)
    ap.add_argument("--singles", type=int, default=2)
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--skip-mpi", action="store_true")
    args = ap.parse_args()
    study_path = ROOT / "studies" / f"{args.study}.toml"
    results = {"study": args.study, "samples": args.samples, "load_average_before": load_average()}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        results["serial"] = serial(tmp, study_path, args.samples)
        from lvmdo.study import load_study

        base = str(load_study(study_path, [f"dispersion.samples={args.samples}"]).dispersion._design.base_path)
        results["single"] = singles(tmp, base, args.singles)
        per = (results["serial"]["wall_s"] - results["serial"]["nominal_wall_s"]) / args.samples
        results["ratio_per_sample"] = per / results["single"]["median_s"]
        if not args.skip_mpi:
            results[f"mpi{args.ranks}"] = mpi(tmp, study_path, args.samples, args.ranks)
            results["speedup"] = results["serial"]["wall_s"] / results[f"mpi{args.ranks}"]["wall_s"]
            serial_obj = [r["objective"] for r in results["serial"]["samples"]]
            results["mpi_same_table"] = all(abs(a - b) <= 1e-9 * abs(b) for a, b in
                                            zip(results[f"mpi{args.ranks}"]["objectives"], serial_obj))
    path = write_results("dispersion", results)
    print(json.dumps({k: v for k, v in results.items() if k not in ("serial",)}, indent=2, default=str))
    print(path)


if __name__ == "__main__":
    main()
