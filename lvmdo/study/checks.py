"""Cross-field checks of a validated study, before any model is built.

Each failure raises :class:`StudyError` naming the dotted field and what is allowed.
"""
from __future__ import annotations

import math

from lvmdo.constants import G0
from lvmdo.errors import StudyError
from lvmdo.study import usage
from lvmdo.study.driver_checks import check_driver
from lvmdo.study.motor_checks import check_motor_study
from lvmdo.study.sensitivity_spec import check_sensitivity


def check_study(study) -> None:
    """Cross-field checks; what the kind would accept and not use is rejected by
    :mod:`lvmdo.study.usage`."""
    kind = study.study.kind
    usage.check_tables(study)
    if kind == "staging":
        if study.staging is None:
            raise StudyError("staging", "missing section for a staging study", "[staging] table")
        check_staging(study.staging)
        usage.check_staging_fields(study.staging)
    elif kind == "trajectory":
        for name in ("vehicle", "launch", "phases", "target"):
            if getattr(study, name) is None:
                raise StudyError(name, "missing section for a trajectory study", f"[{name}] table")
        usage.check_trajectory_fields(study)  # first: a field that would not act is the error to report
        trajectory_checks().check_trajectory(study)

        check_driver(study.driver)
    elif kind == "design":
        for name in ("vehicle", "launch", "phases", "target", "design"):
            if getattr(study, name) is None:
                raise StudyError(name, "missing section for a design study", f"[{name}] table")

        if study.sensitivity is not None:  # lvmdo sens needs the coupled approach: said before the rest
            check_sensitivity(study)
        usage.check_design_fields(study)  # before the stages are resolved: what the approach does not use
        usage.check_trajectory_fields(study, {ds.name: ds for ds in study.design.stages})
        trajectory_checks().check_design_study(study)

        check_driver(study.driver)
    elif kind == "motor":
        check_motor_study(study)
    elif kind == "architecture":
        for name in ("requirement", "architecture", "launch", "target"):
            if getattr(study, name) is None:
                raise StudyError(name, "missing section for an architecture study", f"[{name}] table")
        t = study.target
        if t.inc is None or (t.a is None and t.perigee_altitude is None):
            raise StudyError("target", "an architecture's ΔV budget needs the orbit's inclination and size",
                             "inc, and a or perigee_altitude (with apogee_altitude)")
        check_driver(study.driver)
    elif kind == "dispersion":
        if study.dispersion is None:
            raise StudyError("dispersion", "missing section for a dispersion study", "[dispersion] table")
    elif kind == "doe":
        if study.doe is None:
            raise StudyError("doe", "missing section for a doe study", "[doe] table")
        usage.check_doe_fields(study.doe)
    if study.sensitivity is not None and kind != "design":  # lvmdo sens: the names against phases/stages
        check_sensitivity(study)


# --------------------------------------------------------------------------- staging
def max_staging_delta_v(isp, structural_ratio) -> float:
    """Σ C_k ln(1/ε_k): the ΔV of stages with no payload (upper bound of any staging)."""
    return sum(G0 * i * math.log(1.0 / e) for i, e in zip(isp, structural_ratio))


def check_staging(spec) -> None:
    n = len(spec.isp)
    if len(spec.structural_ratio) != n:
        raise StudyError("staging.structural_ratio", f"has {len(spec.structural_ratio)} values for {n} stages",
                         f"{n} values, one per stage as in staging.isp")
    if (spec.delta_v is None) == (spec.mission is None):
        raise StudyError("staging.delta_v", "give either delta_v or a [staging.mission] budget, not both or neither",
                         "exactly one of delta_v, mission")
    if spec.mission is not None:
        m = spec.mission
        if m.inclination < abs(m.launch_latitude):
            raise StudyError("staging.mission.inclination",
                             f"{math.degrees(m.inclination):g} deg is below the launch latitude (Eq A.5)",
                             f">= {math.degrees(abs(m.launch_latitude)):g} deg")
        if m.perigee_altitude > m.apogee_altitude:
            raise StudyError("staging.mission.perigee_altitude", "is above the apogee altitude",
                             f"<= {m.apogee_altitude:g} m")
        if not (m.perigee_altitude <= m.injection_altitude <= m.apogee_altitude):
            raise StudyError("staging.mission.injection_altitude", "is outside the orbit",
                             f"{m.perigee_altitude:g} to {m.apogee_altitude:g} m")
    if spec.delta_v is not None:
        dv_max = max_staging_delta_v(spec.isp, spec.structural_ratio)
        if spec.delta_v >= dv_max:
            raise StudyError("staging.delta_v",
                             f"{spec.delta_v:.1f} m/s cannot be delivered by these stages, whose maximum is "
                             f"sum C_k ln(1/eps_k) = {dv_max:.1f} m/s; increase Isp, or decrease epsilon or payload mass",
                             f"< {dv_max:.1f} m/s")


def trajectory_checks():
    """The trajectory and design checks (:mod:`lvmdo.study.trajectory_checks`)."""
    # deferred: the vehicle description (20 modules, 30 ms) only for trajectory and design studies
    from lvmdo.study import trajectory_checks

    return trajectory_checks
