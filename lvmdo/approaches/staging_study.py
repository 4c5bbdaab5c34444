"""Staging study (thesis Ch. 3): ΔV budget → Lagrange-multiplier optimum → parallel → sweeps."""
from __future__ import annotations

import numpy as np

from lvmdo.errors import StudyError
from lvmdo.result import Result
from lvmdo.staging import (
    StagingInputError,
    convert_serial_to_parallel,
    delta_v_budget,
    glom_vs_delta_v,
    glom_vs_payload,
    glom_vs_stages,
    optimal_staging,
)


def _as_study_error(exc: StagingInputError, prefix: str) -> StudyError:
    return StudyError(f"{prefix}.{exc.field}" if exc.field else prefix, exc.problem, exc.allowed)


def mission_delta_v(spec):
    """ΔV_mission and its budget (None when the study gives ΔV directly)."""
    if spec.mission is None:
        return spec.delta_v, None
    m = spec.mission
    try:
        budget = delta_v_budget(m.perigee_altitude, m.apogee_altitude, m.inclination, m.launch_latitude,
                                thrust_to_weight=m.thrust_to_weight, injection_altitude=m.injection_altitude,
                                steering_loss=m.steering_loss, margin=m.margin,
                                initial_altitude=m.initial_altitude, initial_speed=m.initial_speed)
    except StagingInputError as exc:
        raise _as_study_error(exc, "staging.mission") from None
    return budget.total, budget


def _stage_rows(res, first_index: int = 1):
    return [[k + first_index, res.isp[k], res.structural_ratio[k], res.propellant_mass[k], res.structural_mass[k],
             res.stage_mass[k], res.mass_ratio[k], res.payload_ratio[k], res.delta_v_split[k]]
            for k in range(len(res.isp))]


STAGE_COLUMNS = ["stage", "Isp [s]", "eps [-]", "m_p [kg]", "m_s [kg]", "m [kg]", "Lambda [-]", "lambda [-]", "dV [m/s]"]


def solve(study, run_dir, progress=None) -> Result:
    spec = study.staging
    dv, budget = mission_delta_v(spec)
    try:
        res = optimal_staging(spec.isp, spec.structural_ratio, spec.payload_mass, dv)
    except StagingInputError as exc:
        raise _as_study_error(exc, "staging") from None
    summary = {
        "status": "optimal" if res.second_order_ok else "failed",
        "method": "Lagrange multiplier, thesis Eqs 3.28-3.49",
        "payload_mass": spec.payload_mass,
        "delta_v_mission": dv,
        "glom": res.glom,
        "total_payload_ratio": res.total_payload_ratio,
        "lagrange_multiplier": res.multiplier,
        "second_order_ok": bool(res.second_order_ok),
        "stages": [dict(zip(["stage", "isp", "structural_ratio", "propellant_mass", "structural_mass", "stage_mass",
                             "mass_ratio", "payload_ratio", "delta_v"], row)) for row in _stage_rows(res)],
        "vehicle_mass_without_payload": float(np.sum(res.stage_mass)),
    }
    tables = [("Optimal serial staging (min GLOM)", STAGE_COLUMNS, _stage_rows(res))]
    data = {"staging": res, "budget": budget, "tables": tables}
    if budget is not None:
        summary["delta_v_budget"] = {name: value for name, value, _ in budget.as_rows()}
        summary["launch_azimuth_deg"] = float(np.degrees(budget.launch_azimuth))
        tables.insert(0, ("Delta-V budget", ["term", "m/s", "source"], [list(r) for r in budget.as_rows()]))
    if spec.parallel is not None:
        p = spec.parallel
        try:
            par = convert_serial_to_parallel(res, p.booster_propellant_mass, p.core_parallel_propellant_mass,
                                             p.core_remaining_propellant_mass)
        except StagingInputError as exc:
            raise _as_study_error(exc, "staging.parallel") from None
        data["parallel"] = par
        rows = _stage_rows(par, first_index=0)
        tables.append(("Parallel staging (converted from the serial optimum)", STAGE_COLUMNS, rows))
        summary["parallel"] = {
            "glom": par.glom, "vehicle_mass_without_payload": par.vehicle_mass, "delta_v": par.delta_v,
            "stages": [dict(zip(["stage", "isp", "structural_ratio", "propellant_mass", "structural_mass",
                                 "stage_mass", "mass_ratio", "payload_ratio", "delta_v"], r)) for r in rows],
        }
    if spec.sweeps is not None:
        data["sweeps"] = _sweeps(spec, dv)
    return Result("staging", summary["status"], summary, data)


def _sweeps(spec, dv):
    sw = spec.sweeps
    n = len(spec.isp)
    # Fig 3.6: stages beyond those given repeat the last given stage's Isp and eps
    isp = list(spec.isp) + [spec.isp[-1]] * max(0, sw.max_stages - n)
    eps = list(spec.structural_ratio) + [spec.structural_ratio[-1]] * max(0, sw.max_stages - n)
    try:
        out = [glom_vs_stages(isp, eps, spec.payload_mass, dv, max_stages=sw.max_stages)]
    except StagingInputError as exc:
        raise _as_study_error(exc, "staging.sweeps") from None
    if sw.delta_v_range is not None:
        xs = np.linspace(sw.delta_v_range[0], sw.delta_v_range[1], sw.points)
        out.append(glom_vs_delta_v(spec.isp, spec.structural_ratio, spec.payload_mass, xs))
    if sw.payload_range is not None:
        xs = np.linspace(sw.payload_range[0], sw.payload_range[1], sw.points)
        out.append(glom_vs_payload(spec.isp, spec.structural_ratio, xs, dv))
    return out
