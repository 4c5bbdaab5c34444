"""lvmdo vs an independent CasADi + IPOPT reference of the same Delta III GTO problem.

Whole processes as a user runs them: `lvmdo run studies/delta3_gto.toml` (report included) and
`python benchmarks/casadi_delta3.py` (10 intervals x 4 LGR points, exact Hessian), timed in
alternating pairs (lvmdo first in even pairs, the reference first in odd ones) with a baseline
process (`import openmdao.api, dymos`) in every pair; wall time and the peak RSS of each child
(wait4). The coloring cache is warm (one unmeasured lvmdo run fills it) unless --cold.
Issue 11's goal: lvmdo <= 0.8x the reference. Results: benchmarks/results/reference.json.

    python benchmarks/reference.py [--pairs 5] [--cold]

Needs the bench extra (`pip install casadi`).
"""
import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import load_average, timed_process, write_results  # noqa: E402
from delta3 import ROOT, baseline_once, run_once  # noqa: E402

REFERENCE = Path(__file__).resolve().parent / "casadi_delta3.py"


def casadi_once(intervals=10, points=4, max_iter=500):
    """One whole reference process; its wall time, peak RSS, exit code and result."""
    cmd = [sys.executable, str(REFERENCE), "--json", "--intervals", str(intervals), "--points", str(points),
           "--max-iter", str(max_iter)]
    wall, rss, code, out = timed_process(cmd, None, ROOT)
    s = json.loads(out)
    return {"wall_s": wall, "peak_rss_mb": rss, "exit_code": code, "iterations": s["iterations"],
            "final_mass": s["final_mass_kg"], "final_time": s["final_time_s"], "status": s["status"],
            "nlp_variables": s["nlp_variables"], **{k: v for k, v in s["timing"].items()}}


def lvmdo_once(cache_dir, reports, *overrides):
    """One whole `lvmdo run` of the Delta III study (benchmarks/delta3.py's run)."""
    return run_once(cache_dir, reports, *overrides)


def median(rows, key):
    vals = [r[key] for r in rows if isinstance(r.get(key), (int, float))]
    return statistics.median(vals) if vals else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--cold", action="store_true", help="empty coloring cache for every lvmdo run")
    args = ap.parse_args(argv)
    lv, ref, base, loads = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if not args.cold:
            lvmdo_once(tmp / "cache", tmp / "reports")     # fills the coloring cache, not measured
        for k in range(args.pairs):
            loads.append(load_average()[0])
            cache = tmp / (f"cold{k}" if args.cold else "cache")
            runs = [lambda: lv.append(lvmdo_once(cache, tmp / "reports")), lambda: ref.append(casadi_once())]
            for run in (runs if k % 2 == 0 else runs[::-1]):
                run()
            base.append(baseline_once())
    keys = ("wall_s", "peak_rss_mb", "iterations", "final_mass")
    summary = {
        "pairs": args.pairs, "coloring_cache": "cold" if args.cold else "warm",
        "lvmdo": {k: median(lv, k) for k in keys + ("setup_s", "guess_s", "solve_s", "resimulation_s", "other_s")},
        "casadi_reference": {k: median(ref, k) for k in keys + ("import_s", "build_s", "solve_s")},
        "baseline_import_openmdao_dymos": {k: median(base, k) for k in ("wall_s", "peak_rss_mb")},
        "load_average_1min": {"min": min(loads), "max": max(loads), "median": statistics.median(loads)},
        "runs": {"lvmdo": lv, "casadi_reference": ref, "baseline": base},
    }
    ratios = [a["wall_s"] / b["wall_s"] for a, b in zip(lv, ref)]
    summary["ratio_lvmdo_to_reference"] = {"of_medians": summary["lvmdo"]["wall_s"] / summary["casadi_reference"]["wall_s"],
                                           "median_of_pairs": statistics.median(ratios), "pairs": ratios, "goal": 0.8}
    b = summary["baseline_import_openmdao_dymos"]["wall_s"]
    summary["ratio_to_baseline"] = {"lvmdo": summary["lvmdo"]["wall_s"] / b,
                                    "casadi_reference": summary["casadi_reference"]["wall_s"] / b}
    summary["final_mass_difference_kg"] = summary["lvmdo"]["final_mass"] - summary["casadi_reference"]["final_mass"]
    path = write_results("reference", summary)
    print(json.dumps({k: v for k, v in summary.items() if k != "runs"}, indent=2))
    print(f"written: {path}")


if __name__ == "__main__":
    main()
