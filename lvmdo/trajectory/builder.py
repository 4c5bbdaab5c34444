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
from dataclasses import dataclass, field

import dymos as dm
import numpy as np
import openmdao.api as om

from lvmdo.constants import MU_EARTH, R_EQUATOR
from lvmdo.earth.frames import launch_state
from lvmdo.orbits.components import OrbitElementsComp
from lvmdo.trajectory.phases import PhaseSettings, make_phase
from lvmdo.trajectory.targets import target_elements, terminal_constraints
from lvmdo.vehicle.sequence import FlightPlan, flight_plan


@dataclass
class TrajectoryProblem:
    """The built problem and what the guess, post-processing and reports need to know."""

    prob: om.Problem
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


def reference_area(aero) -> float:
    if aero.reference_area is not None:
        return aero.reference_area
    if aero.diameter is not None:
        return math.pi * aero.diameter**2 / 4.0
    return 1.0


def phase_settings(study, phase_spec, plan: FlightPlan) -> PhaseSettings:
    env = study.environment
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
        mass_ref=10.0 ** math.floor(math.log10(plan.lift_off_mass)),
        cd=study.aero.cd,
        s_ref=reference_area(study.aero),
    )


def objective_ref(plan: FlightPlan) -> float:
    """Scale of the final mass: the power of ten nearest the lowest possible final mass.

    Measured on Delta III (IPOPT, limited-memory Hessian): ref 1e4 (final mass ~7.5 t) took 67
    iterations, ref 1e5 (the lift-off mass scale) 179-213.
    """
    m_low = plan.mass_bounds()[-1][1]
    return 10.0 ** round(math.log10(max(m_low, 1.0)))


def _speed_bound(study) -> float:
    """Component bound on v (Eq 4.76 uses 10 km/s); widened to 1.2× the target perigee speed."""
    a, e, *_ = target_elements(study.target)
    v_p = math.sqrt(MU_EARTH * (2.0 / (a * (1 - e)) - 1.0 / a))
    return max(10.0e3, 1.2 * v_p)


def build_trajectory_problem(study, driver=None) -> TrajectoryProblem:
    """Build (and set up) the problem; values are set by :mod:`lvmdo.trajectory.guess`."""
    plan = flight_plan(study.vehicle, study.phases)
    launch = study.launch
    r0, v0 = launch_state(launch.latitude, launch.longitude, launch.altitude, site_def=launch.site_definition)
    traj = dm.Trajectory()
    names = []
    mass_bounds = plan.mass_bounds()
    for k, (spec, ph_plan) in enumerate(zip(study.phases, plan.phases)):
        m_start, m_end = mass_bounds[k]
        settings = phase_settings(study, spec, plan)
        phase = make_phase(ph_plan, settings, first=(k == 0), aero=spec.aero,
                           m_bounds=(max(m_end - 1.0, 1.0), m_start + 1.0))
        traj.add_phase(spec.name, phase)
        names.append(spec.name)
    vbound = _speed_bound(study)
    for name in names:
        phase = traj.phases._get_subsystem(name)
        phase.state_options["v"]["lower"], phase.state_options["v"]["upper"] = -vbound, vbound
    if len(names) > 1:
        traj.link_phases(names, vars=["time", "r", "v"])
        mref = phase_settings(study, study.phases[0], plan).mass_ref
        for k in range(len(names) - 1):
            traj.add_linkage_constraint(names[k], names[k + 1], "m", "m", loc_a="final", loc_b="initial",
                                        equals=plan.phases[k].drop_mass, units="kg", ref=mref)
    model = om.Group()
    model.add_subsystem("traj", traj)
    model.add_subsystem("orbit", OrbitElementsComp(num_nodes=1))
    last = names[-1]
    model.connect(f"traj.{last}.timeseries.r", "orbit.r", src_indices=om.slicer[-1:, :])
    model.connect(f"traj.{last}.timeseries.v", "orbit.v", src_indices=om.slicer[-1:, :])
    constraints = terminal_constraints(study.target)
    for c in constraints:
        kw = {k: v for k, v in c.items() if k != "name"}
        model.add_constraint(f"orbit.{c['name']}", **kw)
    last_phase = traj.phases._get_subsystem(last)
    last_phase.add_objective("m", loc="final", ref=-objective_ref(plan))
    prob = om.Problem(model, name=study.study.name, reports=None)
    if driver is not None:
        prob.driver = driver
    prob.setup(force_alloc_complex=False)
    return TrajectoryProblem(prob, traj, plan, names, np.asarray(r0), np.asarray(v0),
                             settings={}, constraints=constraints)
