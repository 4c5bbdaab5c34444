"""Study → OpenMDAO problem: a Dymos trajectory of Radau phases plus the terminal-orbit group.

Data flow::

    FlightPlan (per-phase thrust, ṁ, drops)  ──►  dm.Trajectory  (phases from factories,
    launch state (Eqs 4.27–4.28, 4.59–4.60)        time/r/v continuity Eqs 4.67–4.69,
                                                   mass drops Eqs 4.70–4.72)
                                                        │ final r, v of the last phase
                                                        ▼
                                                   orbit: OrbitElementsComp → constraints
objective: max final mass (Eq 4.73)
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace

import dymos as dm
import numpy as np
import openmdao.api as om

from lvmdo.aero.cd_table import AERO_DIR, load_cd_table
from lvmdo.constants import G0, MU_EARTH, R_EQUATOR
from lvmdo.earth.frames import launch_state
from lvmdo.mass.budget import UpperStageBudgetComp, lower_stage_dv, upper_stage_budget
from lvmdo.mass.phase_terms import PhaseMassTermsComp
from lvmdo.orbits.components import ApsisPolygonComp, EccentricityPolygonComp, FlightPathSineComp, OrbitElementsComp
from lvmdo.propulsion.motor_catalog import resolve_component
from lvmdo.trajectory.dynamics import altitude_model, nrlmsis_table, wind_toward
from lvmdo.trajectory.heat_load import add_heat_load
from lvmdo.trajectory.phases import PhaseSettings, add_unique_path_constraint, make_phase
from lvmdo.trajectory.targets import (
    phase_orbit_constraints,
    plane_constraints,
    target_elements,
    terminal_constraints,
    transfer_radii,
)
from lvmdo.upstream import SpeedupsProblem
from lvmdo.vehicle.sequence import FlightPlan, flight_plan

# the problems are set up in forward mode (colored: 17-18 solves, against ~210 in reverse); before
# the coloring exists OpenMDAO counts the design variables and warns whenever they outnumber the
# constraints (Delta III: 1225 > 1102), which says nothing about a colored forward Jacobian
warnings.filterwarnings("ignore", message="Inefficient choice of derivative mode", category=om.DerivativesWarning)


@dataclass
class TrajectoryProblem:
    """The built problem and what the guess, post-processing and reports need to know
    (``prob`` None: a group of :func:`build_trajectory_group` not yet in a set-up problem)."""

    prob: om.Problem | None
    traj: dm.Trajectory
    plan: FlightPlan
    phase_names: list[str]
    r0: np.ndarray
    v0: np.ndarray
    settings: dict
    constraints: list[dict] = field(default_factory=list)

    @property
    def last(self) -> str:
        return self.phase_names[-1]

    def phase(self, name: str) -> dm.Phase:
        return self.traj.phases._get_subsystem(name)

    def payload_mass(self) -> float:
        """The payload: the design variable with ``max_payload``, else the study's value."""
        if self.settings.get("payload_free"):
            return float(self.prob.get_val("payload.m_payload", units="kg")[0])
        return self.plan.payload_mass

    def lift_off_mass(self) -> float:
        return self.plan.vehicle_mass + self.payload_mass()


def reference_area(aero) -> float:
    if aero.reference_area is not None:
        return aero.reference_area
    if aero.diameter is not None:
        return math.pi * aero.diameter**2 / 4.0
    return 1.0


def phase_aero(study, phase_spec):
    """(cd, s_ref, CdTable or None) of a phase: its C_D(Mach) file, else the study's [aero]; S_ref
    times ``[aero] cd_scale`` (the drag C_D S_ref is what it scales)."""
    k = study.aero.cd_scale  # drag C_D S_ref times it: on S_ref, as lvmdo sens's cd_scale
    if phase_spec.cd_table is not None:
        table = load_cd_table(str(resolve_component(phase_spec.cd_table, AERO_DIR)))
        s_ref = phase_spec.reference_area if phase_spec.reference_area is not None else table.s_ref
        return 0.0, k * s_ref, table
    return study.aero.cd, k * reference_area(study.aero), None


def atmosphere_table(study):
    if study.environment.atmosphere != "nrlmsis":
        return None

    return nrlmsis_table(study.environment, study.launch)


def payload_is_free(study) -> bool:
    return study.objective.kind == "max_payload"


def payload_bounds(study) -> tuple[float, float]:
    """Eq 4.89: m_pl = PLSF × estimate with PLSF in ``objective.plsf_bounds``."""
    lo, hi = study.objective.plsf_bounds[:2]
    return lo * study.vehicle.payload_mass, hi * study.vehicle.payload_mass


def mass_ref(plan: FlightPlan) -> float:
    """Scale of masses in the NLP (state m, linkage drops, lift-off): the lift-off mass's power of ten."""
    return 10.0 ** math.floor(math.log10(plan.lift_off_mass))


def phase_settings(study, phase_spec, plan: FlightPlan) -> PhaseSettings:
    env = study.environment
    cd, s_ref, table = phase_aero(study, phase_spec)
    return PhaseSettings(
        segments=phase_spec.segments,
        order=phase_spec.order,
        atmosphere=env.atmosphere,
        gravity=env.gravity,
        aero=phase_spec.aero,
        rho0=env.rho0,
        scale_height=env.scale_height,
        thrust_model="pressure_corrected" if any(p.exit_area > 0 for p in plan.phases) else "vacuum_fixed",
        earth_radius=R_EQUATOR,
        mass_ref=mass_ref(plan),
        cd=cd,
        s_ref=s_ref,
        cd_table=table,
        atmosphere_table=atmosphere_table(study),
        mass_input_initial=payload_is_free(study),
        constraints=phase_spec.constraints,
        altitude=altitude_model(study),
        density_scale=env.density_scale,
        wind_speed=env.wind_speed,
        wind_toward=wind_toward(env),
    )


def objective_ref(plan: FlightPlan) -> float:
    """Scale of the final mass: the power of ten nearest the lowest possible final mass.

    Measured on Delta III (IPOPT, limited-memory Hessian): ref 1e4 (final mass ~7.5 t) took 67
    iterations, ref 1e5 (the lift-off mass scale) 179-213.
    """
    m_low = plan.mass_bounds()[-1][1]
    return 10.0 ** round(math.log10(max(m_low, 1.0)))


def payload_objective_ref(study) -> float:
    """Scale of the payload objective: ten times the estimate's power of ten (1e4 kg for Vega).

    Measured on Vega LETO with all path constraints: at 1e3 kg the multipliers of the P80 position
    defects reach ~470 and IPOPT's dual infeasibility stalls at 1e-5..1e-4 (500 iterations, not
    converged); at 1e4 kg they are ~47 and the solve is optimal in 151 iterations (2055.5 kg), on
    P80 meshes of 8-14 segments too (scales 5e3-2e4 all converge).
    """
    return 10.0 ** (round(math.log10(study.vehicle.payload_mass)) + 1)


def _speed_bound(study) -> float:
    """Component bound on v (Eq 4.76 uses 10 km/s); widened to 1.2× the target perigee speed."""
    a, e, *_ = target_elements(study.target)
    v_p = math.sqrt(MU_EARTH * (2.0 / (a * (1 - e)) - 1.0 / a))
    return max(10.0e3, 1.2 * v_p)


def _mass_state_bounds(study, plan: FlightPlan) -> list[tuple[float, float]]:
    if not payload_is_free(study):
        return [(max(m_end - 1.0, 1.0), m_start + 1.0) for m_start, m_end in plan.mass_bounds()]
    lo, hi = payload_bounds(study)
    low, high = plan.mass_bounds(lo), plan.mass_bounds(hi)
    return [(max(l[1] - 1.0, 1.0), h[0] + 1.0) for l, h in zip(low, high)]


def _add_orbit(model, traj_path_phase: str, name: str):
    model.add_subsystem(name, OrbitElementsComp(num_nodes=1))
    model.connect(f"traj.{traj_path_phase}.timeseries.r", f"{name}.r", src_indices=om.slicer[-1:, :])
    model.connect(f"traj.{traj_path_phase}.timeseries.v", f"{name}.v", src_indices=om.slicer[-1:, :])


#: which component of the terminal-orbit group carries each constrained output
_CONSTRAINT_COMPS = {"orbit": ("a", "e", "inc", "raan", "argp", "r_p", "r_a"),
                     "orbit_shape": ("e_proj",), "orbit_apsides": ("r_poly",)}


def _add_polygon_shape(model, last: str, constraints):
    """A near-circular target's e ≤ e_max (Eq 4.102) or r_p, r_a ± tol through the inscribed
    polygon of :class:`~lvmdo.orbits.components.EccentricityPolygonComp` (smooth at e = 0)."""
    names = {c["name"] for c in constraints}
    if not names & {"e_proj", "r_poly"}:
        return
    model.add_subsystem("orbit_shape", EccentricityPolygonComp(num_nodes=1))
    for x in ("r", "v"):
        model.connect(f"traj.{last}.timeseries.{x}", f"orbit_shape.{x}", src_indices=om.slicer[-1:, :])
    if "r_poly" in names:
        model.add_subsystem("orbit_apsides", ApsisPolygonComp(num_nodes=1))
        model.connect("orbit.a", "orbit_apsides.a")
        model.connect("orbit_shape.e_proj", "orbit_apsides.e_proj")


def _add_constraints(model, comp: str, constraints):
    for c in constraints:
        kw = {k: v for k, v in c.items() if k != "name"}
        model.add_constraint(f"{comp}.{c['name']}", **kw)


def _connect_mass(model, phase: str, target: str, loc: int):
    model.connect(f"traj.{phase}.timeseries.m", target, src_indices=[loc])


def _add_payload(model, study, plan: FlightPlan, first: str):
    """Payload design variable (Eq 4.89) and the lift-off mass constraint m(0) = m_pl + vehicle."""
    lo, hi = payload_bounds(study)
    ivc = model.add_subsystem("payload", om.IndepVarComp())
    ivc.add_output("m_payload", val=study.vehicle.payload_mass, units="kg")
    model.add_design_var("payload.m_payload", lower=lo, upper=hi, ref=study.vehicle.payload_mass)
    model.add_subsystem("liftoff", om.ExecComp("c = m_init - m_payload - m_vehicle", c={"units": "kg"},
                                               m_init={"units": "kg"}, m_payload={"units": "kg"},
                                               m_vehicle={"units": "kg", "val": plan.vehicle_mass}))
    model.connect("payload.m_payload", "liftoff.m_payload")
    _connect_mass(model, first, "liftoff.m_init", 0)
    model.add_constraint("liftoff.c", equals=0.0, ref=mass_ref(plan))


def circularisation_fraction(study) -> float:
    """Propellant fraction k of the circularisation burn at the transfer orbit's apogee, Eqs A.14–A.15:
    ΔV_CB = √(μ/r_circ) − √(μ(2/r_a,TO − 1/a_TO)), m_p,CB = m0 (1 − exp(−ΔV_CB / (Isp g0))) = k m0.

    The transfer orbit is the last phase's ``orbit`` (apogee, perigee or its minimum: the largest
    ΔV the perigee bound allows) and r_circ the target's apoapsis radius; the Isp is the budgeted
    upper stage's. Used by the first step of ``transfer_first`` (Sec 4.3.5), where the burn is not
    flown and its propellant is held back (:func:`_add_remaining`).
    """
    a, e, *_ = target_elements(study.target)
    r_circ = a * (1 + e)
    r_p, r_a = transfer_radii(study.phases[-1].orbit, study.target)
    a_to = 0.5 * (r_p + r_a)
    dv = math.sqrt(MU_EARTH / r_circ) - math.sqrt(MU_EARTH * (2.0 / r_a - 1.0 / a_to))
    return -math.expm1(-max(dv, 0.0) / (budget_stage(study).isp * G0))


def budget_stage(study):
    """The stage spec of the budgeted upper stage (``[vehicle.budget] stage``)."""
    return next(s for s in study.vehicle.stages if s.name == study.vehicle.budget.stage)


def transfer_reserve(study, plan: FlightPlan) -> float:
    """Upper-stage propellant the first step of ``transfer_first`` keeps for after the transfer
    orbit, besides the circularisation (kg): unusable, trajectory corrections and deorbit from
    the target orbit (Eqs 4.10–4.14), evaluated at the payload estimate with the lower stages'
    ideal ΔV at their longest burns (Eq 4.10)."""
    spec = study.vehicle.budget
    stage = budget_stage(study)
    first_upper = next(k for k, ph in enumerate(plan.phases) if spec.stage in ph.burn)
    lower = [(ph.isp, m0 / m1) for ph, (m0, m1) in zip(plan.phases[:first_upper], plan.mass_bounds()[:first_upper])
             if not ph.is_coast]
    a, e, *_ = target_elements(study.target)
    b = upper_stage_budget(a * (1 - e), a * (1 + e), plan.payload_mass,
                           lower_stage_dv([i for i, _ in lower], [r for _, r in lower]),
                           stage.structural_mass, stage.count * stage.propellant_mass, stage.isp,
                           f_unusable=spec.unusable_fraction, f_corrections=spec.corrections_fraction,
                           r_e=R_EQUATOR + spec.entry_altitude, gamma_e=spec.entry_flight_path_angle)
    return float(b["m_unusable"] + b["m_corrections"] + b["m_deorbit"])


def _add_remaining(model, plan: FlightPlan, last: str, reserve: float = 0.0, k: float = 0.0, payload_free=True):
    """Propellant left at the end ≥ 0: (1 − k) m_f − m_pl − dry mass still attached − reserve ≥ 0,
    with k m_f the circularisation propellant of a flight that stops on the transfer orbit."""
    model.add_subsystem("remaining", om.ExecComp("m = (1 - k) * m_f - m_payload - m_dry", m={"units": "kg"},
                                                 m_f={"units": "kg"}, m_payload={"units": "kg"},
                                                 m_dry={"units": "kg", "val": plan.final_dry_mass + reserve},
                                                 k={"val": k}))
    _connect_mass(model, last, "remaining.m_f", -1)
    if payload_free:
        model.connect("payload.m_payload", "remaining.m_payload")
    else:
        model.set_input_defaults("remaining.m_payload", plan.payload_mass, units="kg")
    model.add_constraint("remaining.m", lower=0.0, ref=10.0)


def _add_by_perigee(model, last: str):
    """Step 1 of ``transfer_first`` with ``[solve] transfer_injection = "by_perigee"``: the burn ends
    at or before the transfer orbit's perigee, sin γ_i = r·v / (|r| |v|) ≤ 0 at its end (ref 0.01:
    0.57 deg of inertial flight-path angle)."""
    model.add_subsystem("transfer_end", FlightPathSineComp(num_nodes=1))
    for x in ("r", "v"):
        model.connect(f"traj.{last}.timeseries.{x}", f"transfer_end.{x}", src_indices=om.slicer[-1:, :])
    model.add_constraint("transfer_end.sin_fpa", upper=0.0, ref=1.0e-2)


def _add_budget(model, study, plan: FlightPlan, names: list[str]):
    """Upper-stage propellant budget (Eqs 4.10–4.14, 4.91): margin ≥ 0 on the final orbit."""
    spec = study.vehicle.budget
    stage = budget_stage(study)
    upper = [n for n, ph in zip(names, plan.phases) if spec.stage in ph.burn]
    first_upper = names.index(upper[0])
    lower = [(n, ph.isp) for n, ph in zip(names[:first_upper], plan.phases[:first_upper]) if not ph.is_coast]
    model.add_subsystem("mass_terms", PhaseMassTermsComp(upper=upper, lower=lower))
    for n in dict.fromkeys(upper + [n for n, _ in lower]):
        _connect_mass(model, n, f"mass_terms.m0_{n}", 0)
        _connect_mass(model, n, f"mass_terms.mf_{n}", -1)
    model.add_subsystem("budget", UpperStageBudgetComp(f_unusable=spec.unusable_fraction,
                                                       f_corrections=spec.corrections_fraction,
                                                       h_entry=spec.entry_altitude,
                                                       gamma_entry=spec.entry_flight_path_angle))
    model.connect("mass_terms.dv_lower", "budget.dv_lower")
    model.connect("mass_terms.m_ascent", "budget.m_ascent")
    model.connect("orbit.r_p", "budget.r_p")
    model.connect("orbit.r_a", "budget.r_a")
    if payload_is_free(study):
        model.connect("payload.m_payload", "budget.m_payload")
    else:
        model.set_input_defaults("budget.m_payload", plan.payload_mass, units="kg")
    model.set_input_defaults("budget.m_dry", stage.structural_mass, units="kg")
    model.set_input_defaults("budget.m_load", stage.count * stage.propellant_mass, units="kg")
    model.set_input_defaults("budget.isp", stage.isp, units="s")
    model.add_constraint("budget.margin", lower=0.0, ref=10.0)


def build_trajectory_problem(study, driver=None, extension=None) -> TrajectoryProblem:
    """Build (and set up, forward mode) the problem of :func:`build_trajectory_group`'s group as
    its model; values are set by :mod:`lvmdo.trajectory.guess`."""
    model, tp = build_trajectory_group(study, extension=extension)
    # its solves (final_setup, run_driver, compute_totals) run with lvmdo.upstream's speed-ups of
    # OpenMDAO and Dymos, put in place for each call and restored after it
    prob = SpeedupsProblem(model, name=study.study.name, reports=None)
    if driver is not None:
        prob.driver = driver
    # forward mode: a trajectory NLP has more constraints than variables and its total coloring
    # is forward on every mission (PEO: 18 forward solves either way); in 'auto' mode OpenMDAO
    # also tries a bidirectional and a reverse coloring first (PEO: 4.75 s of coloring -> 0.48 s)
    prob.setup(mode="fwd", force_alloc_complex=False)
    tp.prob = prob
    return tp


def build_trajectory_group(study, extension=None, objective: bool = True) -> tuple[om.Group, TrajectoryProblem]:
    """The trajectory NLP as an om.Group that is *not* set up, and what the guess needs
    (a :class:`TrajectoryProblem` whose ``prob`` is None until the caller sets it).

    The group holds ``traj`` (the dm.Trajectory), ``orbit`` and the other terminal subsystems,
    with the design variables, constraints and, if ``objective``, the objective declared on it
    (max final mass, Eq 4.73; max payload; or the extension's min GLOM); paths inside it are the
    ones :func:`build_trajectory_problem`'s model has (``traj.phases.<phase>...``).

    A last phase with an ``orbit`` (the first step of the ``transfer_first`` strategy,
    :mod:`lvmdo.trajectory.strategy`, or a design flown to its transfer orbit) ends the flight on
    that orbit, in the target's plane (inc, Ω).

    ``extension`` (vehicle design, :class:`lvmdo.design.coupling.DesignCoupling`) turns the
    flight plan's constants into OpenMDAO connections: it may free the first phase's initial mass
    (``first_mass_free``), replace phase plans (``adjust_plan(plan)``: a designed stage's thrust
    knots), widen the mass-state bounds (``mass_bounds(plan)``), re-time phases
    (``configure_phase(k, phase)``), take over the mass drop at some separations
    (``designed_drop(k)``), and add its own subsystems before (``add_pre(model)``) and after
    (``add_post(model, names, plan, objective=...)``) the trajectory, including the objective.
    """
    plan = flight_plan(study.vehicle, study.phases)
    if extension is not None:
        plan = extension.adjust_plan(plan)
    launch = study.launch
    r0, v0 = launch_state(launch.latitude, launch.longitude, launch.altitude, site_def=launch.site_definition)
    traj = dm.Trajectory()
    names = []
    mass_bounds = _mass_state_bounds(study, plan)
    if extension is not None:
        mass_bounds = extension.mass_bounds(plan) or mass_bounds
    fairing_at = next((k for k, ph in enumerate(study.phases) if ph.jettison_fairing), None)
    q_fair = study.vehicle.fairing_heat_flux_max
    for k, (spec, ph_plan) in enumerate(zip(study.phases, plan.phases)):
        settings = phase_settings(study, spec, plan)
        if extension is not None and extension.first_mass_free:
            settings = replace(settings, mass_input_initial=True)
        phase = make_phase(ph_plan, settings, first=(k == 0), aero=spec.aero, m_bounds=mass_bounds[k])
        if extension is not None:
            extension.configure_phase(k, phase)
        if q_fair is not None and fairing_at is not None:
            # Eq 4.80: heat flux ≤ limit at the jettison and through the phase after it, as a path
            # constraint of that phase (its first node is the jettison state; a boundary constraint
            # there as well would duplicate an active constraint and stall IPOPT's dual convergence)
            last_at = fairing_at == len(study.phases) - 1
            if k == fairing_at and last_at:
                phase.add_boundary_constraint("heat_flux", loc="final", upper=q_fair, ref=1.0e3)
            elif k == fairing_at + 1 and spec.constraints.heat_flux_max is None:
                add_unique_path_constraint(phase, "heat_flux", upper=q_fair, ref=1.0e3)
        traj.add_phase(spec.name, phase)
        names.append(spec.name)
    vbound = _speed_bound(study)
    for name in names:
        phase = traj.phases._get_subsystem(name)
        phase.state_options["v"]["lower"], phase.state_options["v"]["upper"] = -vbound, vbound
    if len(names) > 1:
        traj.link_phases(names, vars=["time", "r", "v"])
        for k in range(len(names) - 1):
            if extension is not None and extension.designed_drop(k):
                continue  # m_f − m_0 = the designed dry mass: the extension's constraint
            traj.add_linkage_constraint(names[k], names[k + 1], "m", "m", loc_a="final", loc_b="initial",
                                        equals=plan.phases[k].drop_mass, units="kg", ref=mass_ref(plan))
    model = om.Group()
    if extension is not None:
        extension.add_pre(model)
    model.add_subsystem("traj", traj)
    last = names[-1]
    _add_orbit(model, last, "orbit")
    to_transfer = study.phases[-1].orbit is not None  # step 1 of transfer_first
    if to_transfer:
        constraints = plane_constraints(study.target) + phase_orbit_constraints(study.phases[-1].orbit, study.target)
    else:
        constraints = terminal_constraints(study.target)
    _add_polygon_shape(model, last, constraints)
    for comp, outputs in _CONSTRAINT_COMPS.items():
        _add_constraints(model, comp, [c for c in constraints if c["name"] in outputs])
    for k, spec in enumerate(study.phases[:-1]):
        if spec.orbit is not None:
            _add_orbit(model, spec.name, f"orbit_{spec.name}")
            _add_constraints(model, f"orbit_{spec.name}", phase_orbit_constraints(spec.orbit, study.target))
    last_phase = traj.phases._get_subsystem(last)
    if extension is not None:
        extension.add_post(model, names, plan, objective=objective)
    elif payload_is_free(study):
        _add_payload(model, study, plan, names[0])
        if objective:
            model.add_objective("payload.m_payload", ref=-payload_objective_ref(study))
    elif objective:
        last_phase.add_objective("m", loc="final", ref=-objective_ref(plan))
    if to_transfer:
        # the thesis's first step (Sec 4.3.5): the propellant after the transfer orbit is an estimate
        # (circularisation k m_f, Eqs A.14–A.15; unusable, corrections, deorbit), not the budget
        # component — with it, IPOPT left a feasible 1162 kg point for ever larger infeasibility
        # (Vega PEO, 300 iterations; without it the step converges)
        has_budget = study.vehicle.budget is not None
        _add_remaining(model, plan, last, reserve=transfer_reserve(study, plan) if has_budget else 0.0,
                       k=circularisation_fraction(study) if has_budget else 0.0,
                       payload_free=payload_is_free(study))
        if study.solve.transfer_injection == "by_perigee":
            _add_by_perigee(model, last)
    elif study.vehicle.budget is not None:
        _add_budget(model, study, plan, names)
    elif payload_is_free(study) and plan.phases[-1].duration is None:
        _add_remaining(model, plan, last)
    if study.vehicle.heat_load_max is not None:  # Eq 4.40: Q = ∫ q̇ dt over the aero phases ≤ Q_max
        add_heat_load(model, study, traj, names)
    return model, TrajectoryProblem(None, traj, plan, names, np.asarray(r0), np.asarray(v0),
                                    settings={"payload_free": payload_is_free(study)}, constraints=constraints)
