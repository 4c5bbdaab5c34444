"""``lvmdo sens``: solve a trajectory study once, then dJ*/dθ of its optimum for every
``[sensitivity]`` name (:mod:`lvmdo.post.sensitivity`), optionally checked by central finite
differences of re-optimizations at θ ± h (each warm-started from the optimum's design values)."""
from __future__ import annotations

import time

import numpy as np

from lvmdo.result import Result


def solve(study, run_dir, progress=None, check: bool = False) -> Result:
    """The trajectory result with ``summary["sensitivity"]`` (KKT quality, one entry per name)."""
    from lvmdo.approaches.trajectory_study import solve_nlp, summarize
    from lvmdo.post.sensitivity import driver_multipliers, kkt_multipliers, named_sensitivity, parse_parameter
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.strategy import run_strategy

    spec = study.sensitivity
    refs = [parse_parameter(n, study) for n in spec.parameters]
    found = {}

    def strategy(st, tp):
        out = run_strategy(st, tp)
        t0 = time.perf_counter()  # at the optimum, before the driver cleans up
        kkt = kkt_multipliers(tp.prob, active_tol=spec.active_tol)
        found["kkt"] = kkt
        found["items"] = [named_sensitivity(st, tp, kkt, r) for r in refs]
        found["driver"] = driver_multipliers(tp.prob, kkt)
        found["time"] = time.perf_counter() - t0
        return out

    run = solve_nlp(study, run_dir, lambda driver: build_trajectory_problem(study, driver=driver), strategy, progress)
    result = summarize(study, run)
    kkt = found["kkt"]
    # at a point that is not a converged optimum the multipliers are not those of an optimum
    sens = {"at_optimum": result.converged, "objective": kkt.objective, "objective_kind": study.objective.kind,
            "objective_value": kkt.objective_value,
            "kkt": {"residual": kkt.residual, "active": kkt.n_active, "sign_violations": kkt.sign_violations,
                    "active_tol": kkt.active_tol, "residual_by_tol": kkt.residuals},
            "driver_multipliers": found["driver"], "swing": spec.swing, "wall_time": found["time"], "parameters": []}
    for item in found["items"]:
        d = item.as_dict()
        d["elasticity"] = item.derivative * item.value / kkt.objective_value if kkt.objective_value else float("nan")
        sens["parameters"].append(d)
    if check and result.converged:
        names = spec.check if spec.check is not None else spec.parameters
        for d, ref in zip(sens["parameters"], refs):
            if ref.name in names:
                d["fd"] = fd_check(study, run["tp"], ref, d["value"], run_dir, spec.steps.get(ref.name))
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


def reoptimize(study, base_tp, ref, delta: float) -> dict:
    """Optimum of the study with θ + delta: built afresh, guess, then the base optimum's design
    values, then one direct solve (the run directory is the OpenMDAO workdir)."""
    from lvmdo.approaches.trajectory_study import _status
    from lvmdo.drivers.study_driver import make_study_driver
    from lvmdo.drivers import coloring_cache
    from lvmdo.post.sensitivity import apply_model_perturbation, perturbed_study
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    t0 = time.perf_counter()
    st = perturbed_study(study, ref, delta)
    drv = make_study_driver(st.driver)
    tp = build_trajectory_problem(st, driver=drv)
    coloring_cache.use_cached(tp.prob)
    apply_guess(st, tp)
    copy_optimum(base_tp.prob, tp.prob)
    apply_model_perturbation(st, tp, ref, delta)
    failed = tp.prob.run_driver()
    status, info = _status(drv, failed if isinstance(failed, bool) else not failed.success)
    obj = next(iter(drv._objs))
    j = float(np.asarray(drv.get_objective_values(driver_scaling=False)[obj]).ravel()[0])
    tp.prob.cleanup()
    return {"delta": delta, "objective": j, "status": status, "iterations": info["iterations"],
            "wall_time": time.perf_counter() - t0}


def fd_check(study, base_tp, ref, value: float, run_dir, step: float | None = None) -> dict:
    """Central difference (J*(θ + h) − J*(θ − h)) / 2h of two re-optimizations."""
    from lvmdo.approaches.trajectory_study import openmdao_workdir
    from lvmdo.post.sensitivity import default_step

    h = step if step is not None else default_step(study, ref, value)
    with openmdao_workdir(run_dir):
        plus = reoptimize(study, base_tp, ref, h)
        minus = reoptimize(study, base_tp, ref, -h)
    ok = all(r["status"] in ("optimal", "acceptable") for r in (plus, minus))
    return {"step": h, "plus": plus, "minus": minus, "converged": ok,
            "derivative": (plus["objective"] - minus["objective"]) / (2.0 * h)}
