"""A designed vehicle's geometry, drag bodies and structure from its motors (issue 22 item 4),
values only: what ``[design] aero = "geometry"`` and ``mass = "geometry"`` compute in the NLP
(:mod:`lvmdo.design.physical` wires the components of :mod:`lvmdo.geometry`), evaluated with the
same relations for the reference vehicle, the initial guess, the layout of the drag bodies and the
summary of an optimum.

The designed stages (every one a motor) are the bottom of the stack, bottom first in phase order,
under the upper module of ``[design.geometry] top_diameter`` inside the fairing. Per stage j:
diameter 2 r_case, case cylinder = the grain's length, nozzle protrusion
(:func:`lvmdo.geometry.shapes.nozzle_protrusion` of the exit area), the interstage above it
(:func:`shapes.interstage_length` to the stage above, or to the upper module) and, for the first
stage, its aft skirt. Its structure beyond the motor's inert mass (mass = "geometry") is the
interstage (+ aft skirt) by areal density, TVC at the average thrust and the MEOP, wiring on the
stage's gross mass and length (lvmdo.geometry.structure, docs/geometry.md).
"""
from __future__ import annotations

import math

import numpy as np

from lvmdo.errors import StudyError
from lvmdo.geometry import shapes as gs
from lvmdo.geometry import structure as st
from lvmdo.geometry.stack import DIAMETER_TOLERANCE, FAIRING_INPUTS, StackLayout, diameters_differ

__all__ = ["fairing_dimensions", "stack_layout", "aero_bodies", "stack_values", "geometry_active", "check_geometry"]


def geometry_active(study) -> bool:
    """The design computes drag or structure from the vehicle's geometry."""
    d = study.design
    return d is not None and (d.aero == "geometry" or d.mass == "geometry")


def fairing_dimensions(g) -> dict:
    """The fairing's (diameter, cylinder_length, nose_length) (m) of ``[design.geometry]`` ``g``:
    given, or sized for the payload envelope (:func:`shapes.fairing_for_envelope`)."""
    given = [g.fairing_diameter, g.fairing_cylinder_length, g.fairing_nose_length]
    if all(v is not None for v in given):
        return dict(zip(FAIRING_INPUTS, (float(v) for v in given)))
    dia, lc, ln, _ = gs.fairing_for_envelope(g.payload_envelope_diameter, g.payload_envelope_height)
    sized = [float(np.ravel(v)[0]) for v in (dia, lc, ln)]
    return dict(zip(FAIRING_INPUTS, (v if v is not None else s for v, s in zip(given, sized))))


def stack_layout(study, n: int) -> StackLayout:
    g = study.design.geometry
    return StackLayout(n, top_diameter=g.top_diameter, boattail_length=g.boattail_length, roughness=g.roughness)


def stack_values(study, stages, values) -> dict:
    """The stack of designed motor stages ``stages`` (bottom first) with the design ``values``:
    per stage (arrays) diameter, case_length, protrusion, exit_diameter, interstage_length,
    interstage_mass, aft_skirt_mass (first stage), tvc_mass, wiring_mass, stage_length,
    nonmotor_mass, inert_mass, dry_mass, eps; the fairing's dimensions; total_length (m)."""
    g = study.design.geometry
    n = len(stages)
    geo = [values.motor[d.name] for d in stages]
    dia = np.array([2.0 * m["r_case"] for m in geo])
    lc = np.array([d.motor.segments * m["length"] for d, m in zip(stages, geo)])
    a_e = np.array([m["eps"] * m["throat_area"] for m in geo])
    eps_n = np.array([m["eps"] for m in geo])
    d_e = np.sqrt(4.0 * a_e / math.pi)
    prot = gs.nozzle_protrusion(d_e, eps_n)[0]
    d_up = np.append(dia[1:], g.top_diameter)
    p_up = np.append(prot[1:], g.top_protrusion)
    lis = gs.interstage_length(dia, d_up, p_up)[0]
    is_mass = st.skirt_mass(gs.frustum_area(dia, d_up, lis)[0], g.interstage_material)[0]
    la = gs.aft_skirt_length(dia[0], prot[0])[0]
    skirt = np.zeros(n)
    skirt[0] = float(st.skirt_mass(gs.frustum_area(dia[0], dia[0], la)[0], g.interstage_material)[0])
    inert, thrust, meop, m_p = [], [], [], []
    for d, m in zip(stages, geo):
        bb = d.motor.burnback(m, d.segments)
        inert.append(d.motor.inert_mass(m, bb)[0])
        thrust.append(bb.impulse / bb.burn_time)
        meop.append(m["meop"])
        m_p.append(bb.propellant_mass)
    inert, m_p = np.array(inert), np.array(m_p)
    stage_len = prot + 0.25 * dia + lc + lis
    tvc = st.tvc_mass(np.array(thrust), np.array(meop))[0]
    wiring = st.wiring_mass(m_p + inert, stage_len)[0]
    nonmotor = is_mass + skirt + tvc + wiring
    fair = fairing_dimensions(g)
    layout = stack_layout(study, n)
    x = {"diameter": dia, "case_length": lc, "protrusion": prot, "interstage_length": lis, **fair}
    body0 = layout.body(0, x)[0]
    total = sum(s.length for s in body0.sections)
    if study.design.mass == "geometry":
        dry = inert + nonmotor
    else:
        dry = inert + np.array([d.motor.other_mass for d in stages])
    return {"diameter": dia, "case_length": lc, "protrusion": prot, "exit_diameter": d_e, "interstage_length": lis,
            "interstage_mass": is_mass, "aft_skirt_mass": skirt, "tvc_mass": tvc, "wiring_mass": wiring,
            "stage_length": stage_len, "nonmotor_mass": nonmotor, "inert_mass": inert, "dry_mass": dry,
            "eps": dry / (dry + m_p), "propellant_mass": m_p, **fair, "total_length": float(total),
            "fineness": float(total / max(float(dia.max()), fair["fairing_diameter"])), "x": x}


def aero_bodies(study, stages, x: dict) -> dict:
    """phase index → (lowest attached designed stage, its BodyGeometry at the stack values ``x``)
    for every phase with drag (``[design] aero = "geometry"``)."""
    layout = stack_layout(study, len(stages))
    out = {}
    for k, ph in enumerate(study.phases):
        if not ph.aero:
            continue
        attached = [j for j, d in enumerate(stages) if d.drop_phase >= k]
        out[k] = (attached[0], layout.body(attached[0], x)[0])
    return out


def check_geometry(study, stages) -> None:
    """StudyError (exit 2) on a geometry the design cannot build: aero / mass = 'geometry' without
    [design.geometry], with a stage that is not a designed motor, designed stages that are not the
    bottom of the stack, a phase with drag after the last designed stage dropped; a fairing without
    dimensions or envelope, narrower or shorter than the payload envelope, or a cylinder shorter
    than the boattail; motor bounds that allow a case longer than any stage (40 m). The stages'
    ``stage_length_max`` is a constraint of the NLP."""
    spec = study.design
    if not geometry_active(study):
        if spec is not None and spec.geometry is not None:
            raise StudyError("design.geometry", "describes the vehicle's shape for aero / mass = 'geometry', and "
                             "both are off", "aero = \"geometry\" or mass = \"geometry\" with it, or leave it out")
        return
    field = "design.aero" if spec.aero == "geometry" else "design.mass"
    if spec.approach != "coupled":
        raise StudyError(field, "geometry is designed with the trajectory in one NLP", "approach = \"coupled\"")
    g = spec.geometry
    if g is None:
        raise StudyError("design.geometry", f"is required by {field} = 'geometry'", "a [design.geometry] table")
    for j, d in enumerate(stages):
        if d.motor is None:
            raise StudyError(f"design.stages[{j}].thrust_model", f"{field} = 'geometry' builds the stack from "
                             "designed motors", "thrust_model = \"motor\" on every designed stage")
    names = [s.name for s in study.vehicle.stages]
    bottom = names[:len(stages)]
    if bottom != [d.name for d in stages]:
        raise StudyError("design.stages", f"{field} = 'geometry': the designed stages {[d.name for d in stages]} "
                         f"must be the vehicle's first stages in flight order, got {bottom}",
                         "vehicle.stages listing the designed motors first, bottom up")
    if spec.aero == "geometry":
        last_drop = max(d.drop_phase for d in stages)
        for k, ph in enumerate(study.phases):
            if ph.aero and k > last_drop:
                raise StudyError(f"phases[{k}].aero", "has drag after the last designed stage dropped: its body "
                                 "(the upper module) has no geometry", "aero = false in that phase")
    given = [v is not None for v in (g.fairing_diameter, g.fairing_cylinder_length, g.fairing_nose_length)]
    env = g.payload_envelope_diameter is not None and g.payload_envelope_height is not None
    if not all(given) and not env:
        raise StudyError("design.geometry.fairing_diameter", "the fairing needs its diameter, cylinder and nose "
                         "lengths, or a payload envelope to be sized for",
                         "fairing_diameter, fairing_cylinder_length, fairing_nose_length, or "
                         "payload_envelope_diameter and payload_envelope_height")
    fair = fairing_dimensions(g)
    if g.payload_envelope_diameter is not None and g.payload_envelope_diameter > fair["fairing_diameter"]:
        raise StudyError("design.geometry.payload_envelope_diameter", f"{g.payload_envelope_diameter:g} m is wider "
                         f"than the fairing ({fair['fairing_diameter']:g} m)",
                         f"(0, {fair['fairing_diameter']:g}] m, or a wider fairing_diameter")
    if g.payload_envelope_height is not None and g.payload_envelope_height > fair["fairing_cylinder_length"]:
        raise StudyError("design.geometry.payload_envelope_height", f"{g.payload_envelope_height:g} m is longer "
                         f"than the fairing cylinder ({fair['fairing_cylinder_length']:g} m)",
                         f"(0, {fair['fairing_cylinder_length']:g}] m, or a longer fairing_cylinder_length")
    boattail = diameters_differ(g.top_diameter, fair["fairing_diameter"])  # as the stack's layout decides
    if boattail and g.boattail_length >= fair["fairing_cylinder_length"]:
        raise StudyError("design.geometry.boattail_length", f"{g.boattail_length:g} m does not fit in the fairing "
                         f"cylinder ({fair['fairing_cylinder_length']:g} m)",
                         f"[0, {fair['fairing_cylinder_length']:g}) m")
    if g.top_diameter > fair["fairing_diameter"] * (1 + 1e-9):
        raise StudyError("design.geometry.top_diameter", f"{g.top_diameter:g} m is wider than the fairing "
                         f"({fair['fairing_diameter']:g} m), which encloses the upper module",
                         f"(0, {fair['fairing_diameter']:g}] m")
    # the stack's shape is fixed in the NLP (a transition cannot become a cylinder): each stage's
    # diameter range and the one above it are the same fixed value or apart
    ranges = [tuple(2.0 * v for v in d.motor.bounds["r_case"]) for d in stages] + [(g.top_diameter,) * 2]
    tol = DIAMETER_TOLERANCE
    for j in range(len(stages)):
        (lo, hi), (lo_up, hi_up) = ranges[j], ranges[j + 1]
        same = hi - lo <= tol * hi and hi_up - lo_up <= tol * hi_up and abs(lo - lo_up) <= tol * max(hi, hi_up)
        apart = hi < lo_up * (1 - tol) or lo > hi_up * (1 + tol)
        if not (same or apart):
            above = "the upper module's top_diameter" if j == len(stages) - 1 else f"stage '{stages[j + 1].name}'s"
            raise StudyError(f"design.stages[{j}].motor.r_case_bounds", f"the case diameters [{lo:g}, {hi:g}] m meet "
                             f"{above} [{lo_up:g}, {hi_up:g}] m: the stack's shape (a cylinder or an interstage "
                             "cone between them) would change during the optimization",
                             "a range apart from the one above by more than 2 %, or the same fixed diameter")
    if spec.mass == "geometry":  # the structure beyond the motor comes from the geometry
        for j, ds in enumerate(spec.stages):
            if ds.motor is not None and "other_structural_mass" in ds.motor.model_fields_set:
                raise StudyError(f"design.stages[{j}].motor.other_structural_mass", "is the fixed structure beyond "
                                 "the motor, and mass = 'geometry' computes it (interstage, skirts, TVC, wiring)",
                                 "leave it out with mass = \"geometry\"")
    for j, d in enumerate(stages):  # the longest case the bounds allow is a stage that can be built
        longest = d.motor.segments * d.motor.bounds["length"][1]
        if longest > gs.STAGE_LENGTH_MAX:
            raise StudyError(f"design.stages[{j}].motor.length_bounds", f"allow a {longest:g} m case "
                             f"({d.motor.segments} x {d.motor.bounds['length'][1]:g} m), beyond the "
                             f"{gs.STAGE_LENGTH_MAX:g} m of any one stage (docs/geometry.md)",
                             f"segments x upper length <= {gs.STAGE_LENGTH_MAX:g} m")
        lo, hi = d.motor.bounds["r_case"]
        for v in (lo, hi):
            try:
                gs.check_diameter(f"design.stages[{j}].motor.r_case_bounds (x 2)", 2.0 * v)
            except ValueError as exc:
                raise StudyError(f"design.stages[{j}].motor.r_case_bounds", str(exc),
                                 f"[{gs.DIAMETER_RANGE[0] / 2:g}, {gs.DIAMETER_RANGE[1] / 2:g}] m") from None
