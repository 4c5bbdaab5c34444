"""Design study (thesis Ch. 5): minimum GLOM for a desired payload, coupled or decoupled.

Coupled (Sec 5.2): one NLP — the trajectory's controls and states together with each designed
stage's thrust (constant or piecewise linear), burn time and propellant mass — built by
:func:`lvmdo.trajectory.builder.build_trajectory_problem` with the
:class:`lvmdo.design.coupling.DesignCoupling` extension. Initialization (Fig 5.12): the reference
vehicle is the optimal staging of the designed stages (Ch. 3); with ``[solve] strategy =
"constant_first"`` (Sec 5.2.2.2) a first NLP with constant thrust, fixed 90 s burns and no path
constraints gives the ΔV each stage achieves, the staging is solved again for that ΔV, and the
full problem starts from that vehicle with constant thrust.

Decoupled (Sec 5.1): :mod:`lvmdo.approaches.decoupled_design`.
"""
from __future__ import annotations

import time
from pathlib import Path

from lvmdo.approaches.decoupled_design import solve_decoupled
from lvmdo.approaches.design_result import design_result, design_values
from lvmdo.approaches.trajectory_study import solve_nlp_warm
from lvmdo.design.coupling import DesignCoupling, design_plan
from lvmdo.result import Result
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.strategy import relaxed_study
from lvmdo.trajectory.warm import snapshot
from lvmdo.vehicle.design import (
    DEFAULT_BURN_TIME,
    achieved_delta_v,
    designed_stages,
    reference_design,
    resolve_design_study,
    trajectory_study,
)
from lvmdo.vehicle.limits import default_thrust_bounds
from lvmdo.vehicle.sequence import flight_plan


def solve(study, run_dir, progress=None) -> Result:
    study, equivalent = resolve_design_study(study)
    if study.design.approach == "decoupled":
        return solve_decoupled(study, run_dir, progress, equivalent)
    return solve_coupled(study, run_dir, progress)


def constant_step_study(study):
    """Step 1 of ``constant_first``: every designed stage at constant thrust with the default
    90 s burn (Sec 5.2.2.2: 'thrust levels were optimized without any trajectory constraints and
    assuming constant thrust and fixed burn time, which is equal to 90 sec'), no path constraints.
    A stage without ``thrust_bounds`` flies its constant thrust within the default knot bounds
    [T_max/(2 TR), T_max] of the full problem (:func:`lvmdo.vehicle.limits.default_thrust_bounds`);
    the step's entry in ``design.strategy_steps`` records the bounds used."""
    stages = []
    for ds in study.design.stages:
        upd = {"thrust_model": "constant", "segments": 1, "burn_time": DEFAULT_BURN_TIME, "burn_time_bounds": None,
               "motor": None}  # a motor stage flies its first step at a constant thrust, sized by its ε
        if ds.thrust_bounds is None:
            upd["thrust_bounds"] = list(default_thrust_bounds(ds.thrust_max, ds.thrust_ratio_max))
        stages.append(ds.model_copy(update=upd))
    # no motors: the tables' drag and the ratios' structure (the step only initializes the design)
    design = study.design.model_copy(update={"stages": stages, "equal_burn_times": [], "aero": "table",
                                             "mass": "ratio", "geometry": None})
    relaxed = relaxed_study(study)
    return relaxed.model_copy(update={"design": design, "study": study.study.model_copy(
        update={"name": study.study.name + "_constant"})})


def solve_coupled(study, run_dir, progress=None, strategy=None) -> Result:
    """``strategy(tstudy, tp, values)`` (default: ``run_driver``) solves the final NLP, built from
    the design ``values`` (``lvmdo sens`` computes its sensitivities there, before the cleanup)."""
    t_start = time.perf_counter()
    stages = designed_stages(study)
    steps = []
    dv_ref = study.design.reference_delta_v
    if study.solve.strategy == "constant_first":
        s1 = constant_step_study(study)
        s1_stages = designed_stages(s1)
        step_dir = Path(run_dir) / "step1_constant"
        step_dir.mkdir(parents=True, exist_ok=True)
        run1, v1 = solve_design_nlp(s1, s1_stages, reference_design(s1, s1_stages), step_dir, progress)
        dv_ref = achieved_delta_v(s1, s1_stages, v1)
        steps.append({"name": "constant_thrust", "status": run1["status"], "iterations": run1["info"]["iterations"],
                      "wall_time": run1["timing"]["solve"], "glom": _glom_of(run1), "delta_v": dv_ref,
                      "thrust_bounds": {d.name: list(d.thrust_bounds) for d in s1_stages}})
    values = reference_design(study, stages, delta_v=dv_ref)
    warm = None
    if steps:  # the design starts from step 1's trajectory (with the re-staged vehicle's own masses)
        warm = snapshot(run1["tp"])
    run, final = solve_design_nlp(study, stages, values, run_dir, progress, strategy=strategy, warm=warm)
    if steps:
        steps.append({"name": "design", "status": run["status"], "iterations": run["info"]["iterations"],
                      "wall_time": run["timing"]["solve"], "glom": _glom_of(run), "started_from": run["started_from"]})
    return design_result(study, stages, run, final, steps, time.perf_counter() - t_start)


def _glom_of(run) -> float:
    return float(run["tp"].prob.get_val("design.glom.glom", units="kg")[0])


def solve_design_nlp(study, stages, values, run_dir, progress=None, strategy=None, warm=None):
    """Build the coupled problem from ``values`` (the guess flies that vehicle, or it starts from
    ``warm``, a solved trajectory with the same phases:
    :func:`lvmdo.approaches.trajectory_study.solve_nlp_warm`), solve it; returns the run (see
    :func:`lvmdo.approaches.trajectory_study.solve_nlp`, with ``started_from``) and the optimal
    design values, with the problem's flight plan replaced by the optimal vehicle's (for the
    re-simulation, impacts and reports)."""
    tstudy = trajectory_study(study, stages, values)

    def build(drv):
        return build_trajectory_problem(tstudy, drv, extension=DesignCoupling(study, stages, values))

    def solve(s, tp):
        return tp.prob.run_driver() if strategy is None else strategy(s, tp, values)

    run = solve_nlp_warm(tstudy, run_dir, build, solve, progress, warm=warm, warm_label="step 1")
    final = design_values(run["tp"].prob, stages, study)
    fstudy = trajectory_study(study, stages, final)
    run["tp"].plan = design_plan(flight_plan(fstudy.vehicle, fstudy.phases), stages, final)
    run["study"] = fstudy
    return run, final
