"""Parallel staging (thesis Sec 3.1.2.2, Eqs 3.17–3.23) and serial-to-parallel conversion (Table 3.3).

Stage numbering follows the thesis: stage 0 is the boosters plus the core burning in parallel,
stage 1 is the propellant left in the core after booster separation, stages 2.. are serial upper
stages. Arrays are ordered stage 0 first.

* Stage 0: Λ_0 = m_0,0 / (m_s,b + m_0,1) (3.17), ε_0 = m_s,b / (m_b + m_p,10) (3.18),
  λ_0 = m_0,1 / (m_b + m_p,10) (3.19), C_0 = g0 (Isp_b m_p,b + Isp_c m_p,10)/(m_p,b + m_p,10) (3.20).
* Stage 1: Λ_1 = m_0,1 / (m_s,c + m_0,2) (3.21), ε_1 = m_s,c / (m_c - m_p,10) (3.22),
  λ_1 = m_0,2 / (m_c - m_p,10) (3.23).

The booster and core structural masses follow from their own structural ratios (Eq 3.12):
m_s = ε/(1-ε) m_p.

Conversion (end of Sec 3.3): the serial optimum's first two stages describe the booster (Isp, ε)
and the core (Isp, ε). The thesis gives no rule for the propellant split, so the designer chooses
the booster propellant m_p,b, the core propellant burned in parallel m_p,10 and the core
propellant left for stage 1; :func:`convert_serial_to_parallel` then re-sizes the upper stages by
the Lagrange method (Eq 3.39) so that the parallel vehicle delivers the same ΔV_mission as the
serial optimum (a fixed point in the upper-stack mass m_0,2, solved with brentq).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from lvmdo.constants import G0
from lvmdo.staging.errors import StagingInputError
from lvmdo.staging.lagrange import StagingResult, optimal_staging, validate_stack

__all__ = ["SerialEvaluation", "ParallelResult", "evaluate_serial", "evaluate_parallel",
           "convert_serial_to_parallel", "average_isp"]


def _ro(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _positive(value, field: str) -> float:
    x = float(value)
    if not (np.isfinite(x) and x > 0.0):
        raise StagingInputError(field, f"must be finite and > 0 kg, got {value}", "> 0 kg")
    return x


def average_isp(booster_isp: float, booster_propellant: float, core_isp: float, core_parallel_propellant: float) -> float:
    """Propellant-weighted Isp of stage 0, C_0/g0 of Eq 3.20 (s)."""
    return (booster_isp * booster_propellant + core_isp * core_parallel_propellant) / (
        booster_propellant + core_parallel_propellant)


@dataclass(frozen=True)
class SerialEvaluation:
    """A given serial stack (masses known): Eqs 3.8–3.11, 3.12, 3.15, 3.4. Arrays stage 1 first."""

    isp: np.ndarray
    structural_ratio: np.ndarray  # Eq 3.12
    structural_mass: np.ndarray
    propellant_mass: np.ndarray
    stage_mass: np.ndarray  # Eq 3.8
    initial_mass: np.ndarray  # Eq 3.9
    mass_ratio: np.ndarray  # Eq 3.11
    payload_ratio: np.ndarray  # Eq 3.15
    delta_v_split: np.ndarray  # Eq 3.4 with the given g0
    payload_mass: float
    glom: float

    @property
    def delta_v(self) -> float:
        return float(self.delta_v_split.sum())


def evaluate_serial(isp, structural_mass, propellant_mass, payload_mass: float, g0: float = G0) -> SerialEvaluation:
    """Ratios and ΔV of a serial stack of given masses (Eqs 3.4, 3.8–3.12, 3.15)."""
    isp = np.atleast_1d(np.asarray(isp, dtype=float))
    ms = np.atleast_1d(np.asarray(structural_mass, dtype=float))
    mp = np.atleast_1d(np.asarray(propellant_mass, dtype=float))
    if not (isp.size == ms.size == mp.size) or isp.size < 1:
        raise StagingInputError("structural_mass", "isp, structural_mass and propellant_mass need one value per stage",
                                f"{isp.size} values each")
    if np.any(~np.isfinite(ms)) or np.any(ms <= 0) or np.any(~np.isfinite(mp)) or np.any(mp <= 0):
        raise StagingInputError("propellant_mass", "stage masses must be finite and > 0 kg", "> 0 kg")
    m_pl = _positive(payload_mass, "payload_mass")
    validate_stack(isp, ms / (ms + mp), g0)
    m = ms + mp
    above = np.append(np.cumsum(m[::-1])[::-1][1:], 0.0) + m_pl  # m_0,k+1
    m0 = m + above
    lam_big = m0 / (ms + above)
    return SerialEvaluation(isp=_ro(isp), structural_ratio=_ro(ms / m), structural_mass=_ro(ms),
                            propellant_mass=_ro(mp), stage_mass=_ro(m), initial_mass=_ro(m0),
                            mass_ratio=_ro(lam_big), payload_ratio=_ro(above / m),
                            delta_v_split=_ro(g0 * isp * np.log(lam_big)), payload_mass=m_pl, glom=float(m0[0]))


@dataclass(frozen=True)
class ParallelResult:
    """Parallel-staged vehicle in the thesis's equivalent-serial form (arrays stage 0 first).

    ``isp``: stage 0 is the averaged Isp of Eq 3.20; ``structural_ratio``/``payload_ratio``/
    ``mass_ratio`` are Eqs 3.17–3.19 (stage 0), 3.21–3.23 (stage 1), 3.11/3.12/3.15 (upper).
    ``propellant_mass[0]`` = m_p,b + m_p,10, ``structural_mass[0]`` = m_s,b,
    ``structural_mass[1]`` = m_s,c (the whole core structure is carried by stage 1).
    ``stage_mass`` = m_s + m_p per row; ``glom`` includes the payload.
    """

    isp: np.ndarray
    exhaust_velocity: np.ndarray
    structural_ratio: np.ndarray
    payload_ratio: np.ndarray
    mass_ratio: np.ndarray
    propellant_mass: np.ndarray
    structural_mass: np.ndarray
    stage_mass: np.ndarray
    initial_mass: np.ndarray
    delta_v_split: np.ndarray
    booster_propellant: float
    booster_structural_mass: float
    core_parallel_propellant: float
    core_remaining_propellant: float
    core_structural_mass: float
    payload_mass: float
    glom: float

    @property
    def delta_v(self) -> float:
        return float(self.delta_v_split.sum())

    @property
    def vehicle_mass(self) -> float:
        """Σ stage masses without payload (the Σ row of Table 3.3)."""
        return float(self.stage_mass.sum())


def evaluate_parallel(booster_isp: float, booster_structural_ratio: float, booster_propellant: float,
                      core_isp: float, core_structural_ratio: float, core_parallel_propellant: float,
                      core_remaining_propellant: float, upper_isp, upper_structural_ratio, upper_stage_mass,
                      payload_mass: float, g0: float = G0) -> ParallelResult:
    """Evaluate a parallel configuration with Eqs 3.17–3.23 (masses in kg, Isp in s).

    ``upper_*`` describe serial stages 2.. (may be empty); ``upper_stage_mass`` = m_s + m_p of each.
    """
    validate_stack([booster_isp, core_isp], [booster_structural_ratio, core_structural_ratio], g0)
    mpb = _positive(booster_propellant, "booster_propellant")
    mp10 = _positive(core_parallel_propellant, "core_parallel_propellant")
    mp1 = _positive(core_remaining_propellant, "core_remaining_propellant")
    m_pl = _positive(payload_mass, "payload_mass")
    u_isp = np.asarray(upper_isp, dtype=float).reshape(-1)
    u_eps = np.asarray(upper_structural_ratio, dtype=float).reshape(-1)
    u_m = np.asarray(upper_stage_mass, dtype=float).reshape(-1)
    if not (u_isp.size == u_eps.size == u_m.size):
        raise StagingInputError("upper_stage_mass", "upper_isp, upper_structural_ratio and upper_stage_mass lengths differ",
                                f"{u_isp.size} values each")
    if u_isp.size:
        validate_stack(u_isp, u_eps, g0)
        if np.any(~np.isfinite(u_m)) or np.any(u_m < 0.0):
            raise StagingInputError("upper_stage_mass", "must be finite and >= 0 kg", ">= 0 kg")

    msb = booster_structural_ratio / (1.0 - booster_structural_ratio) * mpb  # Eq 3.12 for the boosters
    msc = core_structural_ratio / (1.0 - core_structural_ratio) * (mp10 + mp1)  # Eq 3.12 for the core
    mb = msb + mpb
    mc = msc + mp10 + mp1
    u_ms, u_mp = u_eps * u_m, (1.0 - u_eps) * u_m
    above_u = np.append(np.cumsum(u_m[::-1])[::-1][1:], 0.0) + m_pl if u_m.size else np.zeros(0)
    m02 = float(u_m.sum() + m_pl)
    m01 = (mc - mp10) + m02
    m00 = mb + mp10 + m01

    isp0 = average_isp(booster_isp, mpb, core_isp, mp10)  # Eq 3.20
    lam0 = m00 / (msb + m01)  # Eq 3.17
    eps0 = msb / (mb + mp10)  # Eq 3.18
    pl0 = m01 / (mb + mp10)  # Eq 3.19
    lam1 = m01 / (msc + m02)  # Eq 3.21
    eps1 = msc / (mc - mp10)  # Eq 3.22
    pl1 = m02 / (mc - mp10)  # Eq 3.23
    with np.errstate(divide="ignore", invalid="ignore"):
        lam_u = (u_m + above_u) / (u_ms + above_u)  # Eq 3.11
        pl_u = np.where(u_m > 0, above_u / np.where(u_m > 0, u_m, 1.0), np.inf)  # Eq 3.15

    isp = np.concatenate([[isp0, core_isp], u_isp])
    lam = np.concatenate([[lam0, lam1], lam_u])
    stage_mass = np.concatenate([[mb + mp10, mc - mp10], u_m])
    initial = np.concatenate([[m00, m01], u_m + above_u])
    return ParallelResult(
        isp=_ro(isp), exhaust_velocity=_ro(g0 * isp), structural_ratio=_ro(np.concatenate([[eps0, eps1], u_eps])),
        payload_ratio=_ro(np.concatenate([[pl0, pl1], pl_u])), mass_ratio=_ro(lam),
        propellant_mass=_ro(np.concatenate([[mpb + mp10, mp1], u_mp])),
        structural_mass=_ro(np.concatenate([[msb, msc], u_ms])), stage_mass=_ro(stage_mass),
        initial_mass=_ro(initial), delta_v_split=_ro(g0 * isp * np.log(lam)),
        booster_propellant=mpb, booster_structural_mass=msb, core_parallel_propellant=mp10,
        core_remaining_propellant=mp1, core_structural_mass=msc, payload_mass=m_pl, glom=float(m00))


def convert_serial_to_parallel(serial: StagingResult, booster_propellant: float, core_parallel_propellant: float,
                               core_remaining_propellant: float, g0: float = G0) -> ParallelResult:
    """Equivalent parallel vehicle of a serial optimum with the same ΔV_mission (end of Sec 3.3).

    Serial stage 1 supplies the booster (Isp, ε), serial stage 2 the core (Isp, ε); the designer
    chooses m_p,b, m_p,10 and the core's remaining propellant. Serial stages 3.. are re-optimised
    (Eq 3.39) for the ΔV left after the parallel stages 0 and 1, which depends on the upper-stack
    mass m_0,2 itself; the fixed point m_0,2 = GLOM_upper(ΔV - ΔV_0(m_0,2) - ΔV_1(m_0,2)) is solved
    by bracketing + brentq. Raises StagingInputError if the parallel stages alone already exceed
    ΔV_mission or the upper stages cannot make up the difference.
    """
    if serial.num_stages < 3:
        raise StagingInputError("serial", "conversion needs >= 3 serial stages (booster, core, upper stages)",
                                "N >= 3")
    isp_b, isp_c = float(serial.isp[0]), float(serial.isp[1])
    eps_b, eps_c = float(serial.structural_ratio[0]), float(serial.structural_ratio[1])
    u_isp, u_eps = np.asarray(serial.isp[2:]), np.asarray(serial.structural_ratio[2:])
    m_pl, dv = serial.payload_mass, serial.delta_v

    def lower_dv(m02: float) -> float:
        r = evaluate_parallel(isp_b, eps_b, booster_propellant, isp_c, eps_c, core_parallel_propellant,
                              core_remaining_propellant, [], [], [], m02, g0)
        return r.delta_v

    def upper(m02: float):
        return optimal_staging(u_isp, u_eps, m_pl, dv - lower_dv(m02), g0)

    def h(m02: float) -> float:
        try:
            return upper(m02).glom - m02
        except StagingInputError:
            return np.inf if dv - lower_dv(m02) > 0 else -np.inf

    lo = m_pl
    if dv - lower_dv(lo) <= 0.0:
        raise StagingInputError("booster_propellant", "the parallel stages alone already exceed delta_v with the bare "
                                "payload; reduce booster or core propellant", "less propellant")
    if not np.isfinite(h(lo)):
        raise StagingInputError("booster_propellant", "the upper stages cannot supply the delta-V left by the parallel "
                                "stages; add booster/core propellant", "more propellant")
    hi = 2.0 * max(lo, float(serial.initial_mass[2]))
    for _ in range(200):
        val = h(hi)
        if val < 0.0 and np.isfinite(val):
            break
        if not np.isfinite(val):  # upper stages infeasible from here on (ΔV left grows with m_0,2)
            raise StagingInputError("booster_propellant", "no consistent upper-stack mass: the upper stages cannot "
                                    "supply the delta-V left by the parallel stages", "more booster/core propellant")
        lo, hi = hi, 2.0 * hi
    else:
        raise StagingInputError("booster_propellant", "upper stages diverge: ΔV left is too large", "more propellant")
    m02 = brentq(h, lo, hi, xtol=1e-9, rtol=1e-14, maxiter=500)
    up = upper(m02)
    return evaluate_parallel(isp_b, eps_b, booster_propellant, isp_c, eps_c, core_parallel_propellant,
                             core_remaining_propellant, u_isp, u_eps, up.stage_mass, m_pl, g0)
