"""Solution strategies named in the study file (``[solve] strategy``) and mesh refinement.

* ``direct``: one NLP solve from the automatic guess (Delta III, Vega LETO, Taurus).
* ``relax_then_constrain``: first the same mission without the per-phase path constraints
  (``[[phases]] constraints``: α, qα, q, axial acceleration; the fairing heat-flux limit and
  all orbit / budget constraints stay), from the automatic guess; then the full problem from
  that solution (every design variable copied: same phases, same grids). The status reported
  is the second solve's; both steps' iterations are kept in ``tp.settings["strategy_steps"]``.
* the thesis's two-step strategy for two-burn missions (Sec 4.3.5, solve to the transfer
  orbit first) is not implemented yet.

``[solve] refine_iterations`` > 0 runs Dymos grid refinement (``dymos.run_problem`` with the
hp method, ``refine_tolerance``) after the solve; the error estimate of every phase is kept
for the report.
"""
from __future__ import annotations

import os
import time
from pathlib import Path

STRATEGIES = ("direct", "relax_then_constrain")


def relaxed_study(study):
    """The study without the per-phase path constraints (a validated copy)."""
    from lvmdo.study.schema import PathConstraintSpec

    phases = [ph.model_copy(update={"constraints": PathConstraintSpec()}) for ph in study.phases]
    return study.model_copy(update={"phases": phases})


def copy_design_values(src_prob, dst_prob) -> int:
    """Copy the full value of every design variable's source from ``src_prob`` into
    ``dst_prob`` (both set up, same variable names and shapes); returns how many were copied."""
    n = 0
    for name, meta in src_prob.driver._designvars.items():
        src = meta.get("source", name)
        dst_prob.set_val(src, src_prob.get_val(src))
        n += 1
    return n


def _step_info(driver, wall: float) -> dict:
    res = getattr(driver, "result", None)
    return {"status": getattr(res, "status", None), "iterations": int(getattr(res, "iter_count", 0) or 0),
            "wall_time": wall}


def _relax_then_constrain(study, tp):
    from lvmdo.approaches.trajectory_study import make_study_driver
    from lvmdo.drivers import coloring_cache
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    relaxed = relaxed_study(study)
    t0 = time.perf_counter()
    drv = make_study_driver(relaxed.driver)
    first = build_trajectory_problem(relaxed, driver=drv)
    key, hit = coloring_cache.use_cached(first.prob)
    apply_guess(relaxed, first)
    first.prob.run_driver()
    if not hit:  # before the second solve writes its own coloring file in the same run directory
        coloring_cache.store(first.prob, key, Path(os.environ.get("OPENMDAO_WORKDIR", ".")))
    steps = [dict(_step_info(drv, time.perf_counter() - t0), name="relaxed")]
    copy_design_values(first.prob, tp.prob)
    first.prob.cleanup()
    t1 = time.perf_counter()
    out = tp.prob.run_driver()
    steps.append(dict(_step_info(tp.prob.driver, time.perf_counter() - t1), name="constrained"))
    tp.settings["strategy_steps"] = steps
    return out


def run_strategy(study, tp):
    """Run the driver as the study's strategy says; returns what ``prob.run_driver`` returns."""
    prob = tp.prob
    if study.solve.refine_iterations > 0:
        import dymos as dm

        for name in tp.phase_names:
            tp.phase(name).set_refine_options(refine=True, tol=study.solve.refine_tolerance)
        return dm.run_problem(prob, run_driver=True, simulate=False, restart=None,
                              refine_method="hp", refine_iteration_limit=study.solve.refine_iterations)
    if study.solve.strategy == "relax_then_constrain":
        return _relax_then_constrain(study, tp)
    return prob.run_driver()
