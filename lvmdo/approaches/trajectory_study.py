"""Trajectory study (thesis Ch. 4): build → guess → solve → extract → re-simulate → summary."""
from __future__ import annotations

import os
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from lvmdo.drivers import coloring_cache
from lvmdo.drivers.recorder import history_recorder
from lvmdo.drivers.study_driver import make_study_driver
from lvmdo.orbits.elements import rv_to_elements
from lvmdo.post.losses import phase_losses
from lvmdo.post.resimulate import resimulate
from lvmdo.post.solution import extract_solution
from lvmdo.post.stage_impacts import budget_summary, stage_impacts
from lvmdo.result import Result
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.guess import apply_guess
from lvmdo.trajectory.heat_load import heat_load_summary
from lvmdo.trajectory.strategy import run_strategy
from lvmdo.trajectory.warm import initializer


@contextmanager
def openmdao_workdir(path: Path):
    """Everything OpenMDAO/Dymos writes (coloring, reports, recorder) goes under ``path``."""
    old = os.environ.get("OPENMDAO_WORKDIR")
    os.environ["OPENMDAO_WORKDIR"] = str(Path(path).resolve())
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("OPENMDAO_WORKDIR", None)
        else:
            os.environ["OPENMDAO_WORKDIR"] = old


def _status(driver, failed_flag) -> tuple[str, dict]:
    res = getattr(driver, "result", None)
    status = getattr(res, "status", None)
    if status in ("optimal", "acceptable", "not_converged", "failed"):
        pass
    elif status == "interrupted":
        status = "not_converged"
    else:  # drivers other than IpoptDriver: success flag only
        status = "optimal" if getattr(res, "success", not failed_flag) else "not_converged"
    info = {
        "iterations": int(getattr(res, "iter_count", 0) or 0),
        "message": str(getattr(res, "ipopt_message", getattr(res, "exit_status", ""))),
        "max_violation": float(getattr(res, "max_constraint_violation", float("nan"))),
    }
    return status, info


def _nlp_size(driver) -> tuple[int, int]:
    info = getattr(driver, "nlp_info", None)
    if info:
        return int(info["n"]), int(info["m"])
    n = sum(int(np.size(v["size"])) if "size" in v else 0 for v in driver._designvars.values())
    m = sum(int(v["size"]) for v in driver._cons.values())
    return n, m


def solve(study, run_dir, progress=None, initial=None, guess=True, lean=False, on_solution=None) -> Result:
    """``initial(tp)``, if given, runs after the guess (``guess=False``: instead of it; a DOE's
    warm start, lvmdo.trajectory.warm); ``on_solution``: see :func:`summarize`. ``lean`` (a DOE case
    without a report of its own): no per-iteration ``cases.db`` and no post-processing that
    integrates the flight again (re-simulation, stage impact points); the numbers of the case
    table are the same."""
    run = solve_nlp(study, run_dir, lambda driver: build_trajectory_problem(study, driver=driver),
                    run_strategy, progress, guess=guess, initial=initial, record=not lean)
    return summarize(study, run, on_solution=on_solution, lean=lean)


def solve_nlp(study, run_dir, build, strategy, progress=None, guess=True, initial=None, record=True) -> dict:
    """Driver → ``build(driver)`` (a TrajectoryProblem) → cached coloring → guess (then ``initial(tp)``,
    a warm start) → ``strategy(study, tp)`` inside the run directory; returns what :func:`summarize` needs.
    ``record``: the optimization history into ``run_dir/cases.db``."""
    timing = {}
    with openmdao_workdir(run_dir):
        t0 = time.perf_counter()
        driver = make_study_driver(study.driver, progress)
        if record:
            driver.add_recorder(history_recorder(Path(run_dir) / "cases.db"))
        tp = build(driver)
        prob = tp.prob
        key, coloring_hit = coloring_cache.use_cached(prob)
        timing["setup"] = time.perf_counter() - t0
        t1 = time.perf_counter()
        if guess:
            apply_guess(study, tp)
        if initial is not None:
            initial(tp)
        timing["guess"] = time.perf_counter() - t1
        t2 = time.perf_counter()
        out = strategy(study, tp)
        timing["solve"] = time.perf_counter() - t2
        failed = out if isinstance(out, bool) else not out.success
        status, info = _status(driver, failed)
        if not coloring_hit and "refinement" not in tp.settings:  # refine stores each grid's own
            coloring_cache.store(prob, key, Path(run_dir))
        prob.cleanup()
    return {"tp": tp, "driver": driver, "status": status, "info": info, "timing": timing,
            "coloring_hit": coloring_hit}


def solve_nlp_warm(study, run_dir, build, strategy, progress=None, warm=None, warm_label: str = "warm",
                   record: bool = True) -> dict:
    """:func:`solve_nlp` started from ``warm`` — a :func:`lvmdo.trajectory.warm.snapshot` of a solved
    trajectory with the same phases, stretched onto this problem's phase times with its own masses,
    payload start and launch state — instead of the guess; a warm start that does not converge is
    solved again from the guess (and with ``warm`` None only that). ``run["started_from"]`` is
    ``warm_label`` or ``"guess"``."""
    run = None
    if warm is not None:
        run = solve_nlp(study, run_dir, build, strategy, progress, guess=False, initial=initializer(warm),
                        record=record)
        run["started_from"] = warm_label
    if run is None or run["status"] not in ("optimal", "acceptable"):
        run = solve_nlp(study, run_dir, build, strategy, progress, record=record)
        run["started_from"] = "guess"
    return run


def summarize(study, run: dict, on_solution=None, lean: bool = False) -> Result:
    """Post-process a solved trajectory: solution, re-simulation, orbit, budget, impacts, summary.

    ``on_solution(solution, summary)``, if given, is called as soon as the solution and the
    separated stages' impact points exist, before the re-simulation (``summary`` has
    ``target`` and ``impact_points`` so far): the pipeline starts the report's plots there
    (:class:`lvmdo.reports.trajectory_report.EarlyPlots`), so that they are drawn while the
    re-simulation runs. ``lean``: without the re-simulation and the stage impact points (the two
    that fly the trajectory again; ``resimulation_error`` is then None and ``impact_points`` absent)."""
    tp, driver, status, info, timing = run["tp"], run["driver"], run["status"], run["info"], run["timing"]
    coloring_hit = run["coloring_hit"]
    solution = extract_solution(tp)
    solution.payload_mass = tp.payload_mass()  # the design variable with objective max_payload
    impacts = stage_impacts(study, tp, solution) if any(ph.jettison for ph in study.phases) and not lean else None
    if on_solution is not None:
        on_solution(solution, {"target": _target_summary(study.target), "impact_points": impacts})
    t3 = time.perf_counter()
    resim = None if lean else resimulate(study, tp, solution)
    timing["resimulation"] = time.perf_counter() - t3
    last = solution.phases[-1]
    el = rv_to_elements(last["r"][-1], last["v"][-1])
    n, m = _nlp_size(driver)
    final_mass = float(last["m"][-1])
    summary = {
        "status": status,
        "objective": tp.payload_mass() if study.objective.kind == "max_payload" else final_mass,
        "objective_kind": study.objective.kind,
        "final_mass": final_mass,
        "payload_mass": tp.payload_mass(),
        "remaining_propellant": final_mass - tp.payload_mass() - tp.plan.final_dry_mass,
        "glom": tp.lift_off_mass(),
        "final_time": float(last["time"][-1]),
        "phases": [{"name": p.name, "t0": float(p["time"][0]), "tf": float(p["time"][-1]),
                    "m0": float(p["m"][0]), "mf": float(p["m"][-1])} for p in solution.phases],
        "orbit": {"a": float(el.a), "e": float(el.e), "i": float(np.degrees(el.inc)),
                  "raan": float(np.degrees(el.raan)), "argp": float(np.degrees(el.argp)),
                  "ta": float(np.degrees(el.ta))},
        "target": _target_summary(study.target),
        "nlp": {"driver": study.driver.name, "iterations": info["iterations"], "n_vars": n, "n_cons": m,
                "max_violation": info["max_violation"], "message": info["message"],
                "wall_time": timing["solve"], "timing": timing, "coloring_cached": coloring_hit},
        "resimulation_error": None if resim is None else {k: v for k, v in resim.items()
                                                          if k not in ("histories", "final_state")},
        "guess": study.guess.kind,
    }
    if "strategy_steps" in tp.settings:  # [solve] strategy with several NLP solves
        summary["nlp"]["strategy"] = study.solve.strategy
        summary["nlp"]["strategy_steps"] = tp.settings["strategy_steps"]
    if "refinement" in tp.settings:  # [solve] refine_iterations > 0 (lvmdo.trajectory.refine)
        summary["refinement"] = tp.settings["refinement"]
    budget = budget_summary(tp)
    if budget is not None:
        summary["budget"] = budget
    if impacts is not None:
        summary["impact_points"] = impacts
    summary["path_extremes"] = _path_extremes(solution)
    summary["losses"] = phase_losses(study, tp, solution)  # drag and gravity losses per phase (m/s)
    summary["heat_load"] = heat_load_summary(study, tp, solution)  # Eq 4.40, J/m^2
    if study.reference:
        summary["reference"] = reference_summary(study)
    return Result("trajectory", status, summary,
                  {"solution": solution, "resimulation": resim, "problem": tp})


def reference_summary(study) -> dict:
    """``[reference]``: the published values the report prints beside lvmdo's (summary key -> value,
    source, unit)."""
    return {k: {"value": r.value, "source": r.source, "unit": r.unit} for k, r in study.reference.items()}


def _path_extremes(solution) -> dict:
    """Largest dynamic pressure, axial acceleration and heat flux over the whole flight (SI)."""
    out = {}
    for key in ("q", "axial_accel", "heat_flux"):
        try:
            out[f"max_{key}"] = float(max(np.max(p[key]) for p in solution.phases))
        except KeyError:
            pass
    return out


def _target_summary(target) -> dict:
    out = {}
    for name in ("a", "e", "perigee_altitude", "apogee_altitude",  # tolerances: Eqs 4.101-4.102
                 "a_tolerance", "e_max", "altitude_tolerance"):
        v = getattr(target, name)
        if v is not None:
            out[name] = v
    for name in ("inc", "raan", "argp"):
        v = getattr(target, name)
        if v is not None:
            out["i" if name == "inc" else name] = float(np.degrees(v))
    return out
