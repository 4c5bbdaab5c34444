"""Report cost benchmark: Delta III `lvmdo run` whole process, before/after the report moved off
the critical path (issue 11), and the time of `write_report` inside it.

Variants, each a whole `lvmdo run studies/delta3_gto.toml --json --quiet` process with a warm
total-coloring cache of its own (one untimed run first), run in alternating order per repeat:

* ``before``  — the lvmdo package of ``--before-rev`` (default: the merge base with ``main``),
  exported with ``git archive`` into a temporary directory: plots drawn in the main process;
* ``after``   — the lvmdo package of ``--after-rev`` (default ``HEAD``, exported the same way,
  so that editing the checkout during a run changes nothing), as a user runs it: two plot
  workers when a core is idle, plots in the main process otherwise (``plot_workers`` records
  which);
* ``after_pool`` — the same with ``LVMDO_PLOT_WORKERS=2`` (workers whatever the load), which
  separates the gain of the workers from the other changes (cheaper drawing, MPLBACKEND).

Every process runs through a small driver that wraps the trajectory report module's
``write_report`` with a timer (same wrapper for every variant), so ``write_report_s`` is
measured the same way before and after.  Peak RSS and CPU are those of the main process
(``wait4``; the plot workers are children of the forkserver, not of the main process).
The machine is shared: the load average is recorded beside each run, and medians are given.

    python benchmarks/report.py [--repeats 5] [--before-rev REV] [--after-rev REV] [--no-pool]
Results: benchmarks/results/report.json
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

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import write_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
STUDY = "studies/delta3_gto.toml"

DRIVER = r'''
import json, os, sys, time
if __name__ == "__main__":
    from lvmdo.cli import main
    import lvmdo.reports.trajectory_report as report
    inner = report.write_report
    def write_report(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return inner(*args, **kwargs)
        finally:
            with open(os.environ["BENCH_TIMING_FILE"], "w") as fh:
                json.dump({"write_report_s": time.perf_counter() - t0}, fh)
    report.write_report = write_report
    sys.exit(main(sys.argv[1:]))
'''


def _export(rev: str, dest: Path) -> Path:
    """The lvmdo package (and the data files it reads from the repository root) of git revision
    ``rev`` under ``dest`` (a PYTHONPATH entry)."""
    dest.mkdir(parents=True, exist_ok=True)
    paths = [p for p in ("lvmdo", "components", "studies")
             if subprocess.run(["git", "cat-file", "-e", f"{rev}:{p}"], cwd=ROOT, capture_output=True).returncode == 0]
    archive = subprocess.run(["git", "archive", rev, *paths], cwd=ROOT, capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return dest


def _run(pythonpath: Path, cache: Path, reports: Path, driver: Path, extra_env=None) -> dict:
    timing = reports / "timing.json"
    reports.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1", LVMDO_CACHE=str(cache),
               PYTHONPATH=str(pythonpath), BENCH_TIMING_FILE=str(timing), **(extra_env or {}))
    env.pop("MPLBACKEND", None)  # each variant sets (or not) what its own cli sets
    cmd = [sys.executable, str(driver), "run", STUDY, "--json", "--quiet", "--out", str(reports)]
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    code = os.waitstatus_to_exitcode(status)
    s = json.loads(out)
    run_dir = Path(s["run_dir"])
    pngs = len(list((run_dir / "plots").glob("*.png")))
    t = s["nlp"]["timing"]
    return {"wall_s": wall, "cpu_main_s": usage.ru_utime + usage.ru_stime, "peak_rss_main_mb": usage.ru_maxrss / 1024.0,
            "exit_code": code, "write_report_s": json.loads(timing.read_text())["write_report_s"],
            "pngs": pngs, "html": (run_dir / "report.html").is_file(), "final_mass": s["final_mass"],
            "iterations": s["nlp"]["iterations"], "load_avg_1min": load, "plot_workers": s.get("plot_workers"), **{f"{k}_s": v for k, v in t.items()}}


def _median(rows, key):
    vals = [r[key] for r in rows if isinstance(r.get(key), (int, float))]
    return statistics.median(vals) if vals else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--before-rev", default=None, help="git revision of the 'before' lvmdo (default: merge-base HEAD main)")
    ap.add_argument("--after-rev", default="HEAD", help="git revision of the 'after' lvmdo (default: HEAD)")
    ap.add_argument("--no-pool", action="store_true", help="skip the after_pool variant")
    args = ap.parse_args(argv)
    rev = args.before_rev or subprocess.run(["git", "merge-base", "HEAD", "main"], cwd=ROOT, capture_output=True,
                                            text=True, check=True).stdout.strip()
    rev = subprocess.run(["git", "rev-parse", rev], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    head = subprocess.run(["git", "rev-parse", args.after_rev], cwd=ROOT, capture_output=True, text=True,
                          check=True).stdout.strip()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        driver = tmp / "bench_driver.py"
        driver.write_text(DRIVER)
        after = _export(head, tmp / "after")
        variants = {"before": (_export(rev, tmp / "before"), {}), "after": (after, {})}
        if not args.no_pool:
            variants["after_pool"] = (after, {"LVMDO_PLOT_WORKERS": "2"})
        for name, (path, env) in variants.items():  # warm each variant's coloring cache, untimed
            _run(path, tmp / f"cache_{name}", tmp / "warm", driver, env)
        runs = {name: [] for name in variants}
        names = list(variants)
        for k in range(args.repeats):
            order = names if k % 2 == 0 else names[::-1]  # alternate: machine load drifts
            for name in order:
                path, env = variants[name]
                row = _run(path, tmp / f"cache_{name}", tmp / f"r_{name}", driver, env)
                runs[name].append(row)
                print(f"repeat {k + 1} {name}: wall {row['wall_s']:.2f} s, write_report {row['write_report_s']:.2f} s, "
                      f"load {row['load_avg_1min']:.1f}", file=sys.stderr)
    keys = ["wall_s", "write_report_s", "cpu_main_s", "peak_rss_main_mb", "setup_s", "guess_s", "solve_s",
            "resimulation_s", "load_avg_1min"]
    med = {name: {k: _median(rows, k) for k in keys} for name, rows in runs.items()}
    for name, rows in runs.items():
        med[name]["all_pngs"] = all(r["pngs"] == 17 and r["html"] for r in rows)
        med[name]["final_mass"] = rows[-1]["final_mass"]
    summary = {
        "study": STUDY, "repeats": args.repeats, "before_rev": rev, "after_rev": head,
        "median": med,
        "ratio_after_to_before": {k: med["after"][k] / med["before"][k] for k in ("wall_s", "write_report_s", "cpu_main_s")},
        "runs": runs,
        "note": "whole `lvmdo run` processes, warm coloring cache, alternating order; the machine's 2 cores are "
                "shared with other jobs (load_avg_1min per run)",
    }
    path = write_results("report", summary)
    print(json.dumps({k: summary[k] for k in ("median", "ratio_after_to_before")}, indent=2))
    print(f"written: {path}")


if __name__ == "__main__":
    main()
