"""The ``[sensitivity]`` table: post-optimality sensitivities of a trajectory or coupled design
study's optimum (dJ*/dθ of the payload / final mass, dGLOM*/dθ of a design).

``lvmdo sens STUDY.toml`` solves the study once and computes dJ*/dθ of the objective for every
named quantity θ in ``parameters`` (vocabulary: :data:`lvmdo.post.sensitivity.VOCABULARY`) from
the KKT multipliers; ``--check`` re-optimizes at θ ± step for the central finite difference of
the names in ``check`` (all by default).
"""
from __future__ import annotations

from dataclasses import dataclass

from pydantic import Field

from lvmdo.errors import StudyError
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


# --------------------------------------------------------------------------- parameter names
#: the vocabulary: name (before ':') -> (needs a phase or stage argument, unit, description)
VOCABULARY = {
    "isp": ("phase or stage", "s", "vacuum Isp of a phase (or of a stage that burns alone), thrust fixed"),
    "cd_scale": (None, "1", "factor on every phase's drag coefficient (C_D S_ref), at 1"),
    "structural_mass": ("stage", "kg", "structural (dry) mass of one unit of a stage"),
    "q_max": ("phase", "Pa", "dynamic-pressure limit of a phase"),
    "axial_accel_max": ("phase", "m/s**2", "axial-acceleration limit of a phase"),
    "heat_flux_max": ("optional phase", "W/m**2", "fairing heat-flux limit (Eq 4.80), or a phase's"),
    "alpha_max": ("phase", "rad", "angle-of-attack limit of a phase (polygon bound, Eqs 4.81/4.83)"),
    "q_alpha_max": ("phase", "Pa*rad", "q alpha limit of a phase (polygon bound, Eq 4.82)"),
    "target.a": (None, "m", "target semi-major axis (and a transfer apogee tied to it)"),
    "target.altitude": (None, "m", "target altitude: a of an a-target, both apsides of a circular one"),
    "target.a_tolerance": (None, "m", "tolerance of |a - a_target| (Eq 4.101)"),
}


@dataclass
class ParamRef:
    """A parsed vocabulary name: ``kind`` (a VOCABULARY key) and its phase / stage argument."""

    name: str
    kind: str
    arg: str | None = None


def parse_parameter(text: str, study, field_name: str = "sensitivity.parameters") -> ParamRef:
    """``"isp:upper"`` → ParamRef; a one-line StudyError naming the field if unknown."""
    kind, _, arg = text.partition(":")
    arg = arg or None
    design = study.study.kind == "design"
    vocab = {**VOCABULARY, **DESIGN_VOCABULARY} if design else VOCABULARY
    if kind not in vocab:
        raise StudyError(field_name, f"unknown parameter '{text}'", ", ".join(f"{k}[:...]" if v[0] else k
                                                                           for k, v in vocab.items()))
    need = vocab[kind][0]
    phases = [p.name for p in study.phases or []]
    stages = [s.name for s in (study.vehicle.stages if study.vehicle else [])]
    if need is None and arg is not None:
        raise StudyError(field_name, f"'{text}': {kind} takes no ':' argument", kind)
    if need in ("phase", "phase or stage") or (need == "optional phase" and arg is not None):
        allowed = phases + (stages if need == "phase or stage" else [])
        if arg not in allowed:
            raise StudyError(field_name, f"'{text}': no such {need}", ", ".join(f"{kind}:{a}" for a in allowed))
    if need == "stage" and arg not in stages:
        raise StudyError(field_name, f"'{text}': no such stage", ", ".join(f"{kind}:{a}" for a in stages))
    if kind == "heat_flux_max" and arg is None and study.vehicle.fairing_heat_flux_max is None:
        raise StudyError(field_name, f"'{text}': the study has no vehicle.fairing_heat_flux_max",
                         "heat_flux_max:<phase> with a phase limit")
    if kind in ("q_max", "axial_accel_max", "alpha_max", "q_alpha_max") or (kind == "heat_flux_max" and arg):
        spec = next(p for p in study.phases if p.name == arg)
        if getattr(spec.constraints, kind) is None:
            raise StudyError(field_name, f"'{text}': phase '{arg}' has no {kind} constraint",
                             f"phases with constraints.{kind}")
    if kind == "target.a_tolerance" and (study.target.a is None or study.target.a_tolerance <= 0):
        raise StudyError(field_name, f"'{text}': the target has no a with a_tolerance > 0", "target.a")
    if kind == "target.a" and study.target.a is None:
        raise StudyError(field_name, f"'{text}': the target has no a", "target.altitude")
    if kind == "cd_scale" and not any(p.aero for p in study.phases):
        raise StudyError(field_name, f"'{text}': no phase has aero", "studies with aerodynamic phases")
    ref = ParamRef(text, kind, arg)
    if design:
        check_design_parameter(ref, study, field_name)
    return ref


#: quantities of design studies only (name -> (argument, unit, description)), merged into VOCABULARY
DESIGN_VOCABULARY = {
    "structural_ratio": ("designed stage", "1", "structural ratio eps = m_s/(m_s + m_p) of a designed stage (Eq 3.12)"),
    "payload_mass": (None, "kg", "desired payload of the design"),
}
#: kinds not available in a design study (a designed stage's structural mass is its ε)
DESIGN_ONLY = tuple(DESIGN_VOCABULARY)


def check_design_parameter(ref: ParamRef, study, field_name: str) -> None:
    """Design-specific checks of a parsed name (after the common ones of ``parse_parameter``)."""
    designed = {d.name: d for d in study.design.stages}
    if ref.kind == "structural_ratio":
        if ref.arg not in designed:
            raise StudyError(field_name, f"'{ref.name}': no such designed stage",
                             ", ".join(f"structural_ratio:{n}" for n in designed))
        if designed[ref.arg].structural_mer is not None:
            raise StudyError(field_name, f"'{ref.name}': stage {ref.arg} is sized by a structural MER, not eps",
                             "designed stages sized by a structural ratio")
    if ref.kind == "structural_mass" and ref.arg in designed:
        raise StudyError(field_name, f"'{ref.name}': the structural mass of a designed stage follows from its "
                         "propellant", f"structural_ratio:{ref.arg}")
    if ref.kind == "structural_mass" and any(ph.jettison.get(ref.arg) for ph in study.phases[:-1]):
        raise StudyError(field_name, f"'{ref.name}': undesigned stage {ref.arg} drops before the end",
                         "an undesigned stage attached to the end (e.g. the upper stage)")
