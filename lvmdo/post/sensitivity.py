"""Post-optimality sensitivities dJ*/dp of a solved trajectory problem (no plotting here).

At the optimum x* of ``min/max J(x, p)`` subject to ``c(x, p)`` within bounds ``b`` the
multipliers λ of the active set (equalities, inequality rows at a bound, design variables at a
bound) satisfy KKT stationarity ``∇ₓJ = Aₐᵀ λ`` with ``Aₐ = ∂cₐ/∂x``. They are computed here
from OpenMDAO totals at x* (driver-agnostic: the driver's own multipliers are not used), by a
least-squares solve in the driver's scaling, returned in physical units. Then, holding the
active set (cₐ(x*(p), p) = bₐ(p)):

* a model parameter p (an input with an IVC source): ``dJ*/dp = ∂J/∂p − λᵀ ∂cₐ/∂p``;
* a bound: ``dJ*/db_i = λ_i`` — the sign convention is that of ``∇J = Aᵀλ`` for the
  physical objective J whatever the driver's sense, so an upper bound that limits a maximised
  J has λ ≥ 0 (raising the limit raises J*), a lower one λ ≤ 0;
* a named study quantity θ that moves several of them: ``dJ*/dθ = Σ_p ∂p/∂θ · dJ*/dp +
  Σ_i ∂b_i/∂θ · λ_i`` (:class:`Sensitivity` keeps each term).

The vocabulary of named quantities (:func:`lvmdo.study.sensitivity_spec.parse_parameter`) is what a ``[sensitivity]`` table
lists: ``isp:<phase|stage>``, ``cd_scale``, ``structural_mass:<stage>``, ``q_max:<phase>``,
``axial_accel_max:<phase>``, ``heat_flux_max[:<phase>]``, ``alpha_max:<phase>``,
``q_alpha_max:<phase>``, ``target.a``, ``target.altitude``, ``target.a_tolerance``; a design
study adds ``structural_ratio:<designed stage>`` and ``payload_mass``
(:mod:`lvmdo.post.design_sensitivity`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from openmdao.core.total_jac import _TotalJacInfo

from lvmdo.constants import R_EQUATOR
from lvmdo.errors import StudyError
from lvmdo.ode.path_terms import AlphaPolygonComp
from lvmdo.study.sensitivity_spec import DESIGN_VOCABULARY, VOCABULARY, ParamRef


# --------------------------------------------------------------------------- KKT multipliers
@dataclass
class KKT:
    """Multipliers of the active set at x* (physical units: dJ per unit of each constraint)."""

    objective: str
    objective_value: float
    grad: np.ndarray                       # ∇ₓJ (physical)
    rows: list[tuple[str, int, str]]       # (constraint or design variable name, index, 'eq'|'lower'|'upper')
    lam: np.ndarray                        # per active row
    residual: float                        # ‖∇J_s − A_sᵀλ_s‖∞ / ‖∇J_s‖∞ in the driver's scaling
    n_active: dict = field(default_factory=dict)
    sign_violations: int = 0               # inequality rows whose λ has the wrong sign
    of: list[str] = field(default_factory=list)   # objective + constraints (order of the Jacobian rows)
    con_index: dict = field(default_factory=dict)  # constraint name -> slice of its rows in the total Jacobian
    wrt: list[str] = field(default_factory=list)
    active_tol: float = 0.0                # the slack threshold used
    residuals: dict = field(default_factory=dict)  # threshold -> residual (automatic choice)

    def multipliers(self, name: str) -> list[tuple[int, str, float]]:
        """(index, bound kind, λ) of every active row of constraint or design variable ``name``."""
        return [(i, k, float(l)) for (n, i, k), l in zip(self.rows, self.lam) if n == name]


def _scalers(meta, size):
    s = meta.get("total_scaler")
    return np.ones(size) if s is None else np.broadcast_to(np.asarray(s, float), (size,)).copy()


def _bounds(meta, size):
    lo, up, eq = meta.get("lower"), meta.get("upper"), meta.get("equals")

    def arr(v):
        return None if v is None else np.broadcast_to(np.asarray(v, float), (size,)).copy()

    return arr(lo), arr(up), arr(eq)


def _active_rows(value, lo, up, eq, scaler, tol):
    """[(index, kind, scaled slack)] of the rows within ``tol`` of a bound (equality rows always, slack 0)."""
    out = []
    if eq is not None:
        return [(i, "eq", 0.0) for i in range(value.size)]
    for i in range(value.size):
        su = abs(value[i] - up[i]) * abs(scaler[i]) if up is not None and up[i] < 1e29 else np.inf
        sl = abs(value[i] - lo[i]) * abs(scaler[i]) if lo is not None and lo[i] > -1e29 else np.inf
        if min(su, sl) <= tol:
            out.append((i, "upper", su) if su <= sl else (i, "lower", sl))
    return out


#: slack thresholds tried by the automatic active set (``active_tol=None``)
AUTO_TOLS = (1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4)


def kkt_multipliers(prob, active_tol: float | None = None) -> KKT:
    """The active set and its multipliers at the problem's current point (a solved optimum).

    Rows are active when their scaled slack (driver ref/scaler) is ≤ a threshold: ``active_tol``,
    or (None) the tightest of :data:`AUTO_TOLS` whose stationarity residual is within 10× of the
    least over all of them. A fixed threshold does not fit every mission: on Delta III the
    mass-state bounds (Eqs 4.75-4.78) sit 1 kg = 1e-5 scaled off a fixed-duration burn's end mass
    (at 1e-5 they counted as active and the structural-mass sensitivity was −0.011 instead of the
    re-optimizations' 0.139), while on Vega PEO the eccentricity polygon's active rows (e = e_max)
    have slacks above 1e-7 (at 1e-7 the residual was 1.7e-2 and the AVUM Isp sensitivity 0.18
    instead of 2.0 kg/s). Extra rows that are not needed do not lower the residual, so the
    tightest threshold that reaches the least residual leaves them out. λ solves the
    least-squares stationarity system in the driver's scaling (dense ``lstsq``: these problems
    have a few thousand variables), then is converted to physical units.
    """
    driver = prob.driver
    obj_name = next(iter(driver._objs))
    cons = list(driver._cons)
    dvs = list(driver._designvars)
    prob.run_model()
    of = [obj_name] + cons
    J = prob.compute_totals(of=of, wrt=dvs, driver_scaling=False, return_format="array")
    J = np.atleast_2d(J)
    n = J.shape[1]
    obj_meta = driver._objs[obj_name]
    f_scale = float(_scalers(obj_meta, 1)[0])
    grad = J[0].copy()
    # design-variable layout and scaling
    x_scale, x_val, dv_slices, k = np.ones(n), np.zeros(n), {}, 0
    dv_values = driver.get_design_var_values(driver_scaling=False)
    for name in dvs:
        size = driver._designvars[name]["size"]
        dv_slices[name] = slice(k, k + size)
        x_scale[k:k + size] = _scalers(driver._designvars[name], size)
        x_val[k:k + size] = np.asarray(dv_values[name], float).ravel()
        k += size
    con_values = driver.get_constraint_values(driver_scaling=False)
    # candidate rows: every equality, and every inequality row / design variable within the
    # loosest threshold of a bound, with its scaled slack
    loosest = max(AUTO_TOLS) if active_tol is None else active_tol
    cand, con_index = [], {}   # (name, index, kind, slack_s, Jacobian row, scaler, group)
    r = 1
    for name in cons:
        meta = driver._cons[name]
        size = meta["size"]
        con_index[name] = slice(r, r + size)
        value = np.asarray(con_values[name], float).ravel()
        sc = _scalers(meta, size)
        lo, up, eq = _bounds(meta, size)
        for i, kind, slack in _active_rows(value, lo, up, eq, sc, loosest):
            cand.append((name, i, kind, slack, J[r + i], sc[i], "equality" if kind == "eq" else "inequality"))
        r += size
    for name in dvs:
        meta = driver._designvars[name]
        sl = dv_slices[name]
        size = sl.stop - sl.start
        lo, up, _ = _bounds(meta, size)
        for i, kind, slack in _active_rows(x_val[sl], lo, up, None, x_scale[sl], loosest):
            e = np.zeros(n)
            e[sl.start + i] = 1.0
            cand.append((name, i, kind, slack, e, x_scale[sl.start + i], "bound"))
    g_s = f_scale * grad / x_scale

    def solve_with(tol):
        sel = [c for c in cand if c[3] <= tol]
        A = np.array([c[4] for c in sel]) if sel else np.zeros((0, n))
        cs = np.array([c[5] for c in sel])
        # scaled system: ∇J_s = (f_s/x_s) ∇J,  A_s = diag(c_s) A diag(1/x_s);  λ = c_s λ_s / f_s
        A_s = (cs[:, None] * A) / x_scale[None, :]
        lam_s, *_ = np.linalg.lstsq(A_s.T, g_s, rcond=None)
        res = float(np.max(np.abs(g_s - A_s.T @ lam_s)) / max(np.max(np.abs(g_s)), 1e-300))
        return sel, cs, lam_s, res

    if active_tol is None:  # the tightest threshold whose residual is within 10x of the least one
        trials = {t: solve_with(t) for t in sorted(AUTO_TOLS)}
        best = min(v[3] for v in trials.values())
        tol = next(t for t, v in trials.items() if v[3] <= 10.0 * best)
        residuals = {f"{t:.0e}": v[3] for t, v in trials.items()}
        sel, cs, lam_s, res = trials[tol]
    else:
        tol = active_tol
        sel, cs, lam_s, res = solve_with(tol)
        residuals = {f"{tol:.0e}": res}
    rows = [(c[0], c[1], c[2]) for c in sel]
    n_active = {"equality": 0, "inequality": 0, "bound": 0}
    for c in sel:
        n_active[c[6]] += 1
    lam = cs * lam_s / f_scale
    # KKT sign: for J maximised (f_scale < 0) λ_upper ≥ 0 and λ_lower ≤ 0, the reverse for a minimised J
    maximised = f_scale < 0
    tiny = 1e-4 * (np.max(np.abs(lam_s)) if lam_s.size else 0.0)
    viol = sum(1 for (_, _, kind), l in zip(rows, lam_s) if kind != "eq"
               and (1.0 if kind == "upper" else -1.0) * (1.0 if maximised else -1.0) * l < -tiny)
    j_opt = float(np.asarray(driver.get_objective_values(driver_scaling=False)[obj_name]).ravel()[0])
    return KKT(obj_name, j_opt, grad, rows, lam, res, n_active, viol, of, con_index, dvs, tol, residuals)


def driver_multipliers(prob, kkt: KKT) -> dict:
    """{constraint: [our Σλ, the driver's Σλ]} over the active rows of every constraint that is not
    a collocation/continuity defect, when the driver reports its own multipliers (lvmdo's
    IpoptDriver: ``result.multipliers``, L = f_s + λᵀg_s in the driver's scaling): a check of the
    least-squares solve, not used by it."""
    mult = getattr(getattr(prob.driver, "result", None), "multipliers", None) or {}
    f_scale = float(_scalers(prob.driver._objs[kkt.objective], 1)[0])
    out = {}
    for name, meta in prob.driver._cons.items():
        if name not in mult or "defect" in name or "linkages" in name:
            continue
        rows = kkt.multipliers(name)
        if not rows:
            continue
        sc = _scalers(meta, meta["size"])
        theirs = sum(-float(np.ravel(mult[name])[i]) * sc[i] / f_scale for i, _, _ in rows)
        out[name] = [float(sum(l for _, _, l in rows)), theirs]
    return out


def parameter_sensitivities(prob, kkt: KKT, inputs: list[tuple[str, int | None]]) -> dict:
    """``dJ*/dp = ∂J/∂p − λᵀ ∂cₐ/∂p`` for each model input ``(name, index)`` (index None: a
    scalar input; an int: one entry of a vector, e.g. a fixed initial state) — {(name, index): value}."""
    names = list(dict.fromkeys(n for n, _ in inputs))
    if not names:
        return {}
    idx_of = {n: i for n, i in inputs}
    if any(i is not None for i in idx_of.values()):
        # an entry of a design variable's source outside its indices (a fixed initial state):
        # OpenMDAO's total-Jacobian object with explicit wrt indices (Problem.compute_totals would
        # use the design variable's own indices)

        info = _TotalJacInfo(prob, kkt.of, names, "dict", driver_scaling=False, coloring_info=False,
                             wrt_indices=[None if idx_of[n] is None else [idx_of[n]] for n in names])
        tot = {(o, w): v for o, row in info.compute_totals().items() for w, v in row.items()}
    else:
        tot = prob.compute_totals(of=kkt.of, wrt=names, driver_scaling=False)
    out = {}
    for name, idx in inputs:
        blocks = [np.atleast_2d(tot[(o, name)]) for o in kkt.of]
        col = 0
        d_obj = float(blocks[0][0, col])
        d_con = {o: b[:, col] for o, b in zip(kkt.of[1:], blocks[1:])}
        corr = sum(lam * d_con[n][i] for (n, i, _), lam in zip(kkt.rows, kkt.lam) if n in d_con)
        out[(name, idx)] = d_obj - float(corr)
    return out


# --------------------------------------------------------------------------- named quantities
@dataclass
class Sensitivity:
    """dJ*/dθ of one named quantity θ, with its terms."""

    name: str
    unit: str
    value: float                   # θ at the optimum (physical)
    derivative: float              # dJ*/dθ
    terms: list[dict] = field(default_factory=list)
    description: str = ""

    def as_dict(self) -> dict:
        return {"name": self.name, "unit": self.unit, "value": self.value, "derivative": self.derivative,
                "description": self.description, "terms": self.terms}


def _phase_plans(tp):
    return dict(zip(tp.phase_names, tp.plan.phases))


def _isp_phases(study, tp, ref: ParamRef) -> list[str]:
    """Phases whose ``isp`` parameter θ moves one for one: the phase, or those where the stage burns alone."""
    if ref.arg in tp.phase_names:
        return [ref.arg]
    names = [p.name for p in study.phases if set(p.burn) == {ref.arg}]
    mixed = [p.name for p in study.phases if ref.arg in p.burn and set(p.burn) != {ref.arg}]
    if mixed:
        raise StudyError("sensitivity.parameters", f"'{ref.name}': stage {ref.arg} burns with other stages in "
                         f"{', '.join(mixed)}", ", ".join(f"isp:{n}" for n in names + mixed))
    return names


def _bound_terms(kkt: KKT, con: str, d_upper: float, d_lower: float, d_eq: float | None = None) -> list[dict]:
    """Σ λ_i ∂b_i/∂θ over the active rows of ``con``: ∂b/∂θ of its upper, lower (or equality) bound."""
    total, n = 0.0, 0
    for i, kind, lam in kkt.multipliers(con):
        db = {"upper": d_upper, "lower": d_lower, "eq": d_upper if d_eq is None else d_eq}[kind]
        total += lam * db
        n += 1
    return [{"kind": "bound", "name": con, "active_rows": n, "value": total}]


def _path_con(phase: str, output: str) -> str:
    return f"traj.{phase}.timeseries.{output}"


def _fairing_heat_con(study, tp, kkt: KKT) -> str:
    k = next(k for k, ph in enumerate(study.phases) if ph.jettison_fairing)
    if k == len(study.phases) - 1:
        name = next((c for c in kkt.of if c.startswith(f"traj.{study.phases[k].name}.") and "heat_flux" in c), None)
    else:
        name = _path_con(study.phases[k + 1].name, "heat_flux")
    if name not in kkt.con_index:
        raise KeyError(f"fairing heat-flux constraint not found ({name})")
    return name


def _has_var(prob, name: str) -> bool:
    try:
        prob.get_val(name)
    except (KeyError, RuntimeError):
        return False
    return True


def structural_mass_inputs(study, tp, stage_name: str) -> tuple[list, list]:
    """Where one unit's structural mass enters the built problem: model inputs ``(name, index,
    ∂input/∂m_s)`` and equality bounds of linkage constraints ``(name, ∂drop/∂m_s)``."""
    stage = next(s for s in study.vehicle.stages if s.name == stage_name)
    prob = tp.prob
    inputs, bounds = [], []
    first = tp.phase_names[0]
    if tp.settings.get("payload_free"):
        inputs.append(("liftoff.m_vehicle", None, float(stage.count)))
    else:  # fixed lift-off mass: the first node of the first phase's mass state
        inputs.append((f"traj.phases.{first}.indep_states.states:m", 0, float(stage.count)))
    dropped = 0
    for k, spec in enumerate(study.phases[:-1]):
        n = spec.jettison.get(stage_name, 0)
        dropped += n
        if n:
            bounds.append((f"traj.linkages.{spec.name}:m_final|{study.phases[k + 1].name}:m_initial", float(n)))
    attached = stage.count - dropped - study.phases[-1].jettison.get(stage_name, 0)
    if attached and _has_var(prob, "remaining.m_dry"):
        inputs.append(("remaining.m_dry", None, float(attached)))
    budget = study.vehicle.budget
    if budget is not None and budget.stage == stage_name and _has_var(prob, "budget.m_dry"):
        inputs.append(("budget.m_dry", None, 1.0))
    return inputs, bounds


def named_sensitivity(study, tp, kkt: KKT, ref: ParamRef) -> Sensitivity:
    """dJ*/dθ of one vocabulary quantity at the optimum of ``tp`` (its terms listed)."""
    prob = tp.prob
    unit, desc = VOCABULARY[ref.kind][1], VOCABULARY[ref.kind][2]
    terms = []
    if ref.kind in ("isp", "cd_scale", "structural_mass"):
        bound_part = []
        if ref.kind == "isp":
            phases = _isp_phases(study, tp, ref)
            inputs = [(f"traj.{p}.parameters:isp", None, 1.0) for p in phases]
            value = float(prob.get_val(inputs[0][0], units="s")[0])
            plans = _phase_plans(tp)
            if any(plans[p].duration is not None for p in phases):
                desc += ("; a fixed-duration burn: the propellant a higher Isp saves stays on board as dead "
                         "mass (for a solid motor this is not the Isp of a motor with the same propellant load)")
        elif ref.kind == "cd_scale":  # C_D·S_ref scaled by k at k = 1: dJ/dk = Σ S_ref ∂J*/∂S_ref
            inputs = [(f"traj.{p}.parameters:s_ref", None, float(prob.get_val(f"traj.{p}.parameters:s_ref")[0]))
                      for p, spec in zip(tp.phase_names, study.phases) if spec.aero]
            value = 1.0
        else:
            inputs, bound_part = structural_mass_inputs(study, tp, ref.arg)
            value = float(next(s for s in study.vehicle.stages if s.name == ref.arg).structural_mass)
        d = parameter_sensitivities(prob, kkt, [(n, i) for n, i, _ in inputs])
        for n, i, f in inputs:
            terms.append({"kind": "input", "name": n if i is None else f"{n}[{i}]", "factor": f,
                          "value": f * d[(n, i)]})
        for con, f in bound_part:
            terms += [dict(t, factor=f) for t in _bound_terms(kkt, con, f, f)]
    elif ref.kind in ("q_max", "axial_accel_max") or (ref.kind == "heat_flux_max" and ref.arg):
        output = {"q_max": "q", "axial_accel_max": "axial_accel", "heat_flux_max": "heat_flux"}[ref.kind]
        spec = next(p for p in study.phases if p.name == ref.arg)
        value = float(getattr(spec.constraints, ref.kind))
        terms = _bound_terms(kkt, _path_con(ref.arg, output), 1.0, 0.0)
    elif ref.kind == "heat_flux_max":
        value = float(study.vehicle.fairing_heat_flux_max)
        terms = _bound_terms(kkt, _fairing_heat_con(study, tp, kkt), 1.0, 0.0)
    elif ref.kind in ("alpha_max", "q_alpha_max"):  # polygon bound ±limit·cos(π/sides) (on sin α_max)
        spec = next(p for p in study.phases if p.name == ref.arg)
        value = float(getattr(spec.constraints, ref.kind))
        db = AlphaPolygonComp.bound(math.cos(value) if ref.kind == "alpha_max" else 1.0)
        out = "alpha_proj" if ref.kind == "alpha_max" else "q_alpha_proj"
        terms = _bound_terms(kkt, _path_con(ref.arg, out), db, -db)
    elif ref.kind in ("target.a", "target.altitude", "target.a_tolerance"):
        t = study.target
        if ref.kind == "target.a_tolerance":
            value = float(t.a_tolerance)
            terms = _bound_terms(kkt, "orbit.a", 1.0, -1.0)
        else:
            value = float(t.a if ref.kind == "target.a" else _target_altitude(t))
            e = t.e if (t.e is not None and t.perigee_altitude is None) else 0.0
            f = 1.0 + e if t.perigee_altitude is None else 1.0  # ∂(target apoapsis)/∂θ
            last = study.phases[-1].orbit
            if last is None:
                for con in ("orbit.a", "orbit.r_p", "orbit.r_a", "orbit_apsides.r_poly"):  # bounds move 1:1
                    if con in kkt.con_index:
                        terms += _bound_terms(kkt, con, 1.0, 1.0)
            elif last.apogee_at_target:  # flown to its transfer orbit: only the apogee is the target's,
                terms += _bound_terms(kkt, "orbit.r_a", f, f)  # the perigee bound is the orbit's own
            for k, spec in enumerate(study.phases[:-1]):  # transfer orbit whose apogee is the target's
                if spec.orbit is not None and spec.orbit.apogee_at_target:
                    terms += _bound_terms(kkt, f"orbit_{spec.name}.r_a", f, f)
    else:  # pragma: no cover - parse_parameter rejects it
        raise ValueError(ref.kind)
    return Sensitivity(ref.name, unit, value, float(sum(t["value"] for t in terms)), terms, desc)


def _target_altitude(target) -> float:
    if target.perigee_altitude is not None:
        return 0.5 * (target.perigee_altitude + target.apogee_altitude)
    return target.a - R_EQUATOR


# --------------------------------------------------------------------------- perturbed studies (FD checks)
def perturbed_study(study, ref: ParamRef, delta: float):
    """The study with θ moved by ``delta`` (a validated-structure copy), or None when θ is a model
    parameter set on the built problem (:func:`apply_model_perturbation`)."""
    if ref.kind in ("isp", "cd_scale"):
        return study
    if ref.kind == "structural_mass":
        stages = [s.model_copy(update={"structural_mass": s.structural_mass + delta}) if s.name == ref.arg else s
                  for s in study.vehicle.stages]
        return study.model_copy(update={"vehicle": study.vehicle.model_copy(update={"stages": stages})})
    if ref.kind == "heat_flux_max" and ref.arg is None:
        v = study.vehicle
        return study.model_copy(update={"vehicle": v.model_copy(update={"fairing_heat_flux_max":
                                                                       v.fairing_heat_flux_max + delta})})
    if ref.kind in ("q_max", "axial_accel_max", "heat_flux_max", "alpha_max", "q_alpha_max"):
        phases = [p.model_copy(update={"constraints": p.constraints.model_copy(
            update={ref.kind: getattr(p.constraints, ref.kind) + delta})}) if p.name == ref.arg else p
            for p in study.phases]
        return study.model_copy(update={"phases": phases})
    t = study.target
    if ref.kind == "target.a":
        return study.model_copy(update={"target": t.model_copy(update={"a": t.a + delta})})
    if ref.kind == "target.a_tolerance":
        return study.model_copy(update={"target": t.model_copy(update={"a_tolerance": t.a_tolerance + delta})})
    if ref.kind == "target.altitude":
        if t.perigee_altitude is not None:
            upd = {"perigee_altitude": t.perigee_altitude + delta, "apogee_altitude": t.apogee_altitude + delta}
        else:
            upd = {"a": t.a + delta}
        return study.model_copy(update={"target": t.model_copy(update=upd)})
    raise ValueError(ref.kind)


def apply_model_perturbation(study, tp, ref: ParamRef, delta: float) -> None:
    """Set a model-parameter θ + delta on a built problem (isp, cd_scale); no-op for the others."""
    prob = tp.prob
    if ref.kind == "isp":
        for p in _isp_phases(study, tp, ref):
            name = f"traj.{p}.parameters:isp"
            prob.set_val(name, prob.get_val(name, units="s") + delta, units="s")
    elif ref.kind == "cd_scale":
        for p, spec in zip(tp.phase_names, study.phases):
            if spec.aero:
                name = f"traj.{p}.parameters:s_ref"
                prob.set_val(name, prob.get_val(name) * (1.0 + delta))


def default_step(study, ref: ParamRef, value: float) -> float:
    """Central-difference step for θ: 0.1 % of |θ| (1e-3 for cd_scale), at least a small absolute."""
    unit = {**VOCABULARY, **DESIGN_VOCABULARY}[ref.kind][1]
    floor = {"m": 100.0, "kg": 1.0, "s": 0.01, "rad": 1e-4}.get(unit, 1e-6)
    if ref.kind in ("target.a", "target.altitude"):
        return 1000.0  # 1 km: the orbit constraints are met to ~1e-6 relative
    return max(1e-3 * abs(value), floor)
