"""Initial guess and re-simulation wall times of the five missions (issue 11), in-process.

Per mission: the guess is :func:`lvmdo.trajectory.guess.apply_guess` on every problem the study's
strategy builds before its solves (the whole mission, and for ``transfer_first`` also its first
step, lvmdo.trajectory.strategy.transfer_study), timed ``--repeats`` times on the built problems;
the re-simulation is :func:`lvmdo.post.resimulate.resimulate` of the solved controls, timed
``--repeats`` times after one solve (lvmdo.approaches.trajectory_study.solve). Medians of wall
and CPU (process) time; the load average before and after each mission, since the machine is
shared. Results: benchmarks/results/guess.json.

    python benchmarks/guess.py [--repeats 3] [--missions delta3_gto vega_leto] [--no-resim]
"""
import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import load_average, write_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MISSIONS = ["delta3_gto", "vega_leto", "vega_peo", "vega_sso", "taurus_sso"]


def timed(fn, repeats):
    """(median wall s, median CPU s, all walls) of ``repeats`` calls of fn."""
    walls, cpus = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return statistics.median(walls), statistics.median(cpus), walls


def guess_problems(study):
    """(name, study) of every problem whose guess the strategy computes before a solve."""
    out = [("whole_mission", study)]
    if study.solve.strategy == "transfer_first":
        from lvmdo.trajectory.strategy import transfer_study

        out.append(("transfer_orbit", transfer_study(study)[0]))
    return out


def bench_mission(name, repeats, resim):
    from lvmdo.study import load_study
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    study = load_study(ROOT / "studies" / f"{name}.toml")
    row = {"load_before": load_average(), "guess": {}}
    wall = cpu = 0.0
    for label, st in guess_problems(study):
        tp = build_trajectory_problem(st)
        hist = []
        w, c, walls = timed(lambda: hist.append(apply_guess(st, tp)), repeats)
        row["guess"][label] = {"wall_s": w, "cpu_s": c, "walls": walls, "guess_final_mass": float(hist[-1][-1].m[-1]),
                               "guess_final_time": float(hist[-1][-1].t[-1])}
        wall, cpu = wall + w, cpu + c
    row["guess_wall_s"], row["guess_cpu_s"] = wall, cpu
    if resim:
        from lvmdo.approaches.trajectory_study import solve
        from lvmdo.post.resimulate import resimulate

        with tempfile.TemporaryDirectory() as tmp:
            res = solve(study, Path(tmp))
        tp, sol = res.data["problem"], res.data["solution"]
        w, c, walls = timed(lambda: resimulate(study, tp, sol), repeats)
        err = resimulate(study, tp, sol)
        row.update(resim_wall_s=w, resim_cpu_s=c, resim_walls=walls, status=res.status,
                   iterations=res.summary["nlp"]["iterations"], payload_mass=res.summary["payload_mass"],
                   final_mass=res.summary["final_mass"],
                   resimulation_error={k: v for k, v in err.items() if k not in ("histories", "final_state")})
    row["load_after"] = load_average()
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--missions", nargs="+", default=MISSIONS, choices=MISSIONS)
    ap.add_argument("--no-resim", action="store_true", help="time the guesses only (no solve)")
    args = ap.parse_args(argv)
    rows = {}
    for name in args.missions:
        rows[name] = row = bench_mission(name, args.repeats, not args.no_resim)
        line = f"{name:12s} guess {row['guess_wall_s']:.3f} s wall ({row['guess_cpu_s']:.3f} CPU)"
        if "resim_wall_s" in row:
            line += (f"  resim {row['resim_wall_s']:.3f} s wall ({row['resim_cpu_s']:.3f} CPU)  {row['status']}"
                     f" {row['iterations']} it  payload {row['payload_mass']:.2f} kg  final {row['final_mass']:.2f} kg")
        print(line, f" load {row['load_before'][0]:.1f}->{row['load_after'][0]:.1f}", flush=True)
    path = write_results("guess", {"repeats": args.repeats, "missions": rows})
    print(path)


if __name__ == "__main__":
    main()
