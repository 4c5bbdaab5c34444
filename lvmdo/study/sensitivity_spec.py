"""The ``[sensitivity]`` table: post-optimality sensitivities of a trajectory or coupled design
study's optimum (dJ*/dθ of the payload / final mass, dGLOM*/dθ of a design).

``lvmdo sens STUDY.toml`` solves the study once and computes dJ*/dθ of the objective for every
named quantity θ in ``parameters`` (vocabulary: :data:`lvmdo.post.sensitivity.VOCABULARY`) from
the KKT multipliers; ``--check`` re-optimizes at θ ± step for the central finite difference of
the names in ``check`` (all by default).
"""
from __future__ import annotations

from pydantic import Field

from lvmdo.study.fields import Quantity, StrictModel


class SensitivitySpec(StrictModel):
    parameters: list[str] = Field(min_length=1, description="named quantities, e.g. isp:upper, q_max:p80, target.a")
    check: list[str] | None = Field(None, description="those checked by central finite differences of "
                                    "re-optimizations with --check (default: all)")
    steps: dict[str, float] = Field(default_factory=dict, description="finite-difference step per parameter, SI "
                                    "(default 0.1 % of the value, 1 km for the target)")
    swing: Quantity(None, gt=0, lt=1, description="relative change of each parameter in the tornado chart") = 0.01
    active_tol: Quantity(None, gt=0, lt=1, description="scaled slack below which an inequality is active "
                         "(default: automatic, lvmdo.post.sensitivity.kkt_multipliers)") | None = None


def check_sensitivity(study) -> None:
    """Every name parses against the study's phases and stages; check/steps name listed parameters."""
    from lvmdo.errors import StudyError
    from lvmdo.post.sensitivity import parse_parameter

    spec = study.sensitivity
    if study.study.kind not in ("trajectory", "design"):
        raise StudyError("sensitivity", f"not available for '{study.study.kind}' studies", "trajectory, design")
    if study.study.kind == "design" and (study.design.approach != "coupled" or study.design.serial_equivalent):
        raise StudyError("sensitivity", "a design's sensitivities need the coupled approach (one NLP whose "
                         "multipliers give dGLOM/dp), without serial_equivalent",
                         "[design] approach = 'coupled'")
    for k, name in enumerate(spec.parameters):
        parse_parameter(name, study, f"sensitivity.parameters.{k}")
    for key, names in (("check", spec.check or []), ("steps", list(spec.steps))):
        for name in names:
            if name not in spec.parameters:
                raise StudyError(f"sensitivity.{key}", f"'{name}' is not in sensitivity.parameters",
                                 ", ".join(spec.parameters))
    for name, step in spec.steps.items():
        if not step > 0:
            raise StudyError(f"sensitivity.steps.{name}", f"{step} is not > 0", "a positive step in SI units")
