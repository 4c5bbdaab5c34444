"""Design study (thesis Ch. 5): minimum GLOM for a desired payload, coupled or decoupled.

Coupled (Sec 5.2): one NLP — the trajectory's controls and states together with each designed
stage's thrust (constant or piecewise linear), burn time and propellant mass — built by
:func:`lvmdo.trajectory.builder.build_trajectory_problem` with the
:class:`lvmdo.design.coupling.DesignCoupling` extension. Initialization (Fig 5.12): the reference
vehicle is the optimal staging of the designed stages (Ch. 3); with ``[solve] strategy =
"constant_first"`` (Sec 5.2.2.2) a first NLP with constant thrust, fixed 90 s burns and no path
constraints gives the ΔV each stage achieves, the staging is solved again for that ΔV, and the
full problem starts from that vehicle with constant thrust.

Decoupled (Sec 5.1): :mod:`lvmdo.design.decoupled`.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from lvmdo.result import Result


def solve(study, run_dir, progress=None) -> Result:
    from lvmdo.vehicle.design import resolve_design_study

    study, equivalent = resolve_design_study(study)
    if study.design.approach == "decoupled":
        from lvmdo.design.decoupled import solve_decoupled

        return solve_decoupled(study, run_dir, progress, equivalent)
    return solve_coupled(study, run_dir, progress)


def constant_step_study(study):
    """Step 1 of ``constant_first``: every designed stage at constant thrust with the default
    90 s burn (Sec 5.2.2.2: 'thrust levels were optimized without any trajectory constraints and
    assuming constant thrust and fixed burn time, which is equal to 90 sec'), no path constraints.
    A stage without ``thrust_bounds`` flies its constant thrust within the default knot bounds
    [T_max/(2 TR), T_max] of the full problem (:func:`lvmdo.vehicle.limits.default_thrust_bounds`);
    the step's entry in ``design.strategy_steps`` records the bounds used."""
    from lvmdo.vehicle.limits import default_thrust_bounds
    from lvmdo.vehicle.design import DEFAULT_BURN_TIME
    from lvmdo.trajectory.strategy import relaxed_study

    stages = []
    for ds in study.design.stages:
        upd = {"thrust_model": "constant", "segments": 1, "burn_time": DEFAULT_BURN_TIME, "burn_time_bounds": None}
        if ds.thrust_bounds is None:
            upd["thrust_bounds"] = list(default_thrust_bounds(ds.thrust_max, ds.thrust_ratio_max))
        stages.append(ds.model_copy(update=upd))
    design = study.design.model_copy(update={"stages": stages, "equal_burn_times": []})
    relaxed = relaxed_study(study)
    return relaxed.model_copy(update={"design": design, "study": study.study.model_copy(
        update={"name": study.study.name + "_constant"})})


def solve_coupled(study, run_dir, progress=None, strategy=None) -> Result:
    """``strategy(tstudy, tp, values)`` (default: ``run_driver``) solves the final NLP, built from
    the design ``values`` (``lvmdo sens`` computes its sensitivities there, before the cleanup)."""
    from lvmdo.vehicle.design import achieved_delta_v, designed_stages, reference_design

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
        from lvmdo.trajectory.warm import snapshot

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
    from lvmdo.approaches.trajectory_study import solve_nlp_warm
    from lvmdo.design.coupling import DesignCoupling, design_plan
    from lvmdo.vehicle.design import trajectory_study
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.vehicle.sequence import flight_plan

    tstudy = trajectory_study(study, stages, values)

    def build(drv):
        return build_trajectory_problem(tstudy, drv, extension=DesignCoupling(study, stages, values))

    def solve(s, tp):
        return tp.prob.run_driver() if strategy is None else strategy(s, tp, values)

    run = solve_nlp_warm(tstudy, run_dir, build, solve, progress, warm=warm, warm_label="step 1")
    final = design_values(run["tp"].prob, stages)
    fstudy = trajectory_study(study, stages, final)
    run["tp"].plan = design_plan(flight_plan(fstudy.vehicle, fstudy.phases), stages, final)
    run["study"] = fstudy
    return run, final


def design_values(prob, stages):
    from lvmdo.vehicle.design import DesignValues

    get = prob.get_val
    return DesignValues(
        m_p={d.name: float(get(f"design.{d.name}.shape.propellant_mass", units="kg")[0]) for d in stages},
        t_b={d.name: float(get(f"design.{d.name}.dv.burn_time", units="s")[0]) for d in stages},
        knots={d.name: [float(x) for x in get(f"design.{d.name}.shape.knots", units="N")] for d in stages})


def design_summary(study, stages, values) -> dict:
    """Per designed stage m_p, m_s, stage mass, T_avg, t_b, knots; GLOM and its split (Table 5.12);
    the fairing bookkeeping (``[design] fairing``) and the staging stack of the fixed items
    (:func:`lvmdo.vehicle.design.staging_stack`: what drops with each stage, the stack's payload)."""
    from lvmdo.vehicle.design import fixed_items, staging_stack

    stack = staging_stack(study, stages)
    out = {"approach": study.design.approach, "payload_mass": study.design.payload_mass,
           "fairing": study.design.fairing, "stages": []}
    total = 0.0
    motors = {s.name: s.motor for s in study.vehicle.stages}
    for d, extra in zip(stages, stack.drop_mass):
        mp = values.m_p[d.name]
        ms = d.structural_mass(mp)
        total += mp + ms
        # Table 5.12 counts the fairing in the mass of the stage it leaves with (m2 of Vega): with
        # "in_stage" it is inside m_s already, with "separate" it is one of the stage's drops
        fairing = sum(m for item, where, m in stack.parts if item == "fairing" and where == d.name)
        out["stages"].append({"name": d.name, "m_p": mp, "m_s": ms, "m_stage": mp + ms, "isp": d.isp,
                              "extra_drop": extra, "m_stage_table_5_12": mp + ms + fairing,
                              "reference_motor": motors.get(d.name),
                              # a decoupled stage sized by the staging has no thrust bounds (0, inf)
                              "thrust_bounds": list(d.thrust_bounds) if np.isfinite(d.thrust_bounds[1]) else None,
                              "thrust_max_design": d.thrust_max,
                              "burn_time_bounds": list(d.t_b_bounds) if d.t_b_bounds else None,
                              "structural_ratio": ms / (mp + ms), "thrust_model": d.thrust_model,
                              "segments": d.segments, "t_b": values.t_b[d.name],
                              "T_avg": values.average_thrust(d.name), "knots": list(values.knots[d.name]),
                              "T_max": float(np.max(values.knots[d.name])),
                              "T_min": float(np.min(values.knots[d.name]))})
    items = fixed_items(study, stages)
    out["fixed_items"] = items
    out["staging_stack"] = stack.as_dict()
    out["glom"] = total + sum(items.values())
    return out


def design_result(study, stages, run, final, steps, wall) -> Result:
    from lvmdo.approaches.trajectory_study import summarize

    res = summarize(run["study"], run)
    s = res.summary
    s["design"] = design_summary(study, stages, final)
    s["glom"] = s["design"]["glom"]
    s["objective"] = s["glom"]
    s["objective_kind"] = "min_glom"
    s["design"]["wall_time"] = wall
    from lvmdo.vehicle.limits import annotate_design

    annotate_design(study, stages, final, s["design"])  # limits, their sources, the active ones
    last = study.phases[-1]
    if last.orbit is not None:  # flown to its transfer orbit (Sec 5.1.3 item 7): that is the target shown
        from lvmdo.trajectory.targets import transfer_radii

        r_p, r_a = transfer_radii(last.orbit, study.target)
        s["target"] = {"a": 0.5 * (r_p + r_a), "e": (r_a - r_p) / (r_a + r_p), "transfer_orbit": True,
                       **({"i": float(np.degrees(study.target.inc))} if study.target.inc is not None else {})}
    if steps:
        s["design"]["strategy_steps"] = steps
    if study.reference:
        from lvmdo.approaches.trajectory_study import reference_summary

        s["reference"] = reference_summary(study)
    return Result("design", res.status, s, dict(res.data, study=run["study"]))
