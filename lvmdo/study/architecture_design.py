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
from lvmdo.study.dispersion_design import attach_dispersion
from lvmdo.study.doe_design import Case, Design, attach_design
from lvmdo.study.loader import validate_study
from lvmdo.vehicle.template import StageChoice, check_choice, template_study

#: architectures an enumeration designs at most (a larger space: search = "genetic")
MAX_ENUMERATED = 200


@dataclass(frozen=True)
class SearchSpace:
    """The architectures of ``[architecture]`` as integer genes: the number of stages, the top stage,
    the case material and the propellant (one gene each, or one per stage position with
    ``per_stage``), the thrust model. :meth:`decode` names the architecture a genome stands for."""

    stages: tuple
    upper: tuple
    thrust_models: tuple
    materials: tuple
    propellants: tuple
    per_stage: bool

    @classmethod
    def of(cls, spec) -> "SearchSpace":
        return cls(tuple(spec.stages), tuple(spec.upper), tuple(spec.thrust_model), tuple(spec.case_material),
                   tuple(spec.propellants), spec.per_stage)

    @property
    def slots(self) -> int:
        """Genes per choice (stage positions with per_stage, else one)."""
        return max(self.stages, default=1) if self.per_stage else 1

    @property
    def cardinalities(self) -> list[int]:
        return ([len(self.stages), len(self.upper)] + [len(self.materials)] * self.slots
                + [len(self.propellants)] * self.slots + [len(self.thrust_models)])

    def decode(self, genome) -> tuple[str, list[StageChoice], dict]:
        """(name, stages bottom first, case-table factors) of ``genome``."""
        n, upper, model = self.stages[genome[0]], self.upper[genome[1]], self.thrust_models[genome[-1]]
        n_solid = n if upper == "solid" else n - 1
        mat_genes = genome[2:2 + self.slots]
        prop_genes = genome[2 + self.slots:2 + 2 * self.slots]
        pick = (lambda genes, k: genes[k]) if self.per_stage else (lambda genes, k: genes[0])
        mats = [self.materials[pick(mat_genes, k)] for k in range(n_solid)]
        props = [self.propellants[pick(prop_genes, k)] for k in range(n_solid)]
        stages = [StageChoice("solid", p, m) for m, p in zip(mats, props)]
        if upper != "solid":
            stages.append(StageChoice("liquid", motor=upper))
        joined = (lambda xs: "-".join(xs) or "none") if self.per_stage else (lambda xs: xs[0] if xs else "none")
        name = f"{n}st_{upper}_{joined(mats)}"
        if len(self.propellants) > 1:
            name += f"_{joined(props)}"
        if len(self.thrust_models) > 1:
            name += f"_{model}"
        return name, stages, {"stages": n, "upper": upper, "case_material": joined(mats), "propellant": joined(props),
                              "thrust_model": model}

    def enumerate(self) -> list[tuple[str, list[StageChoice], dict]]:
        """Every distinct architecture, in the order of the genes (first gene slowest)."""
        out, seen = [], set()
        for genome in itertools.product(*(range(c) for c in self.cardinalities)):
            found = self.decode(genome)
            if found[0] not in seen:
                seen.add(found[0])
                out.append(found)
        return out

    def size(self) -> int:
        """The number of distinct architectures (without enumerating them)."""
        per = len(self.materials) * len(self.propellants)
        total = 0
        for n in self.stages:
            for upper in self.upper:
                k = n if upper == "solid" else n - 1
                total += per ** k if self.per_stage else (per if k > 0 else 1)
        return total * len(self.thrust_models)


@dataclass(eq=False)
class ArchitectureDesign(Design):
    #: (name, reason) of the architectures that could not be sized
    infeasible: list = field(default_factory=list)
    #: architecture name -> its reference sizing (ideal GLOM, m_p, m_s, Isp, ΔV; vehicle.template)
    references: dict = field(default_factory=dict)
    #: architecture name -> its stages' labels, bottom first
    stages: dict = field(default_factory=dict)
    #: the genes of [architecture] (lvmdo.pipeline.architecture's genetic search decodes them)
    space: SearchSpace | None = None
    #: what add() builds a design from: (the study file's dict, the requirement SI, the limits as written)
    build: tuple = ()

    def __eq__(self, other) -> bool:  # the same expansion: a study read back from its study.toml
        return (isinstance(other, ArchitectureDesign) and self.fingerprint == other.fingerprint
                and [c.factors for c in self.cases] == [c.factors for c in other.cases])

    def known(self, name: str) -> bool:
        return name in self.stages or any(n == name for n, _ in self.infeasible)

    def add(self, name: str, stages: list[StageChoice], factors: dict) -> None:
        """Size, build and validate the design of one architecture: a new case, or an infeasible
        architecture with its reason (nothing when ``name`` is known already)."""
        if self.known(name):
            return
        raw, req, limits = self.build
        if not any(s.kind == "solid" for s in stages):
            self.infeasible.append((name, "no solid stage: nothing lifts the vehicle off (a liquid stage is the "
                                    "top stage only)"))
            return
        try:
            data = template_study(raw, {**req, **{k: v[0] for k, v in limits.items()}}, stages, name,
                                  thrust_model=factors["thrust_model"])
        except (ValueError, StudyError) as exc:  # the staging has no solution: an infeasible architecture
            self.infeasible.append((name, exc.one_line() if isinstance(exc, StudyError) else str(exc)))
            return
        data = _with_limits(data, limits)
        reference = data.pop("_reference")
        try:
            case_study = validate_study(data)
        except StudyError as exc:  # the generated vehicle fails a design check: a recorded infeasible one
            self.infeasible.append((name, exc.one_line()))
            return
        self.references[name] = reference
        self.stages[name] = [s.label() for s in stages]
        self.cases.append(Case(len(self.cases), {"architecture": name}, {"architecture": name, **factors}, [],
                               case_study))


def candidates(spec) -> list[tuple[str, list[StageChoice], dict]]:
    """(name, stages, factors) of every architecture an enumeration designs: the space's, then the
    explicit ones, each with every thrust model (with more than one, a name ends in ``_constant`` or
    ``_shaped``)."""
    return (SearchSpace.of(spec).enumerate() if spec.stages else []) + explicit_candidates(spec)


def explicit_candidates(spec) -> list[tuple[str, list[StageChoice], dict]]:
    out = []
    for c in spec.candidates:
        stages = [StageChoice(s.kind, s.propellant, s.case_material, s.motor) for s in c.stages]
        top = c.stages[-1]
        factors = {"stages": len(stages), "upper": top.motor if top.kind == "liquid" else "solid",
                   "case_material": "-".join(s.case_material for s in c.stages if s.kind == "solid"),
                   "propellant": "-".join(s.propellant for s in c.stages if s.kind == "solid")}
        out += [(c.name if len(spec.thrust_model) == 1 else f"{c.name}_{model}", stages,
                 {**factors, "thrust_model": model}) for model in spec.thrust_model]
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
    [launch], [environment], [target], [driver], [guess] every design keeps). A genetic search
    starts with its explicit candidates only: the search adds its generations' architectures."""
    spec = study.architecture
    _check_choices(spec)
    space = SearchSpace.of(spec)
    genetic = spec.search == "genetic"
    if genetic and not spec.stages:
        raise StudyError("architecture.stages", "a genetic search needs the space to search: stages is empty",
                         "stages = [n, ...]")
    if not genetic and space.size() * bool(spec.stages) > MAX_ENUMERATED:
        raise StudyError("architecture.search", f"the space has {space.size()} architectures, too many to design "
                         "every one", f"at most {MAX_ENUMERATED} enumerated, or search = \"genetic\"")
    found = explicit_candidates(spec) if genetic else candidates(spec)
    if not found and not genetic:
        raise StudyError("architecture", "no architecture: stages and candidates are both empty",
                         "stages = [n, ...] or [[architecture.candidates]]")
    names = [n for n, _, _ in found]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise StudyError("architecture.candidates", f"architecture names repeat: {', '.join(dup)}", "unique names")
    req = requirement_si(study)
    limits = _limits_text(req)
    # base_path: no base study (the designs are generated); the study's name stands for it in the manifest
    design = ArchitectureDesign(study.study.name, Path(study.study.name), "design", [],
                                ["architecture", "stages", "upper", "case_material", "propellant", "thrust_model"], "",
                                space=space, build=(raw, req, limits))
    for name, stages, factors in found:
        design.add(name, stages, factors)
    if not design.cases and not genetic:
        reasons = "; ".join(f"{n}: {r}" for n, r in design.infeasible[:3])
        raise StudyError("requirement.payload_mass", f"no architecture can lift {req['payload_mass']:g} kg to the "
                         f"target ({reasons})", "a payload and orbit the architectures can reach")
    # of the validated designs (SI), so that the study file a run records (lvmdo.reports.study_file) expands to
    # the same design as the file it was written from; a search's designs follow from its settings and the space
    ident = {"cases": [[c.factors, c.study.model_dump(mode="json")] for c in design.cases],
             "infeasible": design.infeasible}
    if genetic:
        ident.update(space=[list(space.stages), list(space.upper), list(space.thrust_models), list(space.materials),
                            list(space.propellants), space.per_stage], genetic=spec.genetic.model_dump(),
                     requirement=study.requirement.model_dump(),
                     tables={k: getattr(study, k).model_dump(mode="json") if getattr(study, k) is not None else None
                             for k in ("launch", "environment", "target", "driver", "guess")})
    design.fingerprint = hashlib.sha256(json.dumps(ident, sort_keys=True, default=str).encode()).hexdigest()[:24]
    return design


def _check_choices(spec) -> None:
    """StudyError naming the field of an unknown propellant, case material or liquid stage, and of a
    liquid stage below the top."""
    g = spec.genetic
    if g.elite >= g.population:
        raise StudyError("architecture.genetic.elite", f"elite = {g.elite} leaves no child in a population of "
                         f"{g.population}", f"0 <= elite < population = {g.population}")
    for key, values in (("upper", spec.upper), ("case_material", spec.case_material), ("propellant", spec.propellants)):
        if not values:
            raise StudyError(f"architecture.{key}", "is empty", "at least one choice")
    for prop in spec.propellants:
        check_choice("architecture", StageChoice("solid", prop, spec.case_material[0]), fields={"propellant": "propellant"})
    for mat in spec.case_material:
        check_choice("architecture", StageChoice("solid", spec.propellants[0], mat), fields={"case_material": "case_material"})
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
    """Expand a DOE's cases (:func:`lvmdo.study.doe_design.attach_design`), an architecture
    study's designs or a dispersion study's samples (:mod:`lvmdo.study.dispersion_design`),
    validated before anything runs."""
    if study.study.kind == "doe":
        attach_design(study, path)
    elif study.study.kind == "dispersion":
        attach_dispersion(study, path)
    else:
        attach_architectures(study, path, raw)


def architectures_of(study) -> ArchitectureDesign:
    design = study.architecture._design
    if design is None:
        raise StudyError("architecture", "the architectures were not expanded (load the study with lvmdo.study.load_study)")
    return design
