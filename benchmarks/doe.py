"""DOE benchmark: an 8-case Delta III sweep (payload mass 4000-4420 kg, thesis Sec 4.2 mission)
serial vs 2 MPI ranks, and the same N cases as one ``lvmdo doe`` vs N cold ``lvmdo run``.

Every measurement is a whole process as a user runs it, with an empty coloring cache:
  - ``doe_serial``       ``lvmdo doe`` (a report per case, as ``lvmdo run`` writes one)
  - ``doe_serial_lean``  the same with ``[doe] case_reports = false`` (the table only)
  - ``doe_mpi2``         ``mpirun -n 2 lvmdo doe`` with ``case_reports = false``
  - ``doe_serial_lean_warm``  ``case_reports = false`` and ``warm_start = true``
  - ``cold_single``      N separate ``lvmdo run studies/delta3_gto.toml --set vehicle.payload_mass=...``
    each with its own empty cache (what N what-ifs cost without the DOE)
plus the 363-case staging trade study. Results: benchmarks/results/doe.json.

    python benchmarks/doe.py [--cases 8] [--skip-mpi] [--parts lean,warm --merge]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import write_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _doe_file(tmp: Path, n: int, case_reports: bool, warm: bool = False) -> Path:
    masses = ", ".join(str(4000 + 60 * k) for k in range(n))
    path = tmp / f"bench_doe_{'reports' if case_reports else 'lean'}{'_warm' if warm else ''}.toml"
    path.write_text(f'''[study]
name = "bench_doe"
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
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode not in (0, 1):
        raise RuntimeError(f"{cmd} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return wall, proc.stdout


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
    wall, out = _timed(cmd, _env(cache))
    s = json.loads(out)
    import csv

    with open(s["case_table"], newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {"wall_s": wall, "doe_wall_time_s": s["wall_time"], "n_cases": s["n_cases"], "n_failed": s["n_failed"],
            "ranks": s["ranks"], "iterations": [int(float(r["iterations"])) for r in rows if r["iterations"]],
            "final_mass": [float(r["final_mass"]) for r in rows if r["final_mass"]],
            "case_wall_s": [float(r["wall_time [s]"]) for r in rows]}


def cold_singles(tmp: Path, n: int) -> dict:
    walls, masses, iters = [], [], []
    for k in range(n):
        cache = tmp / f"cache_cold_{k}"
        cmd = [sys.executable, "-m", "lvmdo", "run", "studies/delta3_gto.toml", "--quiet", "--json",
               "--out", str(tmp / "cold"), "--set", f'vehicle.payload_mass=[{4000 + 60 * k}, "kg"]']
        wall, out = _timed(cmd, _env(cache))
        s = json.loads(out)
        walls.append(wall)
        masses.append(s["final_mass"])
        iters.append(s["nlp"]["iterations"])
    return {"wall_s": sum(walls), "per_run_s": walls, "final_mass": masses, "iterations": iters}


def staging_trade(tmp: Path) -> dict:
    wall, out = _timed([sys.executable, "-m", "lvmdo", "doe", "studies/doe_staging_trade.toml", "--quiet", "--json",
                        "--out", str(tmp / "trade")], _env(tmp / "cache_trade"))
    s = json.loads(out)
    return {"wall_s": wall, "doe_wall_time_s": s["wall_time"], "n_cases": s["n_cases"], "n_failed": s["n_failed"]}


PARTS = ("trade", "lean", "mpi2", "warm", "reports", "cold")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--skip-mpi", action="store_true")
    ap.add_argument("--parts", default=",".join(PARTS), help=f"comma-separated subset of {PARTS}")
    ap.add_argument("--merge", action="store_true", help="update benchmarks/results/doe.json instead of replacing it")
    args = ap.parse_args()
    n, parts = args.cases, set(args.parts.split(","))
    if args.skip_mpi:
        parts.discard("mpi2")
    from _common import RESULTS_DIR

    old = RESULTS_DIR / "doe.json"
    out = json.loads(old.read_text()) if args.merge and old.is_file() else {}
    for k in ("benchmark", "timestamp", "machine"):
        out.pop(k, None)
    out.update({"cases": n, f"load_average_start_{'_'.join(sorted(parts))}": os.getloadavg()})
    with tempfile.TemporaryDirectory(prefix="lvmdo-bench-doe-") as tmpname:
        tmp = Path(tmpname)
        if "trade" in parts:
            out["staging_trade"] = staging_trade(tmp)
            print("staging trade", out["staging_trade"], flush=True)
        if "lean" in parts:
            out["doe_serial_lean"] = run_doe(tmp, _doe_file(tmp, n, False), "lean")
            print("doe serial lean", out["doe_serial_lean"]["wall_s"], flush=True)
        if "mpi2" in parts:
            out["doe_mpi2"] = run_doe(tmp, _doe_file(tmp, n, False), "mpi2", mpi=2)
            print("doe mpi2", out["doe_mpi2"]["wall_s"], flush=True)
        if "warm" in parts:
            out["doe_serial_lean_warm"] = run_doe(tmp, _doe_file(tmp, n, False, warm=True), "warm")
            print("doe serial lean warm", out["doe_serial_lean_warm"]["wall_s"], flush=True)
        if "reports" in parts:
            out["doe_serial"] = run_doe(tmp, _doe_file(tmp, n, True), "reports")
            print("doe serial", out["doe_serial"]["wall_s"], flush=True)
        if "cold" in parts:
            out["cold_single"] = cold_singles(tmp, n)
            print("cold singles", out["cold_single"]["wall_s"], flush=True)
    # ratios only between measurements of this invocation (taken back to back, same machine load)
    fresh = {"staging_trade": "trade", "doe_serial_lean": "lean", "doe_mpi2": "mpi2", "doe_serial_lean_warm": "warm",
             "doe_serial": "reports", "cold_single": "cold"}
    for key, part in fresh.items():
        if part not in parts and f"{key}" in out:
            out.setdefault("earlier", {})[key] = out.pop(key)
    if "doe_mpi2" in out and "doe_serial_lean" in out:
        out["speedup_mpi2"] = out["doe_serial_lean"]["wall_s"] / out["doe_mpi2"]["wall_s"]
        out["same_results_mpi2"] = out["doe_mpi2"]["final_mass"] == out["doe_serial_lean"]["final_mass"]
    if "cold_single" in out:
        cold = out["cold_single"]["wall_s"]
        for key, name in (("doe_serial", "ratio_doe_to_cold"), ("doe_serial_lean", "ratio_doe_lean_to_cold"),
                          ("doe_serial_lean_warm", "ratio_doe_lean_warm_to_cold")):
            if key in out:
                out[name] = out[key]["wall_s"] / cold
    if "doe_serial_lean_warm" in out and "doe_serial_lean" in out:
        w, c = out["doe_serial_lean_warm"], out["doe_serial_lean"]
        out["warm_iterations_total"] = sum(w["iterations"])
        out["cold_iterations_total"] = sum(c["iterations"])
        out["warm_max_final_mass_difference_kg"] = max(abs(a - b) for a, b in zip(w["final_mass"], c["final_mass"]))
    out[f"load_average_end_{'_'.join(sorted(parts))}"] = os.getloadavg()
    out["notes"] = ("whole processes, one repeat each (each measurement costs minutes on the shared machine); "
                    "empty coloring cache per measurement; goal: ratio_doe_to_cold <= 0.5, speedup_mpi2 >= 1.8")
    path = write_results("doe", out)
    print(json.dumps({k: v for k, v in out.items() if not isinstance(v, dict)}, indent=2))
    print(path)


if __name__ == "__main__":
    main()
