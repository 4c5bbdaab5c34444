"""The architectures of an architecture study, expanded: one validated coupled design study per
architecture (:func:`lvmdo.vehicle.template.template_study`), as the cases of a DOE
(:class:`lvmdo.study.doe_design.Design`), so that they run through the DOE machinery: records,
``--resume``, failures as data, MPI ranks sharing the architectures.

An architecture that cannot be sized (the staging has no solution: the ΔV beyond what its stages
can give) is not a case: it is kept in ``infeasible`` with the reason and listed in the report.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from lvmdo.constants import R_EQUATOR
from lvmdo.errors import StudyError
from lvmdo.study.doe_design import Case, Design, attach_design
from lvmdo.study.loader import validate_study
from lvmdo.vehicle.template import StageChoice, check_choice, template_study


@dataclass
class ArchitectureDesign(Design):
    #: (name, reason) of the architectures that could not be sized
    infeasible: list = field(default_factory=list)
    #: architecture name -> its reference sizing (ideal GLOM, m_p, m_s, Isp, ΔV; vehicle.template)
    references: dict = field(default_factory=dict)
    #: architecture name -> its stages' labels, bottom first
    stages: dict = field(default_factory=dict)


def candidates(spec) -> list[tuple[str, list[StageChoice], dict]]:
    """(name, stages, factors) of every architecture: the enumeration, then the explicit ones."""
    out = []
    for n, upper, mat in itertools.product(spec.stages, spec.upper, spec.case_material):
        if upper == "solid":
            stages = [StageChoice("solid", spec.propellant, mat) for _ in range(n)]
        else:
            stages = [StageChoice("solid", spec.propellant, mat) for _ in range(n - 1)] + [StageChoice("liquid", motor=upper)]
        name = f"{n}st_{'solid' if upper == 'solid' else upper}_{mat}"
        out.append((name, stages, {"stages": n, "upper": upper, "case_material": mat}))
    for c in spec.candidates:
        stages = [StageChoice(s.kind, s.propellant, s.case_material, s.motor) for s in c.stages]
        top = c.stages[-1]
        out.append((c.name, stages, {"stages": len(stages), "upper": top.motor if top.kind == "liquid" else "solid",
                                     "case_material": c.stages[0].case_material}))
    return out


def requirement_si(study) -> dict:
    """The requirement in SI, with the orbit and the site the ΔV budget reads."""
    req, t = study.requirement, study.target
    if t.a is not None:
        hp = ha = t.a - R_EQUATOR
    else:
        hp = t.perigee_altitude
        ha = t.apogee_altitude if t.apogee_altitude is not None else hp
    return {"payload_mass": req.payload_mass, "fairing_mass": req.fairing_mass, "fairing_diameter": req.fairing_diameter,
            "perigee_altitude": hp, "apogee_altitude": ha, "inc": t.inc, "latitude": study.launch.latitude,
            "q_max": req.q_max, "alpha_max": None if req.alpha_max is None else math.degrees(req.alpha_max),
            "axial_accel_max": req.axial_accel_max}


def _limits_text(req: dict) -> dict:
    """The path limits in the units the generated study states them."""
    out = {}
    if req["q_max"] is not None:
        out["q_max"] = [req["q_max"], "Pa"]
    if req["alpha_max"] is not None:
        out["alpha_max"] = [req["alpha_max"], "deg"]
    if req["axial_accel_max"] is not None:
        out["axial_accel_max"] = [req["axial_accel_max"], "m/s**2"]
    return out


def build_architectures(study, path: Path, raw: dict) -> ArchitectureDesign:
    """Expand and validate the architectures of ``study`` (``raw``: its file's dict, whose
    [launch], [environment], [target], [driver], [guess] every design keeps)."""
    spec = study.architecture
    found = candidates(spec)
    if not found:
        raise StudyError("architecture", "no architecture: stages and candidates are both empty",
                         "stages = [n, ...] or [[architecture.candidates]]")
    names = [n for n, _, _ in found]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise StudyError("architecture.candidates", f"architecture names repeat: {', '.join(dup)}", "unique names")
    req = requirement_si(study)
    limits = _limits_text(req)
    _check_choices(spec)
    cases, infeasible, refs, labels = [], [], {}, {}
    for name, stages, factors in found:
        if not any(s.kind == "solid" for s in stages):
            infeasible.append((name, "no solid stage: nothing lifts the vehicle off (a liquid stage is the top stage only)"))
            continue
        try:
            data = template_study(raw, {**req, **{k: v[0] for k, v in limits.items()}}, stages, name)
        except (ValueError, StudyError) as exc:  # the staging has no solution: an infeasible architecture
            infeasible.append((name, exc.one_line() if isinstance(exc, StudyError) else str(exc)))
            continue
        data = _with_limits(data, limits)
        refs[name] = data.pop("_reference")
        labels[name] = [s.label() for s in stages]
        try:
            case_study = validate_study(data)
        except StudyError as exc:  # the generated vehicle fails a design check: a recorded infeasible one
            infeasible.append((name, exc.one_line()))
            continue
        cases.append(Case(len(cases), {"architecture": name}, {"architecture": name, **factors}, [], case_study))
    if not cases:
        reasons = "; ".join(f"{n}: {r}" for n, r in infeasible[:3])
        raise StudyError("requirement.payload_mass", f"no architecture can lift {req['payload_mass']:g} kg to the "
                         f"target ({reasons})", "a payload and orbit the architectures can reach")
    # of the validated designs (SI), so that the study file a run records (lvmdo.reports.study_file) expands to
    # the same design as the file it was written from
    fingerprint = hashlib.sha256(json.dumps({"cases": [[c.factors, c.study.model_dump(mode="json")] for c in cases],
                                             "infeasible": infeasible}, sort_keys=True,
                                            default=str).encode()).hexdigest()[:24]
    # base_path: no base study (the designs are generated); the study's name stands for it in the manifest
    return ArchitectureDesign(study.study.name, Path(study.study.name), "design", cases,
                              ["architecture", "stages", "upper", "case_material"], fingerprint,
                              infeasible=infeasible, references=refs, stages=labels)


def _check_choices(spec) -> None:
    """StudyError naming the field of an unknown propellant, case material or liquid stage, and of a
    liquid stage below the top."""
    for mat in spec.case_material:
        check_choice("architecture", StageChoice("solid", spec.propellant, mat), fields={"case_material": "case_material"})
    for upper in spec.upper:
        if upper != "solid":
            check_choice("architecture", StageChoice("liquid", motor=upper), fields={"motor": "upper"})
    if any(n < 1 or n > 6 for n in spec.stages):
        raise StudyError("architecture.stages", f"{spec.stages} has a number of stages outside 1-6", "1 to 6 stages")
    for i, c in enumerate(spec.candidates):
        for j, st in enumerate(c.stages):
            where = f"architecture.candidates[{i}].stages[{j}]"
            if st.kind == "liquid" and j < len(c.stages) - 1:
                raise StudyError(f"{where}.kind", "a liquid stage is the top stage only (it flies to the transfer "
                                 "orbit with its budget)", "solid below the top stage")
            if st.kind == "liquid" and st.motor is None:
                raise StudyError(f"{where}.motor", "a liquid stage names its catalog stage", "e.g. motor = \"AVUM\"")
            check_choice(where, StageChoice(st.kind, st.propellant, st.case_material, st.motor))


def _with_limits(data: dict, limits: dict) -> dict:
    """The path limits in their stated units on the generated phases (the template writes SI)."""
    for ph in data["phases"]:
        cons = ph.get("constraints")
        if cons:
            for k in list(cons):
                if k in limits:
                    cons[k] = limits[k]
    return data


def attach_architectures(study, path, raw: dict) -> None:
    study.architecture._design = build_architectures(study, Path(path), raw)


def attach_cases(study, path, raw: dict) -> None:
    """Expand a DOE's cases (:func:`lvmdo.study.doe_design.attach_design`) or an architecture
    study's designs, validated before anything runs."""
    if study.study.kind == "doe":
        attach_design(study, path)
    else:
        attach_architectures(study, path, raw)


def architectures_of(study) -> ArchitectureDesign:
    design = study.architecture._design
    if design is None:
        raise StudyError("architecture", "the architectures were not expanded (load the study with lvmdo.study.load_study)")
    return design
