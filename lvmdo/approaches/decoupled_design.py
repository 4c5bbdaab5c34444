"""The decoupled design approach (thesis Sec 5.1, Fig 5.1) as an OpenMDAO model and solver.

Outer model (N2: ``n2_outer.html``)::
    balance.delta_v ──► staging (StagingComp: ΔV_mission → m_p of the designed stages, Eq 3.39)
          ▲                 │
          │                 ▼
          │            inner (InnerTrajectoryComp: the vehicle with constant thrust
          │                   T = Isp g0 m_p / t_b, Eqs 5.1–5.2 → maximum payload, Ch. 4)
          │                 │
          └── balance: residual = max payload − desired payload

closed by :class:`BracketedSecantSolver`, a 1-D Illinois (regula falsi) solver on the balance's
state inside a bracket. Each residual evaluation is one inner trajectory optimization, and the
derivative of the inner optimum is the secant of the last two evaluations: Newton with a
finite-difference derivative would cost one more inner optimization per iteration (the
design's 3 stage masses move together with ΔV, so d(payload)/d(ΔV) needs its own re-solve), and a
post-optimality derivative from the multipliers is not needed for a 1-D root. The inner
problem's N2 is written as ``n2_inner.html``. An inner optimization that does not converge stops
the loop with its status (an :class:`InnerSolveFailed`), never silently used.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import openmdao.api as om
from openmdao.solvers.solver import NonlinearSolver

from lvmdo.approaches.design_result import design_result
from lvmdo.approaches.trajectory_study import openmdao_workdir, solve_nlp_warm
from lvmdo.errors import StudyError
from lvmdo.staging import max_delta_v
from lvmdo.staging.component import StagingComp
from lvmdo.study.trajectory_checks import check_trajectory
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.warm import snapshot
from lvmdo.vehicle.design import DesignValues, base_delta_v, designed_stages, staging_stack, trajectory_study
from lvmdo.vehicle.serial_equivalent import parallel_from_serial, parallel_trajectory_study


class InnerSolveFailed(om.AnalysisError):
    """An inner trajectory optimization that did not converge (status, iteration, ΔV)."""


class InnerTrajectoryComp(om.ExplicitComponent):
    """Maximum payload of the vehicle whose designed stages carry ``propellant_mass``.

    Options: ``study`` (the design study), ``stages`` (DesignedStage list), ``run_dir``.
    Input ``propellant_mass`` (n,) kg; output ``payload_max`` kg. Every evaluation is one
    maximum-payload trajectory optimization, the first from its own automatic guess, the next from
    the previous evaluation's optimum (falling back to the guess); ``history`` keeps each evaluation. No partials: the outer solver is derivative-free (module docstring).
    """

    def initialize(self):
        self.options.declare("study")
        self.options.declare("stages", types=list)
        self.options.declare("run_dir", types=(str, Path))
        self.options.declare("progress", default=None, allow_none=True)
        self.history: list[dict] = []
        #: the last converged inner optimization: the run (see solve_nlp) plus its "study" and "m_p"
        self.last = None

    def setup(self):
        n = len(self.options["stages"])
        self.add_input("propellant_mass", val=np.full(n, 1.0e4), units="kg", desc="designed stages' propellant")
        self.add_output("payload_max", val=1.0e3, units="kg", desc="maximum payload of that vehicle")

    def inner_study(self, m_p):
        """The maximum-payload trajectory study of the vehicle with propellant masses ``m_p``."""
        study, stages = self.options["study"], self.options["stages"]
        values = constant_thrust_values(stages, m_p)
        tstudy = trajectory_study(study, stages, values, name_suffix=f"_inner{len(self.history)}")
        return tstudy.model_copy(update={"objective": tstudy.objective.model_copy(update={"kind": "max_payload"})})

    def compute(self, inputs, outputs):
        m_p = np.array(inputs["propellant_mass"], dtype=float)
        if self.last is not None and np.array_equal(m_p, self.last["m_p"]):  # the same vehicle: its optimum
            outputs["payload_max"] = self.history[-1]["payload_max"]
            return
        tstudy = self.inner_study(m_p)
        k = len(self.history)
        run_dir = Path(self.options["run_dir"]) / f"inner_{k:02d}"
        run_dir.mkdir(parents=True, exist_ok=True)
        t0 = time.perf_counter()
        # after the first, from the previous vehicle's optimum: its positions, velocities and steering
        # stretched onto this vehicle's phase times, with THIS vehicle's mass states, payload start and
        # launch state (lvmdo.trajectory.warm). Copying the previous optimum whole (its mass states: a 2 %
        # lighter vehicle) started Vega's second evaluation at inf_pr 89 and IPOPT did not recover in
        # 500 iterations; a warm start that does not converge is solved again from the guess.
        warm = None
        if self.last is not None:
            warm = snapshot(self.last["tp"])
        run = solve_nlp_warm(tstudy, run_dir, lambda drv: build_trajectory_problem(tstudy, drv),
                             lambda s, tp: tp.prob.run_driver(), self.options["progress"], warm=warm,
                             warm_label="previous optimum")
        tp = run["tp"]
        payload = tp.payload_mass()
        entry = {"evaluation": k, "propellant_mass": m_p.tolist(), "payload_max": payload,
                 "status": run["status"], "iterations": run["info"]["iterations"],
                 "started_from": run["started_from"],
                 "max_violation": run["info"]["max_violation"], "wall_time": time.perf_counter() - t0}
        self.history.append(entry)
        if run["status"] not in ("optimal", "acceptable"):
            raise InnerSolveFailed(f"inner trajectory optimization {k} ended '{run['status']}' "
                                   f"(max violation {run['info']['max_violation']:.3g})")
        self.last = dict(run, study=tstudy, m_p=m_p)
        outputs["payload_max"] = payload


class BracketedSecantSolver(NonlinearSolver):
    """A bracketed 1-D root finder on one state of the group (``options['state']``).

    The residual of that state is evaluated by running the group's subsystems once in order
    (Gauss–Seidel pass) and applying the balance. From ``x0`` it takes secant steps no longer than
    ``max_step`` (relative) until the residual changes sign — every evaluation stays near a
    feasible design, where the inner optimization converges — then Illinois regula falsi inside
    the bracket found. Stops when |residual| ≤ ``atol``; ``maxiter`` counts evaluations.
    """

    SOLVER = "NL: BSECANT"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.history: list[tuple[float, float]] = []

    def _declare_options(self):
        super()._declare_options()
        self.options.declare("state", types=str, desc="the implicit output solved for (relative name)")
        self.options.declare("x0", types=float, desc="first value of the state")
        self.options.declare("lower", types=float, desc="hard lower limit of the state")
        self.options.declare("upper", types=float, desc="hard upper limit of the state")
        self.options.declare("first_step", default=0.02, types=float, desc="relative size of the first step")
        self.options.declare("max_step", default=0.05, types=float, desc="largest relative secant step")
        self.options.declare("reraise_child_analysiserror", types=bool, default=True)
        self.options["atol"] = 1.0
        self.options["maxiter"] = 12

    def _evaluate(self, x: float) -> float:
        system = self._system()
        name = self.options["state"]
        system._outputs[name] = x
        self._gs_iter()
        system._outputs[name] = x
        # the residual of the balance alone: the group's apply_nonlinear would run every explicit
        # component's compute again (one more inner optimization per evaluation)
        system._get_subsystem(name.rsplit(".", 1)[0])._apply_nonlinear()
        r = float(system._residuals[name][0])
        self.history.append((x, r))
        return r

    def _solve(self):
        """Secant steps (at most ``max_step`` × x each) from ``x0`` until the residual changes sign,
        then Illinois inside that bracket; ``lower``/``upper`` are hard limits."""
        atol, maxiter = self.options["atol"], self.options["maxiter"]
        lo, hi, frac = self.options["lower"], self.options["upper"], self.options["max_step"]
        a = float(np.clip(self.options["x0"], lo, hi))
        fa = self._evaluate(a)
        if abs(fa) <= atol:
            return
        b = float(np.clip(a * (1.0 - self.options["first_step"] * np.sign(fa)), lo, hi))
        fb = self._evaluate(b)
        self._iter_count = 2
        while fa * fb > 0:  # no sign change yet: extrapolate, limited steps
            if abs(fb) <= atol:
                return
            if self._iter_count >= maxiter or b in (lo, hi):
                raise BracketError(lo, hi, fa, fb)
            c = b - fb * (b - a) / (fb - fa) if fb != fa else b * (1.0 - frac * np.sign(fb))
            c = float(np.clip(c, max(b * (1.0 - frac), lo), min(b * (1.0 + frac), hi)))
            a, fa, b, fb = b, fb, c, self._evaluate(c)
            self._iter_count += 1
        if abs(fb) <= atol:
            return
        side = 0
        while self._iter_count < maxiter:  # Illinois inside [a, b]
            self._iter_count += 1
            c = (a * fb - b * fa) / (fb - fa)
            fc = self._evaluate(c)
            if abs(fc) <= atol:
                return
            if fc * fb > 0:
                b, fb = c, fc
                if side == -1:
                    fa *= 0.5
                side = -1
            else:
                a, fa = c, fc
                if side == 1:
                    fb *= 0.5
                side = 1
        raise om.AnalysisError(f"decoupled loop: |max payload - desired| = {abs(fc):.3g} kg after {maxiter} "
                               f"evaluations (tolerance {atol:g} kg)")


class BracketError(om.AnalysisError):
    """No sign change of the residual within the state's limits (or the evaluations allowed)."""

    def __init__(self, lo, hi, fa, fb):
        self.bracket = (lo, hi)
        self.residuals = (fa, fb)  # of the last two evaluations
        super().__init__(f"no root in [{lo:.1f}, {hi:.1f}]: last residuals {fa:+.1f}, {fb:+.1f}")


def build_outer_problem(study, stages, run_dir, progress=None, bracket=None):
    """The outer OpenMDAO problem of the decoupled loop (set up, not run)."""
    n = len(stages)
    spec = study.design.decoupled
    dv_ref = study.design.reference_delta_v or base_delta_v(study, stages)
    dv_cap = 0.995 * max_delta_v([d.isp for d in stages], [d.eps for d in stages])
    lo, hi = bracket or spec.delta_v_bracket or (0.7 * dv_ref, 1.3 * dv_ref)
    hi = min(hi, dv_cap)
    model = om.Group()
    model.add_subsystem("staging", StagingComp(num_stages=n))
    model.add_subsystem("inner", InnerTrajectoryComp(study=study, stages=list(stages), run_dir=str(run_dir),
                                                     progress=progress))
    bal = model.add_subsystem("balance", om.BalanceComp())
    bal.add_balance("delta_v", units="m/s", val=dv_ref, lhs_name="payload_max", rhs_name="payload_desired",
                    normalize=False,
                    eq_units="kg", lower=lo, upper=hi)
    model.connect("balance.delta_v", "staging.delta_v")
    model.connect("staging.propellant_mass", "inner.propellant_mass")
    model.connect("inner.payload_max", "balance.payload_max")
    model.set_input_defaults("balance.payload_desired", study.design.payload_mass, units="kg")
    model.set_input_defaults("staging.isp", np.array([d.isp for d in stages]), units="s")
    model.set_input_defaults("staging.structural_ratio", np.array([d.eps for d in stages]))
    stack = staging_stack(study, stages)  # the fairing drops with its stage, not as payload of the last
    model.set_input_defaults("staging.payload_mass", stack.payload_mass, units="kg")
    model.set_input_defaults("staging.drop_mass", np.array(stack.drop_mass), units="kg")
    model.nonlinear_solver = BracketedSecantSolver(state="balance.delta_v", x0=float(min(dv_ref, hi)),
                                                   lower=float(lo), upper=float(hi),
                                                   atol=spec.payload_tolerance, maxiter=spec.max_iter)
    model.linear_solver = om.LinearRunOnce()
    prob = om.Problem(model, name=f"{study.study.name}_outer", reports=None)
    prob.setup()
    return prob


def solve_decoupled(study, run_dir, progress=None, equivalent=None):
    """Run the decoupled loop; the result is the design of the last inner optimization (its
    vehicle, its trajectory) with the loop's history."""
    t0 = time.perf_counter()
    stages = designed_stages(study)
    run_dir = Path(run_dir)
    prob = build_outer_problem(study, stages, run_dir, progress)
    inner = prob.model.inner
    solver = prob.model.nonlinear_solver
    failure = None
    with openmdao_workdir(run_dir):
        try:
            prob.run_model()
        except BracketError as err:
            best = max((h["payload_max"] for h in inner.history), default=float("nan"))
            raise StudyError("design.payload_mass",
                             f"{study.design.payload_mass:.1f} kg is outside what the decoupled loop reaches in the "
                             f"delta-V limits [{err.bracket[0]:.1f}, {err.bracket[1]:.1f}] m/s "
                             f"(max payload - desired at the last two evaluations {err.residuals[0]:+.1f} / "
                             f"{err.residuals[1]:+.1f} kg; largest payload found {best:.1f} kg)",
                             "a payload inside the bracket, or a wider design.decoupled.delta_v_bracket") from None
        except om.AnalysisError as err:
            failure = str(err)
        _write_n2(prob, run_dir / "n2_outer.html")
        if inner.last is not None:
            _write_n2(inner.last["tp"].prob, run_dir / "n2_inner.html")
    if inner.last is None:
        raise om.AnalysisError(failure or "decoupled loop: no inner optimization converged")
    run = inner.last  # the last converged inner optimization's vehicle and trajectory
    values = constant_thrust_values(stages, run["m_p"])
    if failure is not None:
        run["status"] = "not_converged"
        run["info"]["message"] = failure
    loop = [{"iteration": i, "delta_v": x, "residual": r} for i, (x, r) in enumerate(solver.history)]
    for entry, h in zip(loop, inner.history):
        entry.update({k: h[k] for k in ("payload_max", "status", "iterations", "wall_time", "propellant_mass",
                                        "started_from")})
    res = design_result(study, stages, run, values, [], time.perf_counter() - t0)
    res.summary["design"]["loop"] = loop
    res.summary["design"]["delta_v"] = float(prob.get_val("balance.delta_v", units="m/s")[0])
    res.summary["design"]["payload_max"] = inner.history[-1]["payload_max"]
    res.summary["design"]["n2"] = ["n2_outer.html", "n2_inner.html"]
    if equivalent is not None:  # back to boosters + core (Table 5.2), and the 2SLV flown
        res.summary["design"]["parallel"] = parallel_summary(equivalent, values, stages, study=study,
                                                             run_dir=run_dir / "parallel_2slv", progress=progress,
                                                             warm=snapshot(run["tp"]))
    return res


def constant_thrust_values(stages, m_p) -> "DesignValues":
    """The constant-thrust design of propellant masses ``m_p``: T = Isp g0 m_p / t_b with t_b fixed,
    or t_b = Isp g0 m_p / T with the thrust (ṁ) fixed (Eqs 5.1–5.2)."""
    m = {d.name: float(x) for d, x in zip(stages, m_p)}
    return DesignValues(m, {d.name: d.burn_time_of(m[d.name]) for d in stages},
                        {d.name: [d.thrust_of(m[d.name])] * 2 for d in stages})


def parallel_summary(equivalent, values, stages, study=None, run_dir=None, progress=None, warm=None) -> dict:
    """The optimal serial vehicle converted back to the original's boosters and core (Table 5.2):
    the 2SLV (identical units, :func:`lvmdo.vehicle.serial_equivalent.parallel_from_serial`) with its
    phases and their propellant against the serial vehicle's, the exact ``per_group`` variant beside
    it, and — with ``study`` and ``run_dir`` — the 2SLV flown (:func:`fly_parallel`, ``flight``;
    ``warm``: the serial optimum's trajectory to start from). A conversion that identical units
    cannot fly is reported (``error``), not raised."""
    m_p = [values.m_p[d.name] for d in stages]
    m_s = [d.structural_mass(values.m_p[d.name]) for d in stages]
    payload = study.design.payload_mass if study is not None else None
    exact = parallel_from_serial(equivalent, m_p, m_s, variant="per_group", payload_mass=payload)
    out = {"variant": "identical_units", "serial_burn_time": [float(t) for t in exact.serial_burn_time],
           "serial_delta_v_ideal": exact.serial_delta_v_ideal, "exact": _design_dict(exact)}
    try:
        par = parallel_from_serial(equivalent, m_p, m_s, payload_mass=payload)
    except ValueError as exc:
        out.update(error=str(exc), stages=[], phases=[], glom=float("nan"), flight={"status": "not_flown",
                                                                                   "message": str(exc)})
        return out
    out.update(_design_dict(par))
    out["note"] = ("identical units at a fixed unit mass flow burn one t_b: the booster phases last "
                   f"{par.phase_duration[0]:.2f} / {par.phase_duration[1]:.2f} s against the serial optimum's "
                   f"{par.serial_burn_time[0]:.2f} / {par.serial_burn_time[1]:.2f} s")
    if study is not None and run_dir is not None:
        out["flight"] = fly_parallel(study, equivalent, par, run_dir, progress, warm=warm)
    return out


def _design_dict(par) -> dict:
    return {"stages": [{"name": s.name, "count": s.count, "m_p": s.propellant_mass, "m_s": s.structural_mass,
                        "isp": s.isp, "t_b": s.burn_time, "thrust": s.thrust, "mass_flow": s.mass_flow,
                        "source": s.source} for s in par.stages],
            "phases": [{"name": n, "duration": float(par.phase_duration[k]),
                        "serial_duration": float(par.serial_burn_time[k]),
                        "m_p": float(par.phase_propellant[k]), "delta_m_p": float(par.delta_propellant[k]),
                        "m_drop": float(par.phase_drop[k]), "delta_m_drop": float(par.delta_drop[k])}
                       for k, n in enumerate(par.phase_names)],
            "glom": par.glom, "delta_v_ideal": par.delta_v_ideal}


def fly_parallel(study, equivalent, design, run_dir, progress=None, name_suffix: str = "_2slv", warm=None) -> dict:
    """One maximum-payload trajectory optimization of the converted vehicle ``design`` (the 2SLV),
    built and solved as the loop's inner problems are. ``warm`` (a :func:`lvmdo.trajectory.warm.snapshot`
    of the serial optimum's trajectory, same phases): start from it stretched onto the converted
    phase times, with the converted vehicle's own masses and launch state, instead of the automatic
    guess (Delta III: 177 IPOPT iterations from the guess); if that does not converge, solve again
    from the guess. Returns its status, maximum payload, the desired payload and the difference; a
    flight that does not converge or cannot be built is reported in ``status`` / ``message``, not
    raised."""
    desired = float(study.design.payload_mass)
    out = {"study": study.study.name + name_suffix, "run_dir": Path(run_dir).name, "payload_desired": desired}
    t0 = time.perf_counter()
    try:
        tstudy = parallel_trajectory_study(study, equivalent, design, name_suffix)
        check_trajectory(tstudy)
        Path(run_dir).mkdir(parents=True, exist_ok=True)
        run = solve_nlp_warm(tstudy, run_dir, lambda drv: build_trajectory_problem(tstudy, drv),
                             lambda s, tp: tp.prob.run_driver(), progress, warm=warm, warm_label="serial optimum",
                             record=False)
    except (StudyError, om.AnalysisError) as exc:
        return dict(out, status="not_flown", message=f"{type(exc).__name__}: {exc}",
                    wall_time=time.perf_counter() - t0)
    payload = float(run["tp"].payload_mass())
    return dict(out, status=run["status"], payload_max=payload, difference=payload - desired, started_from=run["started_from"],
                iterations=run["info"]["iterations"], max_violation=run["info"]["max_violation"],
                message=run["info"].get("message", ""), wall_time=time.perf_counter() - t0)


def _write_n2(prob, path: Path) -> None:
    try:
        om.n2(prob, outfile=str(path), show_browser=False)
    except Exception as exc:  # the N2 is a report, not the result
        path.with_suffix(".error.txt").write_text(f"{type(exc).__name__}: {exc}\n")
