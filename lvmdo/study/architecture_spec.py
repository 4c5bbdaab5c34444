"""The tables of an architecture study (``[study] kind = "architecture"``, issue 23): the
requirement and the architectures to design for it. The launch site, target orbit, atmosphere
and driver are the study's ``[launch]``, ``[target]``, ``[environment]`` and ``[driver]`` tables,
as in a trajectory study; every architecture becomes one coupled design study
(:mod:`lvmdo.vehicle.template`)."""
from __future__ import annotations

from typing import Literal

from pydantic import Field, PrivateAttr

from lvmdo.study.fields import Quantity, StrictModel


class RequirementSpec(StrictModel):
    """What every architecture must do: lift the payload (and the fairing, dropped in flight) to
    the study's [target] from its [launch] site within the path limits."""

    payload_mass: Quantity("kg", gt=0, description="payload to the target orbit")
    fairing_mass: Quantity("kg", ge=0, description="payload fairing, dropped at the end of the second solid burn") = 0.0
    fairing_diameter: Quantity("m", gt=0, description="fairing diameter (the drag's reference area is the larger "
                               "of it and the first stage's)") | None = None
    q_max: Quantity("Pa", gt=0, description="dynamic pressure limit in the burns with drag") | None = None
    alpha_max: Quantity("rad", gt=0, description="angle-of-attack limit in the burns with drag") | None = None
    axial_accel_max: Quantity("m/s**2", gt=0, description="axial acceleration limit in every burn") | None = None


class StageChoiceSpec(StrictModel):
    """One stage of an explicit architecture."""

    kind: Literal["solid", "liquid"] = Field(description="a solid motor designed with the trajectory, or a liquid "
                                             "stage of the motor catalog flown as it is (the top stage only)")
    propellant: str = Field("HTPB1912", min_length=1, description="solid: propellant (lvmdo.propulsion.propellants)")
    case_material: str = Field("carbon_epoxy", min_length=1, description="solid: case material "
                               "(lvmdo.propulsion.motor_mass.CASE_MATERIALS)")
    motor: str | None = Field(None, min_length=1, description="liquid: the catalog stage (a motor file of type "
                              "liquid, e.g. AVUM); solid: a catalog motor whose Isp and stage structural ratio the "
                              "stage takes (a known stage's technology, e.g. P80FW) instead of the template's models")


class CandidateSpec(StrictModel):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$", description="architecture name (its case label)")
    stages: list[StageChoiceSpec] = Field(min_length=1, max_length=6, description="the stages, bottom first")


class GeneticSpec(StrictModel):
    """``[architecture.genetic]``: the genetic search over the architectures (``search =
    "genetic"``, lvmdo.doe.genetic): a generation's new architectures are designed as one batch of
    DOE cases (records, --resume, MPI ranks sharing the batch)."""

    population: int = Field(8, ge=2, le=200, description="architectures per generation")
    generations: int = Field(6, ge=1, le=200, description="generations at most (the search ends earlier when "
                             "every architecture of the space has been designed)")
    seed: int = Field(0, ge=0, description="seed of the search's random choices (the same seed, the same search)")
    crossover: float = Field(0.9, ge=0, le=1, description="probability that a child mixes its two parents' genes "
                             "(uniform crossover); else it copies the first")
    mutation: float | None = Field(None, gt=0, le=1, description="probability that a gene takes another value "
                                   "(default 1 / number of genes)")
    elite: int = Field(1, ge=0, le=199, description="best architectures found so far carried into every generation "
                       "(fewer than population)")


class ArchitectureSpec(StrictModel):
    """The architectures: every combination of ``stages`` × ``upper`` × ``case_material`` (the
    top stage ``upper`` is ``"solid"`` or a liquid catalog stage, counted in the stages), and the
    explicit ``candidates``; each of them with every ``thrust_model``. With ``per_stage`` the
    case material and the propellant are chosen stage by stage. ``search = "genetic"`` designs
    the generations of a genetic search over that space instead of all of it (the explicit
    candidates are designed in its first generation)."""

    @property
    def propellants(self) -> list[str]:
        return [self.propellant] if isinstance(self.propellant, str) else list(self.propellant)

    stages: list[int] = Field(default_factory=list, description="numbers of stages enumerated (1-6)")
    upper: list[str] = Field(default_factory=lambda: ["solid"], description="top stage of each enumerated "
                             "architecture: 'solid', or a liquid stage of the motor catalog (e.g. 'AVUM')")
    case_material: list[str] = Field(default_factory=lambda: ["carbon_epoxy"],
                                     description="case material of the solid stages, enumerated")
    propellant: str | list[str] = Field("HTPB1912", description="the solid stages' propellant, or a list "
                                        "enumerated (per stage with per_stage)")
    per_stage: bool = Field(False, description="each solid stage takes its own case material and propellant from "
                            "the lists (a larger space: search it with search = 'genetic'); false: one material and "
                            "one propellant for all the solids of an architecture")
    search: Literal["enumerate", "genetic"] = Field(
        "enumerate", description="design every architecture of the space (at most 200), or search the space "
        "with a genetic algorithm ([architecture.genetic])")
    genetic: GeneticSpec = Field(default_factory=GeneticSpec, description="search = 'genetic': its settings")
    thrust_model: list[Literal["constant", "shaped"]] = Field(
        default_factory=lambda: ["constant"], min_length=1,
        description="the solid stages' thrust in the coupled designs, enumerated with the architectures (and "
        "applied to every candidate; with more than one, a name ends in _constant or _shaped): 'constant', or 'shaped', a piecewise-linear profile (Sec 5.2.1: 15 pieces "
        "on the first stage, 3 above; T_max/T_min 1.5 / 2.2 as the Vega designs; solved constant first)")
    candidates: list[CandidateSpec] = Field(default_factory=list, description="explicit architectures")
    case_reports: bool = Field(True, description="write each design's full report (cases/case_NNNN/)")
    #: the expanded designs (lvmdo.study.architecture_design.ArchitectureDesign), attached by the loader
    _design: object = PrivateAttr(None)
