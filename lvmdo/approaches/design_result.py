"""The result of a design study (coupled or decoupled): the design values read from the solved
problem, the per-stage summary of Table 5.12 and the Result the design report reads."""
from __future__ import annotations

import numpy as np

from lvmdo.approaches.trajectory_study import reference_summary, summarize
from lvmdo.result import Result
from lvmdo.trajectory.targets import transfer_radii
from lvmdo.vehicle.design import DesignValues, apply_geometry, fixed_items, motor_values, staging_stack
from lvmdo.vehicle.limits import annotate_design
from lvmdo.vehicle.motor_design import VARIABLES


def design_values(prob, stages, study):
    """The design values of a solved problem: the shaped stages' outputs, each motor's geometry (all
    the rest follows from it, as in the NLP: motor_values, apply_geometry)."""
    get = prob.get_val
    shaped = [d for d in stages if d.motor is None]
    values = DesignValues(
        m_p={d.name: float(get(f"design.{d.name}.shape.propellant_mass", units="kg")[0]) for d in shaped},
        t_b={d.name: float(get(f"design.{d.name}.dv.burn_time", units="s")[0]) for d in shaped},
        knots={d.name: [float(x) for x in get(f"design.{d.name}.shape.knots", units="N")] for d in shaped})
    for d in stages:
        if d.motor is not None:  # the motor's geometry: everything else follows (motor_values)
            geom = {var: float(get(f"design.{d.name}.dv.{var}", units=units)[0])
                    for var, (units, _) in VARIABLES.items()}
            motor_values(d, geom, values)
    apply_geometry(study, stages, values)
    return values


def motor_summary(d, values) -> dict:
    """A designed motor: its geometry, propellant, operating point (max p_c against MEOP, mass flux,
    port-to-throat), delivered Isp and inert-mass parts (SI)."""
    ms = d.motor
    geom = values.motor[d.name]
    bb = ms.burnback(geom, d.segments)
    _, parts = ms.inert_mass(geom, bb)
    return {"propellant": ms.propellant, "grain": ms.kind, **ms.integers, **geom,
            "throat_diameter": float(np.sqrt(4.0 * geom["throat_area"] / np.pi)),
            "web": bb.web, "burn_time": bb.burn_time, "p_c_max": float(bb.p_check.max()),
            "p_c_ignition": float(bb.p_check[0]), "mass_flux_max": float(bb.mass_flux.max()),
            "port_to_throat": bb.port_to_throat, "isp_delivered": bb.isp_delivered, "isp_knots": bb.isp,
            "impulse_vac": bb.impulse, "inert_mass": parts,
            "other_structural_mass": ms.other_mass, "case_material": ms.material,
            "limits": {"mass_flux_max": ms.mass_flux_max, "port_to_throat_min": ms.port_to_throat_min},
            "active": motor_active(ms, geom, bb)}


def motor_active(ms, geom: dict, bb, rtol: float = 1e-6) -> list[str]:
    """The motor limits and design-variable bounds a designed motor sits on (relative ``rtol``)."""
    out = []
    if bb.p_check.max() >= geom["meop"] * (1 - rtol):
        out.append("p_c = MEOP")
    if bb.mass_flux.max() >= ms.mass_flux_max * (1 - rtol):
        out.append("mass flux at its maximum")
    if bb.port_to_throat <= ms.port_to_throat_min * (1 + rtol):
        out.append("port-to-throat at its minimum")
    for var, (lo, hi) in ms.bounds.items():
        if hi > lo and abs(geom[var] - lo) <= rtol * hi:
            out.append(f"{var} at its lower bound")
        elif hi > lo and abs(geom[var] - hi) <= rtol * hi:
            out.append(f"{var} at its upper bound")
    return out


def stage_geometry(sv: dict, j: int) -> dict:
    """Stage ``j``'s shape and its structure beyond the motor (m, kg) from the stack's values."""
    keys = ("diameter", "case_length", "protrusion", "exit_diameter", "interstage_length", "stage_length",
            "interstage_mass", "aft_skirt_mass", "tvc_mass", "wiring_mass", "nonmotor_mass", "inert_mass", "dry_mass")
    return {k: float(sv[k][j]) for k in keys}


def vehicle_geometry(study, values) -> dict:
    """The vehicle's length, fineness, fairing and, with drag from geometry, each phase's body
    (sections: name, kind, length, diameter; reference area)."""
    sv = values.geometry
    out = {"total_length": sv["total_length"], "fineness": sv["fineness"],
           "fairing": {k: sv[k] for k in ("fairing_diameter", "fairing_cylinder_length", "fairing_nose_length")},
           "aero": study.design.aero, "mass": study.design.mass, "bodies": {}}
    for k, (bottom, body) in values.bodies.items():
        d_max = max(s.diameter for s in body.sections if s.diameter is not None)
        out["bodies"][study.phases[k].name] = {
            "lowest_stage": bottom, "reference_area": float(np.pi * d_max ** 2 / 4.0),
            "length": float(sum(s.length for s in body.sections)),
            "sections": [{"name": s.name, "kind": s.kind, "length": s.length, "diameter": s.diameter}
                         for s in body.sections]}
    return out


def design_summary(study, stages, values) -> dict:
    """Per designed stage m_p, m_s, stage mass, T_avg, t_b, knots; GLOM and its split (Table 5.12);
    the fairing bookkeeping (``[design] fairing``) and the staging stack of the fixed items
    (:func:`lvmdo.vehicle.design.staging_stack`: what drops with each stage, the stack's payload)."""
    stack = staging_stack(study, stages)
    out = {"approach": study.design.approach, "payload_mass": study.design.payload_mass,
           "fairing": study.design.fairing, "stages": []}
    total = 0.0
    motors = {s.name: s.motor for s in study.vehicle.stages}
    for d, extra in zip(stages, stack.drop_mass):
        mp = values.m_p[d.name]
        ms = values.structural_mass(d)
        total += mp + ms
        # Table 5.12 counts the fairing in the mass of the stage it leaves with (m2 of Vega): with
        # "in_stage" it is inside m_s already, with "separate" it is one of the stage's drops
        fairing = sum(m for item, where, m in stack.parts if item == "fairing" and where == d.name)
        out["stages"].append({"name": d.name, "m_p": mp, "m_s": ms, "m_stage": mp + ms,
                              "isp": values.isp.get(d.name, d.isp),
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
        if d.motor is not None:
            out["stages"][-1]["motor"] = motor_summary(d, values)
        if values.geometry:
            out["stages"][-1]["geometry"] = stage_geometry(values.geometry, len(out["stages"]) - 1)
    if values.geometry:
        out["vehicle_geometry"] = vehicle_geometry(study, values)
    items = fixed_items(study, stages)
    out["fixed_items"] = items
    out["staging_stack"] = stack.as_dict()
    out["glom"] = total + sum(items.values())
    return out


def design_result(study, stages, run, final, steps, wall) -> Result:
    res = summarize(run["study"], run)
    s = res.summary
    s["design"] = design_summary(study, stages, final)
    s["glom"] = s["design"]["glom"]
    s["objective"] = s["glom"]
    s["objective_kind"] = "min_glom"
    s["design"]["wall_time"] = wall

    annotate_design(study, stages, final, s["design"])  # limits, their sources, the active ones
    last = study.phases[-1]
    if last.orbit is not None:  # flown to its transfer orbit (Sec 5.1.3 item 7): that is the target shown
        r_p, r_a = transfer_radii(last.orbit, study.target)
        s["target"] = {"a": 0.5 * (r_p + r_a), "e": (r_a - r_p) / (r_a + r_p), "transfer_orbit": True,
                       **({"i": float(np.degrees(study.target.inc))} if study.target.inc is not None else {})}
    if steps:
        s["design"]["strategy_steps"] = steps
    if study.reference:
        s["reference"] = reference_summary(study)
    return Result("design", res.status, s, dict(res.data, study=run["study"], values=final))
