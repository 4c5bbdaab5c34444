"""Architecture study (``[study] kind = "architecture"``, issue 23): every architecture is one
coupled design (:mod:`lvmdo.study.architecture_design`), run as a case of the DOE machinery
(:func:`lvmdo.pipeline.doe.run_doe`: records, ``--resume``, failures as data, MPI ranks sharing the
architectures), then ranked.

The result's summary: ``status`` (optimal when every architecture that could be sized was solved),
``n_cases``, ``n_failed``, ``wall_time`` as a DOE's, and ``architectures``: one row per
architecture, best GLOM first (status, GLOM, payload ratio, dry mass, stage masses, thrusts, burn
times, the ΔV split, drag and gravity losses, the reference sizing's ideal GLOM (thesis Ch. 3,
Eq 3.39) and its case directory), then the ``infeasible`` ones with their reason. The second
figure of merit of the Pareto front is the dry mass (the vehicle's structure, all stages: a
proxy of its production cost, as in the mass-based cost relations of TRANSCOST).
"""
from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass
from pathlib import Path

from lvmdo.doe.runner import mpi_comm
from lvmdo.doe.table import write_table
from lvmdo.drivers.genetic import GeneticSearch
from lvmdo.errors import StudyError
from lvmdo.pipeline import run_log
from lvmdo.pipeline.compare import ideal_check
from lvmdo.pipeline.doe import (
    DoeOutcome,
    SweepOptions,
    _finish_dir,
    _manifest,
    log_name,
    open_run_dir,
    run_doe,
    tables_relative,
)
from lvmdo.result import SUCCESS, Result
from lvmdo.study.architecture_design import architectures_of


@dataclass(frozen=True)
class _Run:
    """The part of a compare RunRecord that :func:`lvmdo.pipeline.compare.ideal_check` reads."""

    design: dict


def architecture_row(name: str, record: dict | None, reference: dict, labels: list[str]) -> dict:
    """One architecture's row (SI) from its case record and its reference sizing."""
    row = {"architecture": name, "stages": labels, "n_stages": len(labels), "glom_ideal": reference["glom_ideal"],
           "isp": reference["isp"], "delta_v_budget": reference["delta_v"]}
    if record is None:
        return {**row, "status": "not_run"}
    s = record.get("summary") or {}
    d = s.get("design") or {}
    row.update(status=record["status"], message=record.get("message") or "", wall_time=record.get("wall_time"),
               run_dir=record.get("run_dir"), glom=s.get("glom", math.nan), iterations=record.get("iterations"))
    stages = d.get("stages") or []
    if stages:
        items = d.get("fixed_items") or {}
        payload = d.get("payload_mass", math.nan)
        dry = sum(st["m_s"] for st in stages) + sum(v for k, v in items.items() if k not in ("payload", "fairing"))
        row.update(payload_ratio=payload / row["glom"] if row["glom"] else math.nan, dry_mass=dry,
                   stage_mass=[st["m_stage"] for st in stages], m_p=[st["m_p"] for st in stages],
                   structural_ratio=[st["structural_ratio"] for st in stages],
                   thrust=[st["T_avg"] for st in stages], burn_time=[st["t_b"] for st in stages],
                   fixed_items=items)
        check = ideal_check(_Run(d))  # Tables 5.9-5.11: the achieved ΔV split against the ideal staging's
        if check is not None:
            row.update(delta_v_split=check["delta_v"], delta_v_ideal=check["delta_v_ideal"],
                       delta_v_deviation_pct=check["delta_v_deviation_pct"])
    losses = s.get("losses") or []
    if losses:
        row["drag_loss"] = sum(p["drag_loss"] for p in losses)
        row["gravity_loss"] = sum(p["gravity_loss"] for p in losses)
    return row


def _rank(rows: list[dict]) -> list[dict]:
    """Converged designs by GLOM, then the others."""
    ok = sorted((r for r in rows if r.get("status") in SUCCESS), key=lambda r: r["glom"])
    return ok + [r for r in rows if r.get("status") not in SUCCESS]


def pareto(rows: list[dict]) -> list[str]:
    """Names of the converged architectures no other beats in both GLOM and dry mass."""
    ok = [r for r in rows if r.get("status") in SUCCESS and "dry_mass" in r]
    return [r["architecture"] for r in ok
            if not any(o["glom"] <= r["glom"] and o["dry_mass"] <= r["dry_mass"]
                       and (o["glom"] < r["glom"] or o["dry_mass"] < r["dry_mass"]) for o in ok)]


def _conclude(study, design, records: dict, complete: bool, path: Path, wall: float, n_run: int, ranks: int,
              report_errors=()) -> DoeOutcome:
    files = write_table(design, records, path)
    by_name = {r["factors"]["architecture"]: r for r in records.values()}
    rows = [architecture_row(c.factors["architecture"], by_name.get(c.factors["architecture"]),
                             design.references[c.factors["architecture"]], design.stages[c.factors["architecture"]])
            for c in design.cases]
    rows = _rank(rows)
    infeasible = [{"architecture": n, "status": "infeasible", "message": why} for n, why in design.infeasible]
    n_failed = sum(1 for r in records.values() if r["status"] not in SUCCESS)
    status = "optimal" if complete and n_failed == 0 else "not_converged"
    summary = {"status": status, "study": design.name, "kind": "architecture", "n_cases": len(design.cases),
               "n_recorded": len(records), "n_failed": n_failed, "n_infeasible": len(infeasible), "n_run_now": n_run,
               "ranks": ranks, "wall_time": wall, "case_table": str(files[0]), "run_dir": str(path),
               "architectures": rows, "infeasible": infeasible, "pareto": pareto(rows),
               "best": rows[0]["architecture"] if rows and rows[0].get("status") in SUCCESS else None,
               "payload_mass": study.requirement.payload_mass, "fingerprint": design.fingerprint}
    if report_errors:
        summary["report_errors"] = list(report_errors)
    return DoeOutcome(Result("architecture", status, summary, {"design": design, "records": records}), path)


def run_architectures(study, reports_root=None, run_dir=None, resume=False, progress: bool = False,
                      solve_hook=None) -> DoeOutcome:
    """Run (or resume) every architecture of ``study`` as a DOE case, or its genetic search
    (module docstring). ``solve_hook``: as :func:`lvmdo.pipeline.doe.run_doe`'s (tests)."""
    if study.architecture.search == "genetic":
        return run_search(study, reports_root, run_dir, resume, progress, solve_hook)
    return run_doe(study, reports_root=reports_root, run_dir=run_dir, resume=resume, progress=progress,
                   design=architectures_of(study), options=SweepOptions(study.architecture.case_reports),
                   conclude=_conclude, solve_hook=solve_hook)


def _fitness(design, records: dict) -> dict:
    """Architecture name -> GLOM (kg) of a converged design, inf otherwise (failed, infeasible)."""
    out = {name: math.inf for name, _ in design.infeasible}
    for r in records.values():
        s = r.get("summary") or {}
        out[r["factors"]["architecture"]] = s["glom"] if r["status"] in SUCCESS and "glom" in s else math.inf
    return out


def run_search(study, reports_root=None, run_dir=None, resume=False, progress: bool = False,
               solve_hook=None) -> DoeOutcome:
    """The genetic search of ``[architecture] search = "genetic"`` (lvmdo.drivers.genetic): each
    generation's new architectures are built, validated and designed as one batch of cases of the
    DOE machinery in the search's run directory. The search is deterministic for its seed and the
    designs' GLOMs, so ``--resume`` replays it: the recorded architectures are read back, not
    designed again. Under MPI every rank replays the same search and the ranks share each batch."""
    spec, design = study.architecture, architectures_of(study)
    comm = mpi_comm()
    rank, size = (comm.rank, comm.size) if comm is not None else (0, 1)
    t0 = time.perf_counter()
    path, error = None, None
    if rank == 0:
        try:
            path = open_run_dir(design, reports_root, run_dir, resume,
                                {**_manifest(design), "search": "genetic", "space_size": design.space.size()})
        except StudyError as exc:
            error = exc
    if comm is not None:
        path, error = comm.bcast((path, error), root=0)
    if error is not None:
        raise error
    owns = run_dir is None
    g = spec.genetic
    space = design.space
    ga = GeneticSearch(space.cardinalities, lambda genome: space.decode(genome)[0], g.population, g.seed,
                       g.crossover, g.mutation, g.elite)
    history, outcome, n_run = [], None, 0
    with run_log(path / log_name(rank, size)) if owns else contextlib.nullcontext():
        population = ga.initial()
        seen = {c.factors["architecture"] for c in design.cases} | {n for n, _ in design.infeasible}
        for gen in range(g.generations):
            names, new = [], 0
            for genome in population:
                name, stages, factors = space.decode(genome)
                new += not design.known(name)
                design.add(name, stages, factors)
                names.append(name)
            outcome = run_doe(study, run_dir=path, progress=progress, design=design,
                              options=SweepOptions(spec.case_reports), conclude=_conclude, solve_hook=solve_hook)
            n_run += outcome.result.summary["n_run_now"]
            fitness = _fitness(design, outcome.result.data["records"])
            seen.update(names)  # on --resume the records hold later generations' designs too
            best = min(seen, key=lambda k: (fitness.get(k, math.inf), k))
            history.append({"generation": gen, "architectures": names, "new": new, "best": best,
                            "best_glom": fitness.get(best, math.inf)})
            if len(ga.genome_of) >= space.size() or gen == g.generations - 1:
                break
            population = ga.next(population, fitness)
    summary = outcome.result.summary
    summary.update(wall_time=time.perf_counter() - t0, n_run_now=n_run,
                   search={"method": "genetic", "space_size": space.size(), "designed": len(design.cases),
                           "infeasible": len(design.infeasible), **g.model_dump(), "history": history})
    if rank == 0 and owns and outcome.result.summary["n_recorded"] == len(design.cases):
        final = _finish_dir(path)
        summary["run_dir"] = str(final)
        summary["case_table"] = str(final / Path(summary["case_table"]).name)
        outcome = DoeOutcome(outcome.result, final)
    if comm is not None:
        outcome = comm.bcast(outcome, root=0)
    return outcome


def solve(study, run_dir, progress=None) -> Result:
    """Pipeline entry (``lvmdo run ARCH.toml``): the architectures inside the pipeline's directory."""
    return tables_relative(run_architectures(study, run_dir=run_dir).result)
