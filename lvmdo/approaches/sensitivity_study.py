"""``lvmdo sens``: solve a trajectory or coupled design study once, then dJ*/dθ of its optimum
for every ``[sensitivity]`` name (:mod:`lvmdo.post.sensitivity`; a design's dGLOM*/dθ:
:mod:`lvmdo.post.design_sensitivity`), optionally checked by central finite differences of
re-optimizations at θ ± h (each warm-started from the optimum's design values)."""
from __future__ import annotations

import time

import numpy as np

from lvmdo.approaches.design_study import solve_coupled
from lvmdo.approaches.trajectory_study import _status, openmdao_workdir, solve_nlp, summarize
from lvmdo.design.coupling import DesignCoupling
from lvmdo.drivers import coloring_cache
from lvmdo.drivers.study_driver import make_study_driver
from lvmdo.post.design_sensitivity import apply_design_perturbation, design_named_sensitivity, perturbed_design_study
from lvmdo.post.sensitivity import (
    apply_model_perturbation,
    default_step,
    driver_multipliers,
    kkt_multipliers,
    named_sensitivity,
    perturbed_study,
)
from lvmdo.result import Result
from lvmdo.study.sensitivity_spec import parse_parameter
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.guess import apply_guess
from lvmdo.trajectory.strategy import run_strategy
from lvmdo.vehicle.design import designed_stages, resolve_design_study, trajectory_study


def solve(study, run_dir, progress=None, check: bool = False) -> Result:
    """The study's result with ``summary["sensitivity"]`` (KKT quality, one entry per name)."""
    if study.study.kind == "design":
        return solve_design(study, run_dir, progress, check)

    spec = study.sensitivity
    refs = [parse_parameter(n, study) for n in spec.parameters]
    found = {}

    def strategy(st, tp):
        out = run_strategy(st, tp)
        _at_optimum(found, tp, spec, lambda kkt: [named_sensitivity(st, tp, kkt, r) for r in refs])
        return out

    run = solve_nlp(study, run_dir, lambda driver: build_trajectory_problem(study, driver=driver), strategy, progress)
    result = summarize(study, run)
    sens = _sensitivity_summary(study.objective.kind, spec, found, result.converged)
    if check and result.converged:
        steps = checked_parameters(spec, refs)
        for d, ref in zip(sens["parameters"], refs):
            if ref.name in steps:
                d["fd"] = fd_check(study, run["tp"], ref, d["value"], run_dir, steps[ref.name])
    result.summary["sensitivity"] = sens
    return result


def checked_parameters(spec, refs) -> dict:
    """``--check``: name -> finite-difference step (None: :func:`lvmdo.post.sensitivity.default_step`)
    of the parameters re-optimized at θ ± h, ``[sensitivity] check`` (default: all) with ``steps``."""
    names = spec.check if spec.check is not None else spec.parameters
    return {ref.name: spec.steps.get(ref.name) for ref in refs if ref.name in names}


def _at_optimum(found: dict, tp, spec, items) -> None:
    """KKT multipliers and the named sensitivities at the solved point, before the driver cleans up."""
    t0 = time.perf_counter()
    kkt = kkt_multipliers(tp.prob, active_tol=spec.active_tol)
    found["kkt"] = kkt
    found["items"] = items(kkt)
    found["driver"] = driver_multipliers(tp.prob, kkt)
    found["time"] = time.perf_counter() - t0


def _sensitivity_summary(objective_kind: str, spec, found: dict, converged: bool) -> dict:
    kkt = found["kkt"]
    # at a point that is not a converged optimum the multipliers are not those of an optimum
    sens = {"at_optimum": converged, "objective": kkt.objective, "objective_kind": objective_kind,
            "objective_value": kkt.objective_value,
            "kkt": {"residual": kkt.residual, "active": kkt.n_active, "sign_violations": kkt.sign_violations,
                    "active_tol": kkt.active_tol, "residual_by_tol": kkt.residuals},
            "driver_multipliers": found["driver"], "swing": spec.swing, "wall_time": found["time"], "parameters": []}
    for item in found["items"]:
        d = item.as_dict()
        d["elasticity"] = item.derivative * item.value / kkt.objective_value if kkt.objective_value else float("nan")
        sens["parameters"].append(d)
    return sens


def solve_design(study, run_dir, progress=None, check: bool = False) -> Result:
    """A coupled design: the design result with dGLOM*/dθ in ``summary["sensitivity"]``; the
    checks re-optimize the design problem built from the same design values as the solved one."""
    study, _ = resolve_design_study(study)  # check_sensitivity refused serial_equivalent
    spec = study.sensitivity
    refs = [parse_parameter(n, study) for n in spec.parameters]
    found = {}

    def strategy(tstudy, tp, values):
        out = tp.prob.run_driver()
        stages = designed_stages(study)
        found.update(tp=tp, values=values)
        _at_optimum(found, tp, spec, lambda kkt: [design_named_sensitivity(study, tstudy, stages, values, tp, kkt, r)
                                                  for r in refs])
        return out

    result = solve_coupled(study, run_dir, progress, strategy=strategy)
    sens = _sensitivity_summary("min_glom", spec, found, result.converged)
    if check and result.converged:
        steps = checked_parameters(spec, refs)
        for d, ref in zip(sens["parameters"], refs):
            if ref.name in steps:
                d["fd"] = fd_check(study, found["tp"], ref, d["value"], run_dir, steps[ref.name],
                                   values=found["values"])
    result.summary["sensitivity"] = sens
    return result


def copy_optimum(src_prob, dst_prob) -> None:
    """Copy the design-variable entries (only those: fixed initial values stay the destination's)."""
    for name, meta in src_prob.driver._designvars.items():
        src = np.asarray(src_prob.get_val(name), float)
        dst = np.array(dst_prob.get_val(name), float)
        idx = meta.get("indices")
        flat = slice(None) if idx is None else np.asarray(idx.flat(), int)
        d, s = dst.reshape(-1), src.reshape(-1)
        d[flat] = s[flat]
        dst_prob.set_val(name, dst)


def _build_perturbed(study, ref, delta: float, drv, values=None):
    """(trajectory study, problem, perturb) of the study with θ + delta: ``perturb(tp)`` sets the
    model parameters θ + delta on the built problem (after the guess and the base optimum's
    values); a design (``values``: the design values the solved problem was built from) is built
    from the same values, so that the problem's constants (mass scaling, reserve) differ only by θ."""
    if values is None:
        st = perturbed_study(study, ref, delta)
        return st, build_trajectory_problem(st, driver=drv), lambda tp: apply_model_perturbation(st, tp, ref, delta)

    ds = perturbed_design_study(study, ref, delta)
    stages = designed_stages(ds)
    st = trajectory_study(ds, stages, values)
    tp = build_trajectory_problem(st, drv, extension=DesignCoupling(ds, stages, values))
    return st, tp, lambda tp: apply_design_perturbation(ds, stages, tp, ref, delta)


def reoptimize(study, base_tp, ref, delta: float, values=None) -> dict:
    """Optimum of the study with θ + delta: built afresh, guess, then the base optimum's design
    values, then one direct solve (the run directory is the OpenMDAO workdir)."""
    t0 = time.perf_counter()
    drv = make_study_driver(study.driver)
    st, tp, perturb = _build_perturbed(study, ref, delta, drv, values)
    coloring_cache.use_cached(tp.prob)
    apply_guess(st, tp)
    copy_optimum(base_tp.prob, tp.prob)
    perturb(tp)
    failed = tp.prob.run_driver()
    status, info = _status(drv, failed if isinstance(failed, bool) else not failed.success)
    obj = next(iter(drv._objs))
    j = float(np.asarray(drv.get_objective_values(driver_scaling=False)[obj]).ravel()[0])
    tp.prob.cleanup()
    return {"delta": delta, "objective": j, "status": status, "iterations": info["iterations"],
            "wall_time": time.perf_counter() - t0}


def fd_check(study, base_tp, ref, value: float, run_dir, step: float | None = None, values=None) -> dict:
    """Central difference (J*(θ + h) − J*(θ − h)) / 2h of two re-optimizations (``values``: of a design)."""
    h = step if step is not None else default_step(study, ref, value)
    with openmdao_workdir(run_dir):
        plus = reoptimize(study, base_tp, ref, h, values)
        minus = reoptimize(study, base_tp, ref, -h, values)
    ok = all(r["status"] in ("optimal", "acceptable") for r in (plus, minus))
    return {"step": h, "plus": plus, "minus": minus, "converged": ok,
            "derivative": (plus["objective"] - minus["objective"]) / (2.0 * h)}
