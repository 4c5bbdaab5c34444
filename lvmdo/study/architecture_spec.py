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


class ArchitectureSpec(StrictModel):
    """The architectures: every combination of ``stages`` × ``upper`` × ``case_material`` (the
    top stage ``upper`` is ``"solid"`` or a liquid catalog stage, counted in the stages), and the
    explicit ``candidates``."""

    stages: list[int] = Field(default_factory=list, description="numbers of stages enumerated (1-6)")
    upper: list[str] = Field(default_factory=lambda: ["solid"], description="top stage of each enumerated "
                             "architecture: 'solid', or a liquid stage of the motor catalog (e.g. 'AVUM')")
    case_material: list[str] = Field(default_factory=lambda: ["carbon_epoxy"],
                                     description="case material of the solid stages, enumerated")
    propellant: str = Field("HTPB1912", min_length=1, description="the solid stages' propellant")
    candidates: list[CandidateSpec] = Field(default_factory=list, description="explicit architectures")
    case_reports: bool = Field(True, description="write each design's full report (cases/case_NNNN/)")
    #: the expanded designs (lvmdo.study.architecture_design.ArchitectureDesign), attached by the loader
    _design: object = PrivateAttr(None)
