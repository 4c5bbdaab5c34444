"""Solution strategies named in the study file (``[solve] strategy``) and mesh refinement.

* ``direct``: one NLP solve from the automatic guess (Delta III, Vega LETO, Taurus).
* ``relax_then_constrain``: first the same mission without the per-phase path constraints
  (``[[phases]] constraints``: α, qα, q, axial acceleration; the fairing heat-flux limit and
  all orbit / budget constraints stay), from the automatic guess; then the full problem from
  that solution (every design variable copied: same phases, same grids). The status reported
  is the second solve's; both steps' iterations are kept in ``tp.settings["strategy_steps"]``.
* ``transfer_first``: the thesis's two-step strategy for two-burn missions (Sec 4.3.5). Step 1
  is the mission up to the first phase with an ``orbit`` (the transfer-orbit insertion burn):
  that orbit in the target's plane is the end condition, and the propellant still needed after
  it (circularisation, Eqs A.14–A.15, and a fixed estimate of the rest of the budget,
  ``builder.transfer_reserve``) must be left at its end. Step 2 is the whole mission:
  step 1's solution for those phases (same names and grids), and the rest (the coast along the
  transfer orbit to its apogee, the circularisation burn) flown by the guess's guidance from
  step 1's final state; with lvmdo's IPOPT driver, step 2 starts warm (IPOPT's
  ``warm_start_init_point`` at :data:`STEP2_WARM_MU` with step 1's multipliers). ``[solve] transfer_injection = "by_perigee"`` makes step 1's burn end at
  or before the transfer orbit's perigee (:func:`lvmdo.trajectory.builder._add_by_perigee`; step 1
  only, the whole mission stays free) and its coast guess starts with the arc to that perigee
  (:func:`_fly_after_transfer`). For a low target this picks the right basin: Vega to 300 km,
  step 1 free ends on the 150 x 300 km transfer orbit on the way up (true anomaly ~84 deg), and
  the whole mission started there crawls along a flat valley (500 iterations, not converged,
  best 2462 / 1970 / 1656 kg at 5.4 / 70 / 98.5 deg); its optimum burns through the perigee and
  coasts ~2800-3000 s (70 deg: optimal in 78 iterations, 1984.9 kg).

``[solve] refine_iterations`` > 0 runs Dymos hp grid refinement (:mod:`lvmdo.trajectory.refine`,
``refine_tolerance``) after the strategy's solve; the error estimate of every phase and pass is
kept for the report.
"""
from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from lvmdo.constants import MU_EARTH
from lvmdo.drivers import coloring_cache
from lvmdo.drivers.ipopt_driver import IpoptDriver, warm_start_from
from lvmdo.drivers.study_driver import make_study_driver
from lvmdo.errors import StudyError
from lvmdo.ode.gravity import gravity_acceleration
from lvmdo.study.schema import PathConstraintSpec
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.guess import PhaseHistory, apply_guess, fly_phases, set_phase_guess
from lvmdo.trajectory.refine import refine

STRATEGIES = ("direct", "relax_then_constrain", "transfer_first")
#: first step of transfer_first (a guess): IPOPT tolerance floor and iteration cap. Vega PEO's step 1
#: reaches 1458.9 kg (thesis 1482) by ~100 iterations, then stalls at dual infeasibility ~1e-4
#: on the weakly active qα limit like Vega LETO
STEP1_TOL = 1.0e-4
STEP1_MAX_ITER = 150
#: barrier parameter step 2 of transfer_first starts from, warm (IPOPT ``warm_start_init_point``
#: with step 1's constraint and bound multipliers for the variables and constraints the two
#: problems share, :func:`lvmdo.drivers.ipopt_driver.warm_start_from`): the shared phases are
#: already at step 1's optimum, and a cold start's mu = 0.1 with bound multipliers mu / slack
#: (dual infeasibility 2.5e4 at the first iterate of Vega PEO, 15 warm) walks them back to the
#: central path and down again. Measured (AMD EPYC, 2 cores; IPOPT iterations of step 2, the
#: study as shipped / with ``guess.perturbation = 1e-6``): PEO cold 302 / 193, warm 182 / 181;
#: SSO cold 158, warm 120 / 145. mu 1e-6 did no better (with limited_memory_max_history 20:
#: PEO 119 / 127, SSO 115 / 284), and the longer L-BFGS memory made SSO's path wilder (docs of
#: issue 20 in benchmarks/README.md).
STEP2_WARM_MU = 1.0e-4


def relaxed_study(study):
    """The study without the per-phase path constraints (a validated copy)."""
    phases = [ph.model_copy(update={"constraints": PathConstraintSpec()}) for ph in study.phases]
    return study.model_copy(update={"phases": phases, "study": _renamed(study, "relaxed")})


def _renamed(study, suffix: str):
    """The study's [study] table with the name of a strategy step (one OpenMDAO problem name each)."""
    return study.study.model_copy(update={"name": f"{study.study.name}_{suffix}"})


def copy_design_values(src_prob, dst_prob) -> int:
    """Copy the full value of every design variable of ``src_prob`` into ``dst_prob`` by its
    promoted name (both set up; each name in ``dst_prob`` with the same shape; the automatic
    IVC sources may be numbered differently); returns how many were copied."""
    n = 0
    for name in src_prob.driver._designvars:
        dst_prob.set_val(name, src_prob.get_val(name))
        n += 1
    return n


def _step_info(driver, wall: float) -> dict:
    res = getattr(driver, "result", None)
    return {"status": getattr(res, "status", None), "iterations": int(getattr(res, "iter_count", 0) or 0),
            "wall_time": wall}


def _relax_then_constrain(study, tp):
    first, info = _solve_step(relaxed_study(study), "relaxed")
    copy_design_values(first.prob, tp.prob)
    first.prob.cleanup()
    t1 = time.perf_counter()
    out = tp.prob.run_driver()
    tp.settings["strategy_steps"] = [info, dict(_step_info(tp.prob.driver, time.perf_counter() - t1),
                                                name="constrained")]
    return out


def transfer_study(study):
    """Step 1 of ``transfer_first``: the phases up to the first with an ``orbit`` (a copy)."""
    j = next((k for k, ph in enumerate(study.phases[:-1]) if ph.orbit is not None), None)
    if j is None:
        raise StudyError("solve.strategy", "transfer_first needs a phase with an orbit (the transfer orbit)",
                         "an intermediate [[phases]] with orbit = {...}, or strategy direct")
    return study.model_copy(update={"phases": study.phases[:j + 1], "study": _renamed(study, "transfer")}), j


def _solve_step(study, name: str):
    """Build, guess and solve ``study`` on its own driver; returns the problem and the step's info."""
    t0 = time.perf_counter()
    drv = make_study_driver(study.driver)
    tp = build_trajectory_problem(study, driver=drv)
    key, hit = coloring_cache.use_cached(tp.prob)
    apply_guess(study, tp)
    tp.prob.run_driver()
    if not hit:  # before the next solve writes its own coloring file in the same run directory
        coloring_cache.store(tp.prob, key, Path(os.environ.get("OPENMDAO_WORKDIR", ".")))
    return tp, dict(_step_info(drv, time.perf_counter() - t0), name=name)


def _transfer_first(study, tp):
    first_study, j = transfer_study(study)
    # step 1 only makes the guess: a looser tolerance and at most STEP1_MAX_ITER iterations
    drv = first_study.driver
    first_study = first_study.model_copy(update={"driver": drv.model_copy(update={
        "tol": max(drv.tol, STEP1_TOL), "max_iter": min(drv.max_iter, STEP1_MAX_ITER)})})
    first, info = _solve_step(first_study, "transfer_orbit")
    info["payload_mass"] = first.payload_mass()
    copy_design_values(first.prob, tp.prob)
    if isinstance(tp.prob.driver, IpoptDriver):
        tp.prob.driver.warm_start = warm_start_from(first.prob.driver, mu=STEP2_WARM_MU)
    name = first.phase_names[-1]
    get = first.prob.get_val
    y = np.concatenate([get(f"traj.{name}.timeseries.r", units="m")[-1],
                        get(f"traj.{name}.timeseries.v", units="m/s")[-1],
                        get(f"traj.{name}.timeseries.m", units="kg")[-1] - tp.plan.phases[j].drop_mass])
    t_end = float(get(f"traj.{name}.timeseries.time", units="s")[-1, 0])
    first.prob.cleanup()
    hists = _fly_after_transfer(study, tp, y, t_end, j + 1)
    for k, hist in enumerate(hists, start=j + 1):
        set_phase_guess(tp, k, hist)
    t1 = time.perf_counter()
    out = tp.prob.run_driver()
    tp.settings["strategy_steps"] = [info, dict(_step_info(tp.prob.driver, time.perf_counter() - t1),
                                                name="whole_mission")]
    return out


def _to_perigee(y, t: float):
    """Two-body arc from a descending state ``y = (r, v, m)`` at ``t`` to the periapsis (r·v = 0
    from below); returns (times, states (n, 7))."""
    def f(_, x):  # Eq 4.21, point mass (the ascent ODE's spherical gravity)
        return np.concatenate([x[3:6], gravity_acceleration(x[None, :3], jac=False)[0][0], [0.0]])

    def perigee(_, x):
        return float(np.dot(x[:3], x[3:6]))

    perigee.terminal, perigee.direction = True, 1.0
    r, v = y[:3], y[3:6]
    period = 2.0 * np.pi * math.sqrt(max(1.0 / (2.0 / np.linalg.norm(r) - v @ v / MU_EARTH), 1.0) ** 3 / MU_EARTH)
    sol = solve_ivp(f, (t, t + period), y, events=perigee, rtol=1e-9, atol=1e-6, max_step=period / 200.0)
    return sol.t, sol.y.T


def _fly_after_transfer(study, tp, y, t: float, k_first: int):
    """The guess of the phases after step 1 of ``transfer_first`` (the guess's guidance,
    :func:`lvmdo.trajectory.guess.fly_phases`). A step 1 that ends before the transfer orbit's
    perigee (as ``transfer_injection = "by_perigee"`` lets it) is first coasted to that perigee along a
    two-body arc, which heads the coast's history: the guess's coast stops at the first r·v <= 0
    after its shortest duration, which for a descending start is that shortest duration (100 s)
    instead of the apogee half an orbit later."""
    if not (tp.plan.phases[k_first].is_coast and float(np.dot(y[:3], y[3:6])) < 0.0):
        return fly_phases(study, tp, y, t, k_first)[0]
    ts, ys = _to_perigee(y, t)
    hists, _ = fly_phases(study, tp, ys[-1].copy(), float(ts[-1]), k_first)
    c = hists[0]
    u = ys[:, 3:6] / np.linalg.norm(ys[:, 3:6], axis=1, keepdims=True)
    hists[0] = PhaseHistory(np.concatenate([ts[:-1], c.t]), np.concatenate([ys[:-1, :3], c.r]),
                            np.concatenate([ys[:-1, 3:6], c.v]), np.concatenate([ys[:-1, 6], c.m]),
                            np.concatenate([u[:-1], c.u]))
    return hists


def run_strategy(study, tp):
    """Run the driver as the study's strategy says, then the grid refinement if asked
    (:func:`lvmdo.trajectory.refine.refine`); returns what the last ``prob.run_driver`` returns."""
    if study.solve.strategy == "relax_then_constrain":
        out = _relax_then_constrain(study, tp)
    elif study.solve.strategy == "transfer_first":
        out = _transfer_first(study, tp)
    else:
        out = None if study.solve.refine_iterations > 0 else tp.prob.run_driver()
    if study.solve.refine_iterations > 0:
        return refine(study, tp, initial=out)
    return out
