"""DOE benchmark: an 8-case Delta III sweep (payload mass 4000-4420 kg, thesis Sec 4.2 mission)
serial vs 2 MPI ranks, and the same N cases as one ``lvmdo doe`` vs N cold ``lvmdo run``.

Every measurement is a whole process as a user runs it, with an empty coloring cache:
  - ``doe_serial``       ``lvmdo doe`` (a report per case, as ``lvmdo run`` writes one)
  - ``doe_serial_lean``  the same with ``[doe] case_reports = false`` (the table only: lean cases)
  - ``doe_mpi2``         ``mpirun -n 2 lvmdo doe`` with ``case_reports = false``
  - ``doe_serial_lean_warm``  ``case_reports = false`` and ``warm_start = true``
  - ``cold_single``      N separate ``lvmdo run studies/delta3_gto.toml --set vehicle.payload_mass=...``
    each with its own empty cache (what N what-ifs cost without the DOE)
  - ``apogee_serial`` / ``apogee_mpi2``  ``lvmdo doe studies/doe_delta3_apogee.toml`` (20 cases, its
    own settings: a report per case) serial and on 2 ranks
plus the 363-case staging trade study. Each measurement records wall and CPU seconds (the CPU of
the process and its children: less sensitive to the load of the shared machine than the wall) and
the load average before it; with ``--repeats R`` the parts are run R times in turn (back to back)
and the medians are reported. Results: benchmarks/results/doe.json.

    python benchmarks/doe.py [--cases 8] [--repeats 1] [--skip-mpi] [--parts lean,warm --merge]
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import write_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _doe_file(tmp: Path, n: int, case_reports: bool, warm: bool = False, step: int = 60,
              name: str = "bench_doe") -> Path:
    """A DOE of ``n`` Delta III payload masses 4000, 4000 + step, … kg (also benchmarks/doe_memory.py)."""
    masses = ", ".join(str(4000 + step * k) for k in range(n))
    path = tmp / f"{name}_{'reports' if case_reports else 'lean'}{'_warm' if warm else ''}.toml"
    path.write_text(f'''[study]
name = "{name}"
kind = "doe"
[doe]
base = "{ROOT / 'studies' / 'delta3_gto.toml'}"
case_reports = {"true" if case_reports else "false"}
warm_start = {"true" if warm else "false"}
[doe.factors]
"vehicle.payload_mass" = [[{masses}], "kg"]
''', encoding="utf-8")
    return path


def _timed(cmd, env):
    """(wall s, CPU s of the child processes, stdout, load average before) of one command."""
    load = os.getloadavg()
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if proc.returncode not in (0, 1):
        raise RuntimeError(f"{cmd} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return wall, cpu, proc.stdout, list(load)


def _env(cache: Path):
    return dict(os.environ, OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1", LVMDO_CACHE=str(cache),
                PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))


def run_doe(tmp: Path, study: Path, tag: str, mpi: int = 0) -> dict:
    cache = tmp / f"cache_{tag}"
    cmd = [sys.executable, "-m", "lvmdo", "doe", str(study), "--quiet", "--json", "--out", str(tmp / tag)]
    if mpi:
        launcher = Path(sys.executable).parent / "mpirun"
        launcher = str(launcher) if launcher.is_file() else shutil.which("mpirun")
        flags = ["--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
        cmd = [launcher, "-n", str(mpi), *flags] + cmd
    wall, cpu, out, load = _timed(cmd, _env(cache))
    s = json.loads(out)
    import csv

    with open(s["case_table"], newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {"wall_s": wall, "cpu_s": cpu, "load_average_before": load, "doe_wall_time_s": s["wall_time"],
            "n_cases": s["n_cases"], "n_failed": s["n_failed"], "ranks": s["ranks"],
            "status": [r["status"] for r in rows], "payload_mass": [float(r["payload_mass"]) if r["payload_mass"] else None for r in rows], "iterations": [int(float(r["iterations"])) for r in rows if r["iterations"]],
            "final_mass": [float(r["final_mass"]) for r in rows if r["final_mass"]],
            "case_wall_s": [float(r["wall_time [s]"]) for r in rows]}


def cold_singles(tmp: Path, n: int) -> dict:
    walls, cpus, masses, iters, statuses, loads = [], [], [], [], [], []
    for k in range(n):
        cache = tmp / f"cache_cold_{k}"
        shutil.rmtree(cache, ignore_errors=True)  # a repeat starts from an empty cache too
        cmd = [sys.executable, "-m", "lvmdo", "run", "studies/delta3_gto.toml", "--quiet", "--json",
               "--out", str(tmp / "cold"), "--set", f'vehicle.payload_mass=[{4000 + 60 * k}, "kg"]']
        wall, cpu, out, load = _timed(cmd, _env(cache))
        s = json.loads(out)
        walls.append(wall)
        cpus.append(cpu)
        loads.append(load)
        masses.append(s["final_mass"])
        statuses.append(s["status"])
        iters.append(s["nlp"]["iterations"])
    return {"wall_s": sum(walls), "cpu_s": sum(cpus), "per_run_s": walls, "per_run_cpu_s": cpus,
            "load_average_before": loads, "final_mass": masses, "status": statuses, "iterations": iters}


def staging_trade(tmp: Path) -> dict:
    wall, cpu, out, load = _timed([sys.executable, "-m", "lvmdo", "doe", "studies/doe_staging_trade.toml", "--quiet",
                                   "--json", "--out", str(tmp / "trade")], _env(tmp / "cache_trade"))
    s = json.loads(out)
    return {"wall_s": wall, "cpu_s": cpu, "load_average_before": load, "doe_wall_time_s": s["wall_time"],
            "n_cases": s["n_cases"], "n_failed": s["n_failed"]}


PARTS = ("trade", "lean", "mpi2", "warm", "reports", "cold", "apogee", "apogee_mpi2")
#: part -> key in the JSON
KEYS = {"trade": "staging_trade", "lean": "doe_serial_lean", "mpi2": "doe_mpi2", "warm": "doe_serial_lean_warm",
        "reports": "doe_serial", "cold": "cold_single", "apogee": "apogee_serial", "apogee_mpi2": "apogee_mpi2"}


def measure(part: str, tmp: Path, n: int, rep: int) -> dict:
    sub = tmp / f"{part}_{rep}"
    sub.mkdir()
    if part == "trade":
        return staging_trade(sub)
    if part == "cold":
        return cold_singles(sub, n)
    apogee = ROOT / "studies" / "doe_delta3_apogee.toml"
    study = {"lean": lambda: _doe_file(sub, n, False), "mpi2": lambda: _doe_file(sub, n, False),
             "warm": lambda: _doe_file(sub, n, False, warm=True), "reports": lambda: _doe_file(sub, n, True),
             "apogee": lambda: apogee, "apogee_mpi2": lambda: apogee}[part]()
    return run_doe(sub, study, part, mpi=2 if part.endswith("mpi2") else 0)


def _median(runs: list[dict]) -> dict:
    """The last run's record with wall_s / cpu_s the medians of the runs (and each run's)."""
    out = dict(runs[-1])
    if len(runs) > 1:
        for key in ("wall_s", "cpu_s"):
            out[f"{key}_repeats"] = [r[key] for r in runs]
            out[key] = statistics.median(out[f"{key}_repeats"])
        out["load_average_before"] = [r["load_average_before"] for r in runs]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--repeats", type=int, default=1, help="run the parts this many times in turn (medians)")
    ap.add_argument("--skip-mpi", action="store_true")
    ap.add_argument("--parts", default=",".join(PARTS), help=f"comma-separated subset of {PARTS}")
    ap.add_argument("--merge", action="store_true", help="update benchmarks/results/doe.json instead of replacing it")
    args = ap.parse_args()
    n, parts = args.cases, set(args.parts.split(","))
    if args.skip_mpi:
        parts -= {"mpi2", "apogee_mpi2"}
    from _common import RESULTS_DIR

    old = RESULTS_DIR / "doe.json"
    out = {}
    if args.merge and old.is_file():  # the earlier invocations' numbers kept apart (other machine loads)
        earlier = json.loads(old.read_text())
        before = earlier.pop("earlier", [])
        out["earlier"] = [earlier] + (before if isinstance(before, list) else [before])
    out.update({"cases": n, f"load_average_start_{'_'.join(sorted(parts))}": os.getloadavg()})
    runs = {p: [] for p in PARTS if p in parts}
    with tempfile.TemporaryDirectory(prefix="lvmdo-bench-doe-") as tmpname:
        tmp = Path(tmpname)
        for rep in range(args.repeats):
            for part in runs:
                runs[part].append(measure(part, tmp, n, rep))
                print(part, rep, {k: v for k, v in runs[part][-1].items() if k in ("wall_s", "cpu_s")}, flush=True)
    for part, done in runs.items():
        out[KEYS[part]] = _median(done)
    out["repeats"] = args.repeats
    # ratios only between measurements of this invocation (taken back to back, same machine load)
    for a, b, name in (("doe_serial_lean", "doe_mpi2", "speedup_mpi2"), ("apogee_serial", "apogee_mpi2", "speedup_apogee_mpi2")):
        if a in out and b in out:
            out[name] = out[a]["wall_s"] / out[b]["wall_s"]
            out[f"same_results_{name[8:]}"] = out[a]["final_mass"] == out[b]["final_mass"]
    if "cold_single" in out:
        cold = out["cold_single"]
        for key, name in (("doe_serial", "ratio_doe_to_cold"), ("doe_serial_lean", "ratio_doe_lean_to_cold"),
                          ("doe_serial_lean_warm", "ratio_doe_lean_warm_to_cold")):
            if key in out:
                out[name] = out[key]["wall_s"] / cold["wall_s"]
                out[f"{name}_cpu"] = out[key]["cpu_s"] / cold["cpu_s"]
                # the rows of the case table against the cold runs' (goal: within 0.5 kg, same status)
                out[f"{name}_max_final_mass_difference_kg"] = max(
                    abs(a - b) for a, b in zip(out[key]["final_mass"], cold["final_mass"]))
                out[f"{name}_same_status"] = out[key]["status"] == cold["status"]
    if "doe_serial_lean_warm" in out and "doe_serial_lean" in out:
        w, c = out["doe_serial_lean_warm"], out["doe_serial_lean"]
        out["warm_iterations_total"] = sum(w["iterations"])
        out["cold_iterations_total"] = sum(c["iterations"])
        out["warm_max_final_mass_difference_kg"] = max(abs(a - b) for a, b in zip(w["final_mass"], c["final_mass"]))
    out[f"load_average_end_{'_'.join(sorted(parts))}"] = os.getloadavg()
    out["notes"] = ("whole processes; wall_s / cpu_s medians over `repeats` runs taken in turn; cpu_s = user + "
                    "system of the process and its children; empty coloring cache per measurement; goals (issue 13): "
                    "ratio_doe_*_to_cold <= 0.5 with final masses within 0.5 kg and the same statuses, "
                    "speedup_mpi2 >= 1.8")
    path = write_results("doe", out)
    print(json.dumps({k: v for k, v in out.items() if not isinstance(v, dict)}, indent=2))
    print(path)


if __name__ == "__main__":
    main()
