"""Cross-field checks of a trajectory study's vehicle, phases and target (and of a design study's
trajectory): timeline, propellant, orbit energy. They read the vehicle description
(:mod:`lvmdo.vehicle`), which a staging study does not load (:func:`lvmdo.study.checks.check_study`
imports this module for the trajectory and design kinds only)."""
from __future__ import annotations

import math

import numpy as np

from lvmdo.constants import G0, MU_EARTH, OMEGA_EARTH, R_EQUATOR
from lvmdo.errors import StudyError
from lvmdo.propulsion.motor_catalog import stage_table
from lvmdo.vehicle.design import check_design, designed_stages, reference_design, resolve_design_study, trajectory_study
from lvmdo.vehicle.sequence import ISP_CONSISTENCY, flight_plan, unit_thrust_and_mdot


def check_design_study(study) -> None:
    """A design study's reference vehicle flies the trajectory checks, and its design the design checks."""
    resolved, _ = resolve_design_study(study)
    stages = designed_stages(resolved)
    ref = reference_design(resolved, stages)
    check_trajectory(trajectory_study(resolved, stages, ref), final_orbit=True)
    check_design(resolved, stages, ref)


# --------------------------------------------------------------------------- trajectory
def check_trajectory(study, final_orbit: bool = False) -> None:
    """``final_orbit``: the last phase may end on an ``orbit`` (a design study flown to its transfer
    orbit, Sec 5.1.3 item 7)."""
    vehicle, phases = study.vehicle, study.phases
    stages = {}
    for k, s in enumerate(vehicle.stages):
        if s.name in stages:
            raise StudyError(f"vehicle.stages[{k}].name", f"duplicate stage name '{s.name}'", "unique names")
        given = [n for n in ("isp", "thrust", "burn_time") if getattr(s, n) is not None]
        if len(given) < 2:
            raise StudyError(f"vehicle.stages[{k}]", f"only {', '.join(given) or 'none'} of isp, thrust, burn_time given",
                             "any two of isp (s), thrust (N), burn_time (s; mdot = m_p/t_b, Eq 4.42)")
        if s.burn_time is not None and s.propellant_mass <= 0:
            raise StudyError(f"vehicle.stages[{k}].propellant_mass", "must be > 0 with a burn_time", "> 0 kg")
        if len(given) == 3:
            implied = s.thrust * s.burn_time / (s.propellant_mass * G0)
            if abs(implied - s.isp) > ISP_CONSISTENCY * s.isp:
                raise StudyError(f"vehicle.stages[{k}].isp",
                                 f"{s.isp:g} s disagrees with thrust and burn_time, which imply {implied:.6g} s",
                                 f"within {ISP_CONSISTENCY:.1%} of {implied:.6g} s, or leave one of the three out")
        stages[s.name] = s
    if not phases:
        raise StudyError("phases", "no phases", "at least one [[phases]] table")
    names = set()
    dropped = {n: 0 for n in stages}
    used_prop = {n: 0.0 for n in stages}
    budget = study.vehicle.budget

    for k, ph in enumerate(phases):
        where = f"phases[{k}]"
        if ph.name in names:
            raise StudyError(f"{where}.name", f"duplicate phase name '{ph.name}'", "unique names")
        names.add(ph.name)
        if (ph.duration is None) == (ph.duration_bounds is None):
            raise StudyError(f"{where}.duration", "give either duration or duration_bounds",
                             "exactly one of duration, duration_bounds")
        for table in ("burn", "jettison"):
            for name, n in getattr(ph, table).items():
                if name not in stages:
                    raise StudyError(f"{where}.{table}.{name}", "is not a stage of the vehicle",
                                     ", ".join(stages))
                attached = stages[name].count - dropped[name]
                if not (1 <= n <= attached):
                    raise StudyError(f"{where}.{table}.{name}", f"{n} units but {attached} are still attached",
                                     f"1 to {attached}")
        # a free duration counts with its lower bound when the NLP bounds the rest: the stage
        # burns in the last phase (propellant left >= 0) or is the budgeted upper stage (Eq 4.91),
        # so a restartable stage may give each burn its full maximum (AVUM, Sec 4.3.5)
        for name, n in ph.burn.items():
            bounded = name in phases[-1].burn or (budget is not None and budget.stage == name)
            duration = (ph.duration if ph.duration is not None
                        else ph.duration_bounds[0] if bounded else ph.duration_bounds[-1])
            tab = stage_table(stages[name])
            if tab is not None:  # a solid on its (scaled) thrust table: the impulse burnt over the phase
                used_prop[name] += n * (tab.total_impulse(duration) - tab.total_impulse(0.0)) / (stages[name].isp * G0)
            else:
                used_prop[name] += n * unit_thrust_and_mdot(stages[name])[1] * duration
        for name, n in ph.jettison.items():
            dropped[name] += n
        for name, n in ph.burn.items():
            loaded = stages[name].count * stages[name].propellant_mass
            if used_prop[name] > loaded * (1 + 1e-9) + 1e-6:
                raise StudyError(f"{where}.duration",
                                 f"stage '{name}' would burn {used_prop[name]:.1f} kg of its {loaded:.1f} kg propellant by the end of this phase",
                                 "durations that fit the loaded propellant")
    _check_mission_structure(study, stages, final_orbit)
    if study.solve.strategy == "transfer_first" and not any(ph.orbit is not None for ph in phases[:-1]):
        raise StudyError("solve.strategy", "transfer_first needs a phase that ends on a transfer orbit",
                         "an intermediate [[phases]] with orbit = {...}, or strategy direct / relax_then_constrain")
    if study.solve.transfer_injection != "free" and study.solve.strategy != "transfer_first":
        raise StudyError("solve.transfer_injection", f"is for strategy transfer_first, not {study.solve.strategy}",
                         "strategy = \"transfer_first\", or transfer_injection = \"free\"")
    launch = study.launch
    target = study.target
    _check_target(target, launch)
    _check_energy(study)


def _check_mission_structure(study, stages, final_orbit: bool = False) -> None:
    """Thrust tables, fairing, budget, intermediate orbits, NRLMSIS inputs, C_D files."""
    phases = study.phases
    table_phases = {}
    for k, ph in enumerate(phases):
        tables = [n for n in ph.burn if stage_table(stages[n]) is not None]
        if tables and (len(ph.burn) > 1 or ph.duration is None):
            raise StudyError(f"phases[{k}].burn", "a solid-motor stage with a thrust table must burn alone in a "
                             "fixed-duration phase", "one table stage per phase, with duration")
        for n in tables:
            if n in table_phases:
                raise StudyError(f"phases[{k}].burn.{n}", f"stage '{n}' (thrust table) already burns in phase "
                                 f"'{phases[table_phases[n]].name}'", "one phase per table stage")
            table_phases[n] = k
        # a vehicle whose budgeted upper stage ends the flight on the transfer orbit to the target
        # (thesis Sec 5.1.3 item 7: a design's vehicle flown as it was designed) may end there
        to_transfer = ph.orbit is not None and ph.orbit.apogee_at_target and study.vehicle.budget is not None
        if ph.orbit is not None and k == len(phases) - 1 and not (final_orbit or to_transfer):
            raise StudyError(f"phases[{k}].orbit", "the last phase's orbit is the [target]",
                             "orbit constraints on an intermediate phase, or apogee_at_target = true on the last "
                             "phase of a vehicle with a [vehicle.budget] (flown to its transfer orbit)")
        if ph.orbit is not None and ph.orbit.apogee_at_target and ph.orbit.apogee_altitude is not None:
            raise StudyError(f"phases[{k}].orbit.apogee_at_target", "excludes apogee_altitude",
                             "either apogee_altitude or apogee_at_target = true")
    fairing = [k for k, ph in enumerate(phases) if ph.jettison_fairing]
    if len(fairing) > 1:
        raise StudyError(f"phases[{fairing[1]}].jettison_fairing", "the fairing is already jettisoned",
                         "one phase with jettison_fairing")
    in_stage = getattr(study, "design", None) is not None and study.design.fairing == "in_stage"
    if fairing and study.vehicle.fairing_mass <= 0 and not in_stage:  # in_stage: inside a stage's m_s
        raise StudyError("vehicle.fairing_mass", "is 0 but a phase jettisons the fairing", "> 0 kg")
    if study.vehicle.budget is not None:
        b = study.vehicle.budget
        if b.stage not in stages:
            raise StudyError("vehicle.budget.stage", f"'{b.stage}' is not a stage", ", ".join(stages))
        if not any(b.stage in ph.burn for ph in phases):
            raise StudyError("vehicle.budget.stage", f"stage '{b.stage}' burns in no phase", "a burning stage")
    env = study.environment
    if env.atmosphere == "nrlmsis":
        try:
            np.datetime64(env.date)
        except (TypeError, ValueError):
            raise StudyError("environment.date", f"{env.date!r} is not an ISO 8601 UTC date-time",
                             'e.g. "2013-05-07T02:06:31"') from None
        if env.date is None:
            raise StudyError("environment.date", "required with atmosphere = 'nrlmsis'",
                             'an ISO 8601 UTC date-time, e.g. "2013-05-07T02:06:31"')


def _target_radii(target):
    """(r_p, r_a) of the target orbit if determined by the given elements, else None."""
    if target.perigee_altitude is not None and target.apogee_altitude is not None:
        return R_EQUATOR + target.perigee_altitude, R_EQUATOR + target.apogee_altitude
    if target.a is not None and target.e is not None:
        return target.a * (1 - target.e), target.a * (1 + target.e)
    return None


def _check_target(target, launch) -> None:
    if target.inc is not None and target.inc + target.inc_tolerance < abs(launch.latitude) - 1e-9:
        raise StudyError("target.inc", f"{math.degrees(target.inc):g} deg is below the launch latitude "
                         f"{math.degrees(abs(launch.latitude)):g} deg: not reachable by a direct ascent (Eq A.5)",
                         f">= {math.degrees(abs(launch.latitude)):g} deg")
    if (target.perigee_altitude is None) != (target.apogee_altitude is None):
        raise StudyError("target.apogee_altitude", "perigee and apogee altitudes go together",
                         "both perigee_altitude and apogee_altitude, or neither")
    if target.perigee_altitude is not None and target.perigee_altitude > target.apogee_altitude:
        raise StudyError("target.perigee_altitude", "is above the apogee altitude", f"<= {target.apogee_altitude:g} m")
    if target.e_max is not None and target.e is not None:
        raise StudyError("target.e_max", "e and e_max exclude each other", "either e (fixed) or e_max (0 <= e <= e_max)")
    for name in ("e_max", "a_tolerance"):
        if getattr(target, name) and target.a is None:
            raise StudyError(f"target.{name}", "constrains the semimajor axis form of the target",
                             "give target.a with it (Eqs 4.101-4.102)")
    has_shape = _target_radii(target) is not None or target.a is not None
    if not has_shape:
        raise StudyError("target", "the orbit size is not fixed", "a (and e), or perigee_altitude and apogee_altitude")
    radii = _target_radii(target)
    if radii is not None and radii[0] <= R_EQUATOR:
        raise StudyError("target.e" if target.e is not None else "target.perigee_altitude",
                         f"perigee radius {radii[0]:.0f} m is inside the Earth", f"perigee radius > {R_EQUATOR:.0f} m")


def _check_energy(study) -> None:
    """Reject targets whose energy no trajectory of this vehicle can reach.

    Bound: for a flight that stays above the launch radius r0, speed obeys v <= sqrt(2(E + mu/r0)),
    so dE = v dv <= sqrt(2(E + mu/r0)) dv and integrating gives E_f <= (v0 + ΔV_ideal)²/2 - mu/r0,
    with ΔV_ideal = Σ Isp g0 ln(m_start/m_end) over the phases at their longest durations.
    """
    plan = flight_plan(study.vehicle, study.phases)
    dv_ideal = 0.0
    for ph, (m0, m1) in zip(plan.phases, plan.mass_bounds()):
        if m1 <= 0:
            raise StudyError(f"phases.{ph.name}", f"the vehicle mass would reach {m1:.1f} kg", "> 0 kg")
        if ph.mdot > 0:
            dv_ideal += ph.isp * G0 * math.log(m0 / m1)
    t = study.target
    a = t.a if t.a is not None else R_EQUATOR + 0.5 * (t.perigee_altitude + t.apogee_altitude)
    energy_target = -MU_EARTH / (2 * a)
    r0 = R_EQUATOR + study.launch.altitude
    v0 = OMEGA_EARTH * r0 * math.cos(study.launch.latitude)
    energy_max = 0.5 * (v0 + dv_ideal) ** 2 - MU_EARTH / r0
    if energy_target > energy_max:
        need = math.sqrt(2 * (energy_target + MU_EARTH / r0)) - v0
        raise StudyError("target.a" if t.a is not None else "target.apogee_altitude",
                         f"orbit energy unreachable: needs at least {need:.0f} m/s ideal ΔV, the vehicle gives {dv_ideal:.0f} m/s",
                         f"an orbit with energy <= {energy_max:.4g} J/kg")
