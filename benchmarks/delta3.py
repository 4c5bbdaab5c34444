"""Delta III GTO benchmark: the whole `lvmdo run studies/delta3_gto.toml` as a user runs it.

Measures, per repeat, the whole-process wall time and peak RSS of the CLI in a subprocess, with
a cold total-coloring cache (empty cache dir) and a warm one, and reads the setup / guess /
solve / re-simulation split and the IPOPT iteration count from the run's summary.json.
A baseline beside it, a process that only imports openmdao and dymos (the floor of any run),
gives a machine-independent ratio. Results: benchmarks/results/delta3.json (medians).

    python benchmarks/delta3.py [--repeats 3] [--compare-guesses]
"""
import argparse
import json
import os
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import timed_process, write_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
STUDY = "studies/delta3_gto.toml"


def run_once(cache_dir, reports, *overrides):
    env = dict(os.environ, OPENMDAO_USE_MPI="0", LVMDO_CACHE=str(cache_dir))
    cmd = [sys.executable, "-m", "lvmdo", "run", STUDY, "--json", "--quiet", "--out", str(reports)]
    for o in overrides:
        cmd += ["--set", o]
    wall, rss, code, out = timed_process(cmd, env, ROOT)
    s = json.loads(out)
    t = s["nlp"]["timing"]
    return {"wall_s": wall, "peak_rss_mb": rss, "exit_code": code, "iterations": s["nlp"]["iterations"],
            "final_mass": s["final_mass"], "final_time": s["final_time"], "status": s["status"],
            "coloring_cached": s["nlp"].get("coloring_cached"), **{f"{k}_s": v for k, v in t.items()},
            "other_s": wall - sum(t.values())}


def baseline_once():
    env = dict(os.environ, OPENMDAO_USE_MPI="0")
    wall, rss, code, _ = timed_process([sys.executable, "-c", "import openmdao.api, dymos"], env, ROOT)
    return {"wall_s": wall, "peak_rss_mb": rss, "exit_code": code}


def _median(rows, key):
    vals = [r[key] for r in rows if isinstance(r.get(key), (int, float))]
    return statistics.median(vals) if vals else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--compare-guesses", action="store_true",
                    help="also solve once from each initial guess (guided_ascent, linear, thesis_constant)")
    args = ap.parse_args(argv)
    cold, warm, base = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeats):
            base.append(baseline_once())
            cache = Path(tmp) / f"cache{k}"
            cold.append(run_once(cache, Path(tmp) / "reports"))
            warm.append(run_once(cache, Path(tmp) / "reports"))
    keys = ["wall_s", "peak_rss_mb", "iterations", "setup_s", "guess_s", "solve_s", "resimulation_s", "other_s"]
    summary = {
        "study": STUDY,
        "repeats": args.repeats,
        "baseline_import_openmdao_dymos": {k: _median(base, k) for k in ("wall_s", "peak_rss_mb")},
        "cold_coloring_cache": {k: _median(cold, k) for k in keys},
        "warm_coloring_cache": {k: _median(warm, k) for k in keys},
        "final_mass": cold[-1]["final_mass"], "final_time": cold[-1]["final_time"],
        "runs": {"cold": cold, "warm": warm, "baseline": base},
        "reference": "benchmarks/reference.py times the CasADi + IPOPT reference beside this run",
    }
    if args.compare_guesses:
        with tempfile.TemporaryDirectory() as tmp:
            summary["guesses"] = {
                kind: {k: r[k] for k in ("status", "iterations", "final_mass", "wall_s")}
                for kind in ("guided_ascent", "linear", "thesis_constant")
                for r in [run_once(Path(tmp) / "cache", Path(tmp) / "reports", f'guess.kind="{kind}"')]
            }
    b = summary["baseline_import_openmdao_dymos"]["wall_s"]
    for case in ("cold_coloring_cache", "warm_coloring_cache"):
        summary[case]["ratio_to_baseline"] = summary[case]["wall_s"] / b
    path = write_results("delta3", summary)
    print(json.dumps({k: summary[k] for k in ("baseline_import_openmdao_dymos", "cold_coloring_cache",
                                              "warm_coloring_cache", "final_mass", "guesses") if k in summary},
                     indent=2))
    print(f"written: {path}")


if __name__ == "__main__":
    main()
