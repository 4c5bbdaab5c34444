"""Ideal-rocket cross-check of a designed vehicle (thesis Sec 5.2.2.2, Tables 5.9–5.11).

Given the stages' masses, the ΔV each stage gives is the rocket equation (Eq 3.4) on the serial
stack (:func:`lvmdo.staging.parallel.evaluate_serial`): stage k burns m_p,k from
m_0,k = upper + Σ_{j ≥ k} (m_p,j + m_drop,j) and drops m_drop,k = m_s,k + (items jettisoned with
it, e.g. Vega's 540 kg fairing at the end of stage 2, carried through stages 1–2 in Table 5.9).
The trajectory-independent optimum with the same total ΔV is the Lagrange staging
(:func:`lvmdo.staging.optimal_staging`, Eqs 3.28–3.49) with the stages' Isp and ε, a payload
equal to everything above the designed stages, and the same items dropped with each stage
(``drop_mass``: the ideal vehicle drops the fairing where the actual one does). The deviation from the ideal is
(ideal − actual)/ideal × 100 % (the sign convention of Tables 5.10 and 5.11: Vega's stage 1
2779.5 m/s vs ideal 3217.6 m/s is +13.62 %).

Reproduction (tests/unit/test_design_ideal.py): Tables 5.9–5.11 follow with ε1 = 8533/96243,
ε2 = (2486 + 540)/26300, ε3 = 1433/12000 (:data:`lvmdo.mass.sizing.VEGA_STRUCTURAL_RATIOS`) and
an ideal payload of 1265 + 1488 kg for *both* vehicles: the thesis's bookkeeping, the fairing
inside ε2 of the ideal vehicle (no separate drop there, ``ideal_drops`` = 0) while the actual
vehicle's Table 5.11 mass of stage 2 (26300 kg) leaves it out. For Vega the thesis's printed ideal
GLOM 135477 kg is instead Σ ideal stages + 1265 + 1430 kg (Vega's own payload), i.e. its Table
5.11 mixes two payloads; :class:`IdealComparison` reports the consistent GLOM.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvmdo.constants import G0
from lvmdo.staging.lagrange import optimal_staging
from lvmdo.staging.parallel import evaluate_serial

__all__ = ["IdealComparison", "ideal_cross_check", "stage_delta_v"]


def stage_delta_v(isp, propellant_mass, structural_mass, upper_mass: float, extra_drops=None, g0: float = G0):
    """ΔV per stage (m/s) of a serial stack (Eq 3.4); ``extra_drops`` (kg) leave with stage k."""
    mp = np.asarray(propellant_mass, dtype=float)
    drop = np.asarray(structural_mass, dtype=float) + (0.0 if extra_drops is None else np.asarray(extra_drops, float))
    return np.asarray(evaluate_serial(isp, drop, mp, upper_mass, g0).delta_v_split)


@dataclass(frozen=True)
class IdealComparison:
    """Actual vs ideal staging for the same total ΔV (arrays stage 1 first; SI units)."""

    delta_v: np.ndarray  # m/s, actual split (Table 5.9 Δv)
    delta_v_ideal: np.ndarray  # m/s, Lagrange split (Table 5.10)
    delta_v_deviation_pct: np.ndarray  # (ideal - actual)/ideal * 100
    stage_mass: np.ndarray  # kg, m_p + m_s (without the extra drops), Table 5.11 "actual"
    stage_mass_ideal: np.ndarray  # kg, Table 5.11 "ideal"
    mass_deviation_pct: np.ndarray
    glom: float  # kg, actual: Σ (m_p + m_s + extra) + upper
    glom_ideal: float  # kg, Σ ideal stages + ideal drops + ideal payload
    ideal_payload: float  # kg

    @property
    def total_delta_v(self) -> float:
        return float(self.delta_v.sum())


def ideal_cross_check(isp, structural_ratio, propellant_mass, structural_mass, upper_mass: float,
                      extra_drops=None, ideal_payload: float | None = None, g0: float = G0,
                      ideal_drops=None) -> IdealComparison:
    """Tables 5.9–5.11: ΔV split of the given vehicle and of the ideal staging with the same ΔV.

    ``structural_ratio`` ε_k is that of the technology (used by the ideal staging, Eq 3.12);
    ``upper_mass`` everything above the designed stages (e.g. AVUM + payload); ``extra_drops`` the
    fixed items leaving with each stage (e.g. a separate fairing); ``ideal_payload`` defaults to
    ``upper_mass`` and ``ideal_drops`` to ``extra_drops`` (the ideal vehicle drops them where the
    actual one does; 0 when ε already holds them, as the thesis's ε2 holds Vega's fairing).
    """
    mp = np.asarray(propellant_mass, dtype=float)
    ms = np.asarray(structural_mass, dtype=float)
    extra = np.zeros_like(mp) if extra_drops is None else np.asarray(extra_drops, dtype=float)
    dv = stage_delta_v(isp, mp, ms, upper_mass, extra, g0)
    m_pl = float(upper_mass if ideal_payload is None else ideal_payload)
    f_ideal = extra if ideal_drops is None else np.asarray(ideal_drops, dtype=float)
    ideal = optimal_staging(isp, structural_ratio, m_pl, float(dv.sum()), g0, drop_mass=f_ideal)
    m = mp + ms
    return IdealComparison(
        delta_v=dv, delta_v_ideal=np.asarray(ideal.delta_v_split),
        delta_v_deviation_pct=(ideal.delta_v_split - dv) / ideal.delta_v_split * 100.0,
        stage_mass=m, stage_mass_ideal=np.asarray(ideal.stage_mass),
        mass_deviation_pct=(ideal.stage_mass - m) / ideal.stage_mass * 100.0,
        glom=float(m.sum() + extra.sum() + upper_mass), glom_ideal=float(ideal.glom), ideal_payload=m_pl)
