"""Mesh scaling of the Delta III GTO problem: lvmdo vs the CasADi + IPOPT reference.

For each mesh size N (segments per phase), one whole `lvmdo run studies/delta3_gto.toml` with
`--set phases.K.segments=N` for its four phases (Dymos Radau, order 3: 3 LGR nodes per segment)
and one whole `python benchmarks/casadi_delta3.py --intervals N` (4 LGR points per interval),
with an empty coloring cache (the first run on a new mesh; --warm fills it first) and a baseline
process (`import openmdao.api, dymos`) beside each. Reports wall time, IPOPT iterations, status,
final mass and peak RSS, and the growth t(N)/t(10) of each. Issue 11's goal: lvmdo's growth at
40 segments <= 2.5x, optimal at 80, final masses within 1 kg.
Results: benchmarks/results/mesh.json (mesh_warm.json with --warm).

    python benchmarks/mesh.py [--sizes 10 20 40 80] [--warm] [--repeats 1] [--skip-reference-above N]
"""
import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import load_average, write_results  # noqa: E402
from delta3 import baseline_once, run_once  # noqa: E402
from reference import casadi_once  # noqa: E402

PHASES = 4   # studies/delta3_gto.toml: boost6, boost3, core, upper

KEYS = ("wall_s", "peak_rss_mb", "iterations", "status", "final_mass", "final_time", "exit_code")


def lvmdo_mesh(n, tmp, warm):
    sets = [f"phases.{k}.segments={n}" for k in range(PHASES)]
    cache = tmp / f"cache{n}"
    if warm:
        run_once(cache, tmp / "reports", *sets)
    r = run_once(cache, tmp / "reports", *sets)
    return {k: r.get(k) for k in KEYS + ("setup_s", "guess_s", "solve_s", "resimulation_s", "coloring_cached")}


def growth(rows):
    """t(N)/t(first N) of each program, raw and with each wall time divided by its row's baseline
    (the load of a shared machine drifts between rows; the baseline ran beside each)."""
    first = rows[0]
    raw, per_baseline = {}, {}
    for who in ("lvmdo", "casadi_reference", "baseline"):
        rs = [r for r in rows if who in r]
        if who not in first:  # the reference skipped at this size (--skip-reference-above)
            continue
        raw[who] = {str(r["segments"]): r[who]["wall_s"] / first[who]["wall_s"] for r in rs}
        if who != "baseline":
            b0 = first[who]["wall_s"] / first["baseline"]["wall_s"]
            per_baseline[who] = {str(r["segments"]): r[who]["wall_s"] / r["baseline"]["wall_s"] / b0 for r in rs}
    n0 = first["segments"]
    return {f"growth_wall_vs_{n0}_segments": raw, f"growth_wall_per_baseline_vs_{n0}_segments": per_baseline}


def medians(rows):
    """One row per mesh size: median wall time and peak RSS of each program over the repeats
    (iterations, status and final mass of the last repeat: the solves are deterministic)."""
    out = []
    for n in dict.fromkeys(r["segments"] for r in rows):
        rs = [r for r in rows if r["segments"] == n]
        med = {"segments": n, "repeats": len(rs)}
        for who in ("lvmdo", "casadi_reference", "baseline"):
            got = [r[who] for r in rs if who in r]
            if got:
                med[who] = {**got[-1], **{k: statistics.median(g[k] for g in got) for k in ("wall_s", "peak_rss_mb")},
                            "wall_s_all": [g["wall_s"] for g in got]}
        med["final_mass_difference_kg"] = rs[-1]["final_mass_difference_kg"]
        out.append(med)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 20, 40, 80])
    ap.add_argument("--warm", action="store_true", help="warm coloring cache (one unmeasured run per mesh)")
    ap.add_argument("--skip-reference-above", type=int, default=None,
                    help="do not run the reference on meshes finer than this")
    ap.add_argument("--reference-max-iter", type=int, default=500)
    ap.add_argument("--repeats", type=int, default=1, help="rounds over the sizes (alternating order); medians")
    args = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for k, n in [(k, n) for k in range(args.repeats) for n in (args.sizes if k % 2 == 0 else args.sizes[::-1])]:
            row = {"segments": n, "round": k, "load_average_1min": load_average()[0]}
            row["lvmdo"] = lvmdo_mesh(n, tmp, args.warm and k == 0)
            if args.skip_reference_above is None or n <= args.skip_reference_above:
                ref = casadi_once(n, max_iter=args.reference_max_iter)
                row["casadi_reference"] = {k: ref.get(k) for k in KEYS + ("nlp_variables", "build_s", "solve_s")}
            row["baseline"] = baseline_once()
            row["final_mass_difference_kg"] = (row["lvmdo"]["final_mass"] - row["casadi_reference"]["final_mass"]
                                               if "casadi_reference" in row else None)
            rows.append(row)
            print(json.dumps(row), flush=True)
    med = medians(rows)
    summary = {"coloring_cache": "warm" if args.warm else "cold", "repeats": args.repeats, "medians": med,
               **growth(med), "rows": rows,
               "goal": "lvmdo t(40)/t(10) <= 2.5, optimal at 80, final masses within 1 kg"}
    path = write_results("mesh_warm" if args.warm else "mesh", summary)
    print(json.dumps({k: summary[k] for k in summary if k not in ("rows", "medians")}, indent=2))
    print(f"written: {path}")


if __name__ == "__main__":
    main()
