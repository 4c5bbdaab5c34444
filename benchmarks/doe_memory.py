"""DOE memory benchmark (issue 13: memory flat across cases): N Delta III trajectory cases
(payload 4000 kg + 20 kg steps, thesis Sec 4.2 mission) in one process, through the same
``run_doe`` as ``lvmdo doe``, with the resident set size after every case.

Recorded after each case: VmRSS (current) and VmHWM (peak so far) from /proc/self/status, MiB.
Goal: RSS after case 20 <= 1.2 x RSS after case 2 (``rss_ratio_last_to_2``).
Results: benchmarks/results/doe_memory.json.

    python benchmarks/doe_memory.py [--cases 20] [--reports] [--warm]
"""
import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import doe as doe_bench  # noqa: E402  (the DOE study file of benchmarks/doe.py)
from _common import load_average, write_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def proc_status_mb() -> dict:
    """VmRSS and VmHWM of this process, MiB (Linux /proc/self/status, kB)."""
    out = {}
    with open("/proc/self/status") as fh:
        for line in fh:
            key, _, rest = line.partition(":")
            if key in ("VmRSS", "VmHWM"):
                out[key] = int(rest.split()[0]) / 1024.0
    return out


def _doe_file(tmp: Path, n: int, reports: bool, warm: bool) -> Path:
    return doe_bench._doe_file(tmp, n, reports, warm, step=20, name="bench_doe_memory")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=20)
    ap.add_argument("--reports", action="store_true", help="a full report per case (the trajectory default)")
    ap.add_argument("--warm", action="store_true", help="warm_start = true")
    args = ap.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("OPENMDAO_USE_MPI", "0")
    with tempfile.TemporaryDirectory(prefix="lvmdo-bench-doe-mem-") as tmpname:
        tmp = Path(tmpname)
        os.environ["LVMDO_CACHE"] = str(tmp / "cache")
        from lvmdo.pipeline.doe import run_doe
        from lvmdo.study import load_study

        study = load_study(str(_doe_file(tmp, args.cases, args.reports, args.warm)), [])
        before = proc_status_mb()
        per_case = []
        t0 = time.perf_counter()

        def on_case(record):
            per_case.append({"case": record["case"], "status": record["status"],
                             "final_mass": record["final_mass"], "wall_s": record["wall_time"],
                             **proc_status_mb()})
            print(per_case[-1], flush=True)

        load0 = load_average()
        outcome = run_doe(study, tmp / "reports", on_case=on_case)
        wall = time.perf_counter() - t0
    rss = [c["VmRSS"] for c in per_case]
    out = {"cases": args.cases, "case_reports": args.reports, "warm_start": args.warm,
           "status": outcome.result.status, "wall_s": wall, "rss_before_mb": before,
           "per_case": per_case, "rss_after_case_2_mb": rss[1], "rss_after_last_mb": rss[-1],
           "rss_ratio_last_to_2": rss[-1] / rss[1],
           "hwm_ratio_last_to_2": per_case[-1]["VmHWM"] / per_case[1]["VmHWM"],
           "load_average_start": load0, "load_average_end": load_average(),
           "notes": "one process, run_doe as lvmdo doe runs it; VmRSS / VmHWM from /proc/self/status "
                    "after each case; goal rss_ratio_last_to_2 <= 1.2"}
    name = "doe_memory" + ("_reports" if args.reports else "") + ("_warm" if args.warm else "")
    print({k: v for k, v in out.items() if k != "per_case"})
    print(write_results(name, out))


if __name__ == "__main__":
    main()
