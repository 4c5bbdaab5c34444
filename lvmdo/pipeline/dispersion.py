"""Dispersion study (``[study] kind = "dispersion"``, issue 24): a Monte Carlo of a trajectory
study's optimum.

1. **The nominal** is solved first (rank 0; its numbers go into the summary's ``nominal``), with
   the KKT sensitivities of the dispersed quantities lvmdo sens knows (``linear_check``).
2. **Every sample** (:mod:`lvmdo.study.dispersion_design`) is a case of the DOE machinery
   (:func:`lvmdo.pipeline.doe.run_doe`: records, ``--resume``, failures as data, MPI ranks sharing
   the samples), solved by :func:`sample_solver`: (a) the re-optimization of the dispersed study
   started from the nominal optimum (the same start for every sample, so that a sample's result
   does not depend on which samples a rank solved before it: the same table serially and on any
   number of ranks); (b) the nominal open-loop controls flown through the dispersed model
   (:mod:`lvmdo.post.open_loop`).
3. **The statistics** (:mod:`lvmdo.post.dispersion_stats`): the objective's distribution, the flight
   performance reserve at ``probability``, its convergence with N, the regression sensitivity, the
   linear check against the KKT variance Σ (∂J/∂θ_i σ_i)², the open-loop orbit errors and load
   extremes, the impact ellipses, the worst samples with their ``--set`` lines.
"""
from __future__ import annotations

import math
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from lvmdo.approaches import design_study as design_study_approach
from lvmdo.approaches import sensitivity_study, trajectory_study
from lvmdo.approaches.trajectory_study import solve_nlp, summarize
from lvmdo.doe.runner import mpi_comm
from lvmdo.doe.table import write_table
from lvmdo.pipeline.doe import DoeOutcome, SweepOptions, run_doe, tables_relative
from lvmdo.post.dispersion_stats import (
    convergence,
    impact_ellipse,
    moments,
    regression_sensitivity,
    reserve,
)
from lvmdo.post.open_loop import open_loop
from lvmdo.result import SUCCESS, Result
from lvmdo.study.dispersion_design import dispersion_of, rebuild_cases
from lvmdo.study.doe_design import usable
from lvmdo.study.sensitivity_spec import SensitivitySpec
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.strategy import run_strategy
from lvmdo.trajectory.warm import initializer, snapshot

#: dispersed quantities whose KKT sensitivity lvmdo sens computes (the linear check)
SENS_KINDS = ("structural_mass", "cd_scale")  # (sens's isp keeps the thrust: not the dispersion's isp)


def linear_names(design, spec) -> list[str]:
    """The dispersed quantities whose KKT sensitivity the nominal solve computes (``linear_check``)."""
    return [n for n in design.names if n.partition(":")[0] in SENS_KINDS] if spec.linear_check else []


def solve_nominal(design, spec, work: Path) -> dict:
    """The nominal optimum: its summary, snapshot (the samples' start), solution (the open-loop
    controls) and the KKT sensitivities of the dispersed quantities lvmdo sens knows."""
    nominal = design.nominal
    names = linear_names(design, spec)
    work.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if names:
        st = nominal.model_copy(update={"sensitivity": SensitivitySpec(parameters=names)})
        result = sensitivity_study.solve(st, work)
    else:
        result = trajectory_study.solve(nominal, work)
    tp, solution = result.data["problem"], result.data["solution"]
    summary = {k: v for k, v in result.summary.items() if k not in ("phases",)}
    return {"status": result.status, "objective": float(result.summary["objective"]),
            "objective_kind": result.summary["objective_kind"], "payload": float(result.summary["payload_mass"]),
            "orbit": {"a": result.summary["orbit"]["a"], "e": result.summary["orbit"]["e"],
                      "inc": result.summary["orbit"]["i"]},
            "snapshot": snapshot(tp), "solution": solution, "summary": summary,
            "sensitivity": (result.summary.get("sensitivity") or {}).get("parameters", []),
            "wall_time": time.perf_counter() - t0}


def sample_solver(nominal: dict, open_loop_on: bool):
    """The DOE solve hook of a sample (module docstring, item 2)."""

    def solve(case, study, run_dir):
        # from the nominal optimum the full problem is solved directly: a multi-step strategy
        # (transfer_first, relax_then_constrain) only builds a start that the nominal already is
        direct = study if usable(study) else study.model_copy(update={"solve": study.solve.model_copy(
            update={"strategy": "direct", "refine_iterations": 0})})
        build = lambda driver: build_trajectory_problem(direct, driver=driver)  # noqa: E731
        run = solve_nlp(direct, run_dir, build, run_strategy, guess=False, initial=initializer(nominal["snapshot"]),
                        record=False)
        run["started_from"] = "nominal"
        if run["status"] not in SUCCESS:  # the study's own strategy from its own guess
            build = lambda driver: build_trajectory_problem(study, driver=driver)  # noqa: E731
            run = solve_nlp(study, run_dir, build, run_strategy, record=False)
            run["started_from"] = "guess"
        result = summarize(study, run, lean=True)
        result.summary["started_from"] = run.get("started_from")
        if open_loop_on:
            try:
                result.summary["open_loop"] = open_loop(study, run["tp"], nominal["solution"], nominal["payload"],
                                                        nominal["orbit"])
            except (RuntimeError, ValueError) as exc:  # recorded with the sample, the sweep goes on
                result.summary["open_loop"] = {"success": False, "message": f"{type(exc).__name__}: {exc}"}
        return result

    return solve


def _linear_check(design, nominal: dict, mc_std: float | None, deviations=None) -> dict | None:
    """σ_J² = Σ (∂J/∂θ_i θ_i σ_i)² of the quantities with a KKT sensitivity, against the Monte
    Carlo variance (meaningful when those are the only dispersed quantities); and aᵀ C a with the
    sample covariance C of the drawn deviations (a_i = ∂J/∂θ_i θ_i): the linear prediction for the
    samples actually drawn, whose ratio to the Monte Carlo variance leaves out the sampling error
    of the σ_i and measures the response's nonlinearity alone."""
    items = []
    for d in nominal["sensitivity"]:
        if d["name"] in design.sigmas:
            contrib = d["derivative"] * d["value"] * design.sigmas[d["name"]]
            items.append({"name": d["name"], "derivative": d["derivative"], "value": d["value"],
                          "sigma_rel": design.sigmas[d["name"]], "sigma_j": contrib})
    if not items:
        return None
    var = sum(i["sigma_j"] ** 2 for i in items)
    covered = {i["name"] for i in items}
    out = {"items": items, "std": math.sqrt(var), "complete": covered == set(design.names)}
    if mc_std:
        out["mc_std"] = mc_std
        out["variance_ratio"] = var / mc_std ** 2
        if deviations is not None and len(deviations) > 2:
            cols = [design.names.index(i["name"]) for i in items]
            a = np.array([i["derivative"] * i["value"] for i in items])
            cov = np.atleast_2d(np.cov(np.asarray(deviations)[:, cols].T))
            out["variance_ratio_realized"] = float(a @ cov @ a) / mc_std ** 2
    return out


def _open_loop_stats(records: list[dict]) -> dict:
    flown = [r["summary"]["open_loop"] for r in records if (r.get("summary") or {}).get("open_loop", {}).get("success")]
    if not flown:
        return {}
    out = {"n": len(flown), "errors": {}, "loads": {}, "final_mass_error": moments([f["final_mass_error"] for f in flown])}
    for key in flown[0]["errors"]:
        out["errors"][key] = moments([f["errors"][key] for f in flown])
    for key in ("max_q", "max_q_alpha", "max_axial_accel"):
        vals = [f[key] for f in flown]
        out["loads"][key] = {**moments(vals), "p99_7": float(np.quantile(vals, 0.997))}
    stages = {}
    for f in flown:
        for ip in f.get("impact_points") or []:
            if ip.get("impact"):
                stages.setdefault(ip["stage"], []).append((ip["lat"], ip["lon"]))
    out["impact_ellipses"] = []
    for stage, pts in stages.items():
        ell = impact_ellipse([p[0] for p in pts], [p[1] for p in pts], k=3.0)
        if ell is not None:
            out["impact_ellipses"].append({"stage": stage, **ell, "points": [list(p) for p in pts]})
    return out


def _conclude_with(nominal: dict):
    def conclude(study, design, records: dict, complete: bool, path: Path, wall: float, n_run: int, ranks: int,
                 report_errors=()) -> DoeOutcome:
        spec = study.dispersion
        files = write_table(design, records, path)
        ok = sorted((r for r in records.values() if r["status"] in SUCCESS), key=lambda r: r["case"])
        n_failed = sum(1 for r in records.values() if r["status"] not in SUCCESS)
        status = "optimal" if complete and n_failed == 0 and nominal["status"] in SUCCESS else "not_converged"
        j = np.array([r["summary"]["objective"] for r in ok])
        idx = [r["case"] for r in ok]
        summary = {"status": status, "study": design.name, "kind": "dispersion", "base": str(design.base_path),
                   "n_cases": len(design.cases), "n_recorded": len(records), "n_failed": n_failed, "n_run_now": n_run,
                   "ranks": ranks, "wall_time": wall, "case_table": str(files[0]), "run_dir": str(path),
                   "fingerprint": design.fingerprint, "quantities": design.names, "sigmas": design.sigmas,
                   "sampling": spec.sampling, "seed": spec.seed,
                   "nominal": {**{k: nominal[k] for k in ("status", "objective", "objective_kind", "payload", "orbit",
                                                           "wall_time")},
                               "impact_points": [{k: v for k, v in ip.items() if k != "track"}
                                                 for ip in nominal["summary"].get("impact_points") or []]},
                   "warm_started": sum(1 for r in ok if (r["summary"].get("started_from") == "nominal"))}
        if len(j) >= 2:
            summary["objective"] = moments(j)
            summary["reserve"] = reserve(j, nominal["objective"], spec.probability)
            summary["convergence"] = convergence(j, nominal["objective"], spec.probability)
            dev = design.deviations[idx]
            summary["sensitivity"] = regression_sensitivity(dev, j, design.names)
            summary["linear_check"] = _linear_check(design, nominal, summary["objective"]["std"], dev)
            order = np.argsort(j)[:spec.worst]
            by_case = {c.index: c for c in design.cases}
            summary["worst"] = [{"sample": idx[k], "objective": float(j[k]),
                                 "set": by_case[idx[k]].overrides} for k in order]
        if spec.open_loop:
            summary["open_loop"] = _open_loop_stats(ok)
        summary["samples"] = [{"sample": r["case"], "status": r["status"], "objective": (r.get("summary") or {})
                               .get("objective")} for r in sorted(records.values(), key=lambda r: r["case"])]
        if report_errors:
            summary["report_errors"] = list(report_errors)
        return DoeOutcome(Result("dispersion", status, summary, {"design": design, "records": records,
                                                                   "nominal": nominal}), path)

    return conclude


def run_dispersion(study, reports_root=None, run_dir=None, resume=False, progress: bool = False,
                   on_case=None) -> DoeOutcome:
    """Run (or resume) the dispersion study (module docstring). The nominal is solved again on a
    resume (its start is its own guess: the same optimum). ``on_case(record)``: after each sample
    of this process (benchmarks/dispersion.py: the RSS over the samples)."""
    design = dispersion_of(study)
    spec = study.dispersion
    comm = mpi_comm()
    rank = comm.rank if comm is not None else 0
    nominal, vehicle, error = None, None, None
    if rank == 0:
        tmp = Path(tempfile.mkdtemp(prefix="lvmdo_nominal_"))
        try:
            if design.design_base is not None:  # the design first: its optimal vehicle is the one dispersed
                vehicle = solve_design(design.design_base, tmp / "design")
                rebuild_cases(design, vehicle["values"])
            nominal = solve_nominal(design, spec, tmp / "nominal")
        except Exception as exc:  # noqa: BLE001 - every rank must hear of it before anything waits
            error = exc
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    if comm is not None:
        nominal, vehicle, error = comm.bcast((nominal, vehicle, error), root=0)
        if rank != 0 and vehicle is not None:
            rebuild_cases(design, vehicle["values"])
    if error is not None:
        raise error
    outcome = run_doe(study, reports_root=reports_root, run_dir=run_dir, resume=resume, progress=progress,
                      design=design, options=SweepOptions(spec.case_reports), conclude=_conclude_with(nominal),
                      solve_hook=sample_solver(nominal, spec.open_loop), on_case=on_case)
    if vehicle is not None and rank == 0:
        outcome.result.summary["design"] = _design_margin(design, vehicle, outcome.result.summary)
    return outcome


def solve_design(design_study, work: Path) -> dict:
    """A design base solved (its GLOM, status, the optimal vehicle's values)."""
    work.mkdir(parents=True, exist_ok=True)
    result = design_study_approach.solve(design_study, work)
    return {"status": result.status, "glom": float(result.summary["glom"]), "values": result.data["values"],
            "payload": float(design_study.design.payload_mass)}


def _design_margin(design, vehicle: dict, summary: dict) -> dict:
    """What the reserve costs a design base: the design solved again for its payload plus the
    reserve (the vehicle that keeps the reserve for the dispersions), its GLOM against the nominal."""
    out = {"status": vehicle["status"], "glom": vehicle["glom"], "payload": vehicle["payload"],
           "vehicle_payload": summary["nominal"]["objective"]}
    r = (summary.get("reserve") or {}).get("value")
    if r is None or not math.isfinite(r):
        return out
    base = design.design_base
    with_reserve = base.model_copy(update={"design": base.design.model_copy(
        update={"payload_mass": base.design.payload_mass + max(r, 0.0)})})
    tmp = Path(tempfile.mkdtemp(prefix="lvmdo_margin_"))
    try:
        margin = solve_design(with_reserve, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    out.update(reserve=r, glom_with_reserve=margin["glom"], status_with_reserve=margin["status"],
               glom_added=margin["glom"] - vehicle["glom"])
    return out


def solve(study, run_dir, progress=None) -> Result:
    """Pipeline entry (``lvmdo run MC.toml``): the samples inside the pipeline's directory."""
    return tables_relative(run_dispersion(study, run_dir=run_dir).result)
